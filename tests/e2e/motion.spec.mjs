// End-to-end: inverse kinematics, a planned move and the link-properties panel.
// IK: a pose the arm can reach is reached (and the readout agrees); one 10 m away is reported
// as out of reach and the joints stay put. A move plays back, ends at the target and can be replayed.
// Properties: a dynamics edit is applied, an invalid one is refused with its place.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { WAIT_MS, AUTOSAVE_WAIT_MS, metric, openBrowser, openApp, readEe, waitForAlert, frames, waitFramesAbove, story, setSlider, toolOnCanvas, dragToolHandle, openTab } from './helpers.mjs';

describe('IK, moves and link properties', { timeout: 4 * WAIT_MS }, () => {
  let browser;
  let page;
  let errors;

  before(async () => {
    let context;
    ({ browser, context } = await openBrowser('webgpu'));
    ({ page, errors } = await openApp(context));
  });

  after(async () => {
    await browser?.close();
  });

  const target = (name) => page.getByRole('textbox', { name: new RegExp(`^Target ${name} \\(`) });
  const button = (name) => page.getByRole('button', { name, exact: true });

  const step = story('IK then a move to the target');

  step('a reachable target is solved and previewed as the ghost arm; the arm stays; it can become a way-point', async () => {
    await openTab(page, 'Joints');
    await button('Use current pose').click();
    const z0 = Number(await target('z').inputValue());
    const before = await readEe(page);
    await target('x').fill('0.3');
    await target('y').fill('0.2');
    await target('z').fill(String(z0 - 0.3));
    await openTab(page, 'Joints');
    await button('Solve IK').click();
    const status = page.getByTestId('ik-status');
    await page.waitForFunction(() => document.querySelector('[data-testid=ik-status]')?.textContent.length > 0);
    assert.match(await status.textContent(), /^Reached the target.*Shown as the ghost arm/);
    assert.deepEqual(await readEe(page), before, 'solving does not move the arm');
    await openTab(page, 'Joints');
    await button('Add to way-points').click();
    await openTab(page, 'Trajectory');
    const x = page.getByLabel('Way-point 1 x (m)', { exact: true });
    await x.waitFor({ timeout: 5_000 });
    assert.ok(Math.abs(Number(await x.inputValue()) - 0.3) < 1e-9, 'the target is the new way-point');
  });

  step('an unreachable target says so and leaves the joints alone', async () => {
    await openTab(page, 'Joints');
    const before = await readEe(page);
    await target('x').fill('10');
    await button('Solve IK').click();
    await page.waitForFunction(() => /out of reach/.test(document.querySelector('[data-testid=ik-status]')?.textContent));
    assert.deepEqual(await readEe(page), before);
  });

  step('a move plays back to the target and can be replayed', async () => {
    // From the Puma 560 at home (reloading the preset resets the joints).
    await page.getByRole('combobox', { name: 'Preset' }).selectOption('puma560');
    await openTab(page, 'Joints');
    await button('Use current pose').click();
    const start = await readEe(page);
    await target('x').fill(String(start[0] - 0.2));
    await page.getByRole('textbox', { name: 'Move duration (s)' }).fill('1');
    const f0 = await frames(page);
    await button('Move there').click();
    await page.waitForFunction(() => document.querySelector('[data-testid=ik-status]')?.textContent.length > 0);
    const status = await page.getByTestId('ik-status').textContent();
    assert.match(status, /^Reached the target/, 'the move needs a reachable target');
    await waitFramesAbove(page, f0 + 2);
    await page.waitForTimeout(1500);
    const [x, y, z] = await readEe(page);
    assert.ok(Math.abs(x - (start[0] - 0.2)) < 1e-4 && Math.abs(y - start[1]) < 1e-4 && Math.abs(z - start[2]) < 1e-4, `after the move the tool is at ${x}, ${y}, ${z}`);
    assert.equal(await button('Replay').isEnabled(), true, 'the move can be replayed');
  });

  test('dragging the tool handle moves the tool by IK; releasing it is one Undo step', async () => {
    await page.getByRole('combobox', { name: 'Preset' }).selectOption('puma560');
    // A pose away from the wrist singularity of the home pose.
    for (const [name, v] of [['L2', 30], ['L3', -40], ['L5', 45]]) await setSlider(page, name, v);
    const [tx, ty] = await toolOnCanvas(page);
    const hit = await page.evaluate(([x, y]) => document.elementFromPoint(x, y)?.getAttribute('data-testid'), [tx, ty]);
    assert.equal(hit, 'viewport', `the tool's image at ${tx}, ${ty} is on the canvas`);
    const { before, after } = await dragToolHandle(page);
    const moved = Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]);
    assert.ok(moved > 0.01, `the tool moved ${moved} m`);
    await button('Undo').click();
    const back = await readEe(page);
    assert.ok(back.every((v, k) => Math.abs(v - before[k]) < 1e-9), `Undo puts the tool back: ${back} vs ${before}`);
  });

  const joints = (n) => Promise.all(Array.from({ length: n }, (_, j) => page.getByRole('slider', { name: `L${j + 1}`, exact: true, includeHidden: true }).inputValue().then(Number)));

  test('with Alt held the handle turns the tool about the view axis and keeps its position', async () => {
    const [tx, ty] = await toolOnCanvas(page);
    const before = await readEe(page);
    const q0 = await joints(6);
    await page.mouse.move(tx, ty);
    await page.mouse.down();
    await page.keyboard.down('Alt');
    await page.mouse.move(tx + 30, ty, { steps: 6 });
    await page.keyboard.up('Alt');
    await page.mouse.up();
    const after = await readEe(page);
    const q1 = await joints(6);
    const moved = Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]);
    assert.ok(moved < 1e-3, `the tool stays where it was (moved ${moved} m)`);
    assert.ok(q1.some((v, j) => Math.abs(v - q0[j]) > 1), `the joints turn the tool: ${q0} → ${q1}`);
    await button('Undo').click();
  });

  test('the handle on the 7-DOF preset: main-thread time per drag step (a figure) and the out-of-workspace message', async (t) => {
    await page.getByRole('combobox', { name: 'Preset' }).selectOption('redundant7');
    await openTab(page, 'Joints');
    await page.getByRole('slider', { name: 'L7', exact: true }).waitFor({ state: 'attached', timeout: 10_000 });
    for (const [name, v] of [['L2', 30], ['L4', -60], ['L6', 45]]) await setSlider(page, name, v);
    const [tx, ty] = await toolOnCanvas(page);
    await page.mouse.move(tx, ty);
    await page.mouse.down();
    // Drag steps dispatched once per animation frame; each step's time runs from the event to
    // the end of the tasks it causes (IK, the page's update), plus the next frame's draw.
    const steps = await page.evaluate(async ([x0, y0, n]) => {
      const canvas = document.querySelector('[data-testid=viewport]');
      const frame = () => new Promise((r) => requestAnimationFrame(() => r()));
      const out = [];
      for (let i = 1; i <= n; i++) {
        await frame();
        // Frames drawn before the step: its own frame may come while its tasks still run.
        const drawn = Number(canvas.dataset.frames);
        const t0 = performance.now();
        canvas.dispatchEvent(new PointerEvent('pointermove', { clientX: x0 + i, clientY: y0 + (i % 2), buttons: 1, bubbles: true, pointerId: 1 }));
        await new Promise((r) => setTimeout(r, 0));
        const busy = performance.now() - t0;
        // The step's frame, within ten animation frames (a loaded machine can delay one).
        for (let k = 0; k < 10 && Number(canvas.dataset.frames) <= drawn; k++) await frame();
        out.push({ busy, drag: Number(canvas.dataset.dragMs), frame: Number(canvas.dataset.frameMs), drew: Number(canvas.dataset.frames) > drawn });
      }
      return out;
    }, [tx, ty, 40]);
    const total = steps.map((s) => s.busy + s.frame).sort((a, b) => a - b);
    const med = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
    metric('handle_drag_step_ms_redundant7', {
      steps: steps.length,
      ik_median: med(steps.map((s) => s.drag)),
      busy_median: med(steps.map((s) => s.busy)),
      frame_median: med(steps.map((s) => s.frame)),
      total_median: med(total),
      total_p90: total[Math.floor(0.9 * (total.length - 1))],
    });
    t.diagnostic(`7-DOF handle drag: median ${med(total).toFixed(2)} ms main-thread per step (IK ${med(steps.map((s) => s.drag)).toFixed(2)} ms, frame ${med(steps.map((s) => s.frame)).toFixed(2)} ms); 60 fps needs ≤ 16.7 ms`);
    const undrawn = steps.flatMap((s, i) => (s.drew ? [] : [i + 1]));
    assert.deepEqual(undrawn, [], `every drag step is drawn (steps not drawn: ${undrawn}; ${JSON.stringify(steps.filter((s) => !s.drew))})`);
    assert.ok(med(total) < 100, `median ${med(total)} ms per drag step: the handle is stuck`);
    // Far outside the workspace: the view says so and the arm stays at the closest pose.
    await page.mouse.move(tx + 600, ty - 400, { steps: 4 });
    const status = page.getByTestId('handle-status');
    await status.waitFor({ state: 'visible', timeout: 5_000 });
    assert.match(await status.textContent(), /left the arm's workspace: the arm stays at the closest pose/);
    const ee = await readEe(page);
    assert.ok(ee.every(Number.isFinite), `the arm has a finite pose: ${ee}`);
    await page.mouse.up();
    await button('Undo').click();
  });

  test('link properties: a mass edit applies, a negative mass is refused with its place', async () => {
    await openTab(page, 'Design');
    const mass = page.getByRole('textbox', { name: 'L1 mass', exact: true });
    await mass.fill('3.5');
    await mass.press('Enter');
    await page.waitForFunction(() => document.querySelector('input[aria-label="L1 mass"]')?.value === '3.5');
    await mass.fill('-1');
    await mass.press('Enter');
    const alert = await waitForAlert(page);
    assert.match(alert, /links\[0\]\.mass: must not be negative/);
    // The design keeps the last valid value (the autosaved working copy shows it).
    await page.waitForTimeout(AUTOSAVE_WAIT_MS);
    const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('linklab.v1.working')).design.links[0].mass);
    assert.equal(saved, 3.5);
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
