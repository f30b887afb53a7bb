// End-to-end: robot programs, objects and jogging on the Puma 560. A box is added under the arm
// from the "Objects" panel; a pick-and-place program (MoveJ above the box, MoveL down, Grip,
// MoveL up, MoveJ to a second place, Release) runs and plays, and the box ends where the program
// put it; the program's samples equal `linklab program --csv` on the exported design to 1e-9; a
// program with an error names its line and column and changes nothing; an unreachable target
// names its line. The "Grip" and "Release" buttons carry a box with the sliders, undoably; a box
// dragged in the 3D view follows the pointer; and the keyboard jogs a joint (stopping at its
// limit, a burst one Undo step) and the tool. All of it in both builds.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { WAIT_MS, openBrowser, openApp, story, readEe, setSlider, alertText, openTab } from './helpers.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Half the edge of the box the panel adds (m). */
const HALF = 0.025;

for (const mode of ['webgpu', 'webgl2']) describe(`programs (${mode})`, { timeout: 10 * WAIT_MS }, () => {
  let browser;
  let context;
  let page;
  let dir;

  before(async () => {
    dir = mkdtempSync(join(tmpdir(), 'linklab-program-'));
    ({ browser, context } = await openBrowser(mode));
    ({ page } = await openApp(context, { mode }));
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Run program', exact: true }).waitFor({ timeout: WAIT_MS });
  });

  after(async () => {
    await browser?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  const runs = () => page.getByTestId('program-runs').evaluate((el) => Number(el.dataset.runs));
  const editor = () => page.getByRole('textbox', { name: 'Program', exact: true });
  const sliders = () => Promise.all(['L1', 'L2', 'L3', 'L4', 'L5', 'L6'].map((n) => page.getByRole('slider', { name: n, exact: true, includeHidden: true }).inputValue()));
  const boxAt = async () => {
    const v = await Promise.all(['x', 'y', 'z'].map((a) => page.getByLabel(`box 1 ${a} (m)`, { exact: true }).inputValue()));
    return v.map(Number);
  };
  const boxNow = async () => {
    const text = await page.getByTestId('object-now-0').textContent();
    const m = text.match(/now at (\S+), (\S+), (\S+) m/);
    assert.ok(m, `the box's place after the run: ${JSON.stringify(text)}`);
    return m.slice(1).map(Number);
  };
  const near = (a, b, tol, what) => a.forEach((v, k) => assert.ok(Math.abs(v - b[k]) <= tol, `${what}: ${a} vs ${b}`));

  async function setProgram(text) {
    await openTab(page, 'Program');
    await editor().fill(text);
    await editor().blur();
  }

  /** Runs the program and waits for its result (or its error). */
  async function run() {
    const n0 = await runs();
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Run program', exact: true }).click();
    await page.waitForFunction((n) => Number(document.querySelector('[data-testid=program-runs]').dataset.runs) > n
      || !document.querySelector('[data-testid=program-error]').hidden, n0, { timeout: 30_000 });
  }

  async function download(button, file) {
    const tab = { 'Export JSON': 'Files', 'Export Python': 'Files', 'Export URDF': 'Files', 'Export program CSV': 'Program' }[button];
    if (tab) await openTab(page, tab);
    const d = page.waitForEvent('download', { timeout: 10_000 });
    await page.getByRole('button', { name: button, exact: true }).click();
    const path = join(dir, file);
    await (await d).saveAs(path);
    return path;
  }

  const step = story('a pick-and-place lesson');
  let above;
  let program;

  step('a box added from the Objects panel sits under the arm, 10 cm below the tool at the pick pose', async () => {
    await setSlider(page, 'L1', 20);
    above = await readEe(page);
    await setSlider(page, 'L1', 0);
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Add box', exact: true }).click();
    const centre = [above[0], above[1], above[2] - 0.1 - HALF];
    for (const [k, axis] of ['x', 'y', 'z'].entries()) {
      const input = page.getByLabel(`box 1 ${axis} (m)`, { exact: true });
      await input.fill(String(centre[k]));
      await input.press('Enter');
      await page.waitForFunction(([a, v]) => Number(document.querySelector(`input[aria-label="box 1 ${a} (m)"]`)?.value) === v, [axis, centre[k]], { timeout: 5_000 });
    }
    near(await boxAt(), centre, 1e-9, 'the box where it was typed');
  });

  step('the pick-and-place program runs, plays, and the box ends where the program put it', async () => {
    const [x, y, z] = above;
    program = [
      '# pick the box and put it down elsewhere',
      'MoveJ 20deg 45deg -180deg 0 45deg 0',
      'Speed 50',
      `MoveL ${x} ${y} ${z - 0.1}`,
      'Grip',
      `MoveL ${x} ${y} ${z}`,
      'MoveJ -20deg 45deg -180deg 0 45deg 0',
      'Release',
      '',
    ].join('\n');
    await setProgram(program);
    await run();
    assert.ok(await page.getByTestId('program-error').isHidden(), await page.getByTestId('program-error').textContent());
    assert.equal(await page.getByTestId('program-problems').locator('li').count(), 0);
    // To the end of the playback: the arm at the place pose, the box under its tool.
    await openTab(page, 'Program');
    const max = await page.getByLabel('Program time', { exact: true }).getAttribute('max');
    await setSlider(page, 'Program time', max);
    assert.ok(Math.abs(Number((await sliders())[0]) + 20) < 1e-3, `joint 1 at the place pose: ${(await sliders())[0]}`);
    const end = await readEe(page);
    near(await boxNow(), [end[0], end[1], end[2] - HALF], 2e-3, 'the box put down under the tool');
    near(await boxAt(), [above[0], above[1], above[2] - 0.1 - HALF], 1e-9, 'the design keeps where the box started');
    // Halfway through the carry it is with the tool, above where it was.
    await setSlider(page, 'Program time', Number(max) * 0.75);
    const [, , zMid] = await boxNow();
    assert.ok(zMid > above[2] - 0.1 - HALF + 0.01, `carried up: z ${zMid}`);
  });

  step('the program samples equal linklab program on the exported design to 1e-9', async () => {
    const design = await download('Export JSON', 'design.json');
    assert.equal(JSON.parse(readFileSync(design, 'utf8')).program, program, 'the design file keeps the program');
    const app = readFileSync(await download('Export program CSV', 'app.csv'), 'utf8').trim().split('\n');
    const q0 = JSON.stringify([0, 45, -180, 0, 45, 0].map((d) => (d * Math.PI) / 180));
    const cli = execFileSync('cargo', ['run', '--quiet', '-p', 'linklab-cli', '--', 'program', '--robot', design, '--q0', q0, '--csv'], {
      cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20,
    }).trim().split('\n');
    assert.equal(app[0], cli[0], 'the same columns');
    assert.equal(app.length, cli.length, 'the same samples');
    for (const k of [1, Math.floor(app.length / 2), app.length - 1]) {
      const a = app[k].split(',').map(Number);
      const c = cli[k].split(',').map(Number);
      a.forEach((v, i) => assert.ok(Math.abs(v - c[i]) <= 1e-9 * Math.max(1, Math.abs(c[i])), `row ${k} column ${app[0].split(',')[i]}: app ${v}, cli ${c[i]}`));
    }
  });

  step('a program with an error names its line and column and changes nothing', async () => {
    const q = await sliders();
    const box = await boxAt();
    const n0 = await runs();
    await setProgram('Home\nMoveJ 0 0 0\nGrip\n');
    await run();
    assert.equal(await page.getByTestId('program-error').textContent(), "line 2, column 12: expected joint 4's value: an angle (rad or deg)");
    assert.equal(await editor().getAttribute('aria-invalid'), 'true');
    assert.equal(await page.locator('.gutter .bad').textContent(), '2');
    assert.deepEqual(await sliders(), q, 'the arm did not move');
    assert.deepEqual(await boxAt(), box, 'the box did not move');
    assert.equal(await runs(), n0, 'nothing ran');
  });

  step('an unreachable target names its line', async () => {
    await setProgram('Home\nMoveL 3 0 0.5\n');
    await run();
    const problems = await page.getByTestId('program-problems').textContent();
    assert.match(problems, /line 2: the target cannot be reached/);
  });

  step('Export Python and Export URDF write what linklab export rtb and linklab urdf export write for the same design', async () => {
    const design = await download('Export JSON', 'for-export.json');
    const cli = (...args) => execFileSync('cargo', ['run', '--quiet', '-p', 'linklab-cli', '--', ...args, '--robot', design], {
      cwd: ROOT, encoding: 'utf8',
    });
    const script = readFileSync(await download('Export Python', 'design.py'), 'utf8');
    assert.equal(script, cli('export', 'rtb'));
    assert.equal(script.match(/rtb\.RevoluteDH\(/g).length, 6, 'the six Puma links');
    const urdf = readFileSync(await download('Export URDF', 'design.urdf'), 'utf8');
    assert.equal(urdf, cli('urdf', 'export'));
    assert.equal(urdf.match(/type="revolute"/g).length, 6, 'six revolute joints');
  });
});

for (const mode of ['webgpu', 'webgl2']) describe(`objects and jogging (${mode})`, { timeout: 10 * WAIT_MS }, () => {
  let browser;
  let page;

  before(async () => {
    let context;
    ({ browser, context } = await openBrowser(mode));
    ({ page } = await openApp(context, { mode }));
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Add box', exact: true }).waitFor({ timeout: WAIT_MS });
  });

  after(async () => {
    await browser?.close();
  });

  const boxAt = async () => {
    const v = await Promise.all(['x', 'y', 'z'].map((a) => page.getByLabel(`box 1 ${a} (m)`, { exact: true }).inputValue()));
    return v.map(Number);
  };
  const joint1 = async () => Number(await page.getByRole('slider', { name: 'L1', exact: true, includeHidden: true }).inputValue());
  /** Presses keys with the focus off every text field, as a user jogging from the 3D view. */
  async function press(...keys) {
    await page.locator('h1').click();
    for (const k of keys) await page.keyboard.press(k);
  }

  const step = story('objects by hand, and jogging');

  step('a box added under the tool is gripped, carried by joint 1, released, and Undo puts it back', async () => {
    const [tx, ty, tz] = await readEe(page);
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Add box', exact: true }).click();
    const start = await boxAt();
    assert.ok(Math.abs(start[0] - tx) < 1e-3 && Math.abs(start[1] - ty) < 1e-3 && Math.abs(start[2] - (tz - HALF)) < 1e-3, `the box under the tool: ${start} vs ${[tx, ty, tz]}`);
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Grip', exact: true }).click();
    assert.equal(await page.getByTestId('gripped').textContent(), 'holding box 1');
    await setSlider(page, 'L1', 30);
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Release', exact: true }).click();
    assert.equal(await page.getByTestId('gripped').textContent(), '');
    const moved = await boxAt();
    const end = await readEe(page);
    assert.ok(Math.hypot(moved[0] - end[0], moved[1] - end[1]) < 1e-3 && Math.abs(moved[2] - (end[2] - HALF)) < 1e-3, `released under the tool: ${moved} vs ${end}`);
    assert.ok(Math.hypot(moved[0] - start[0], moved[1] - start[1]) > 0.05, 'carried by joint 1');
    // Undo takes the release back: the box is held again (its place in the design unchanged);
    // a second Undo takes the grip back, with the arm as it was then (joint 1 at 0°).
    await page.getByRole('button', { name: 'Undo', exact: true }).click();
    const back = await boxAt();
    back.forEach((v, k) => assert.ok(Math.abs(v - start[k]) < 1e-9, `Undo puts it back: ${back} vs ${start}`));
    await openTab(page, 'Program');
    assert.equal(await page.getByTestId('gripped').textContent(), 'holding box 1');
    assert.ok(Math.abs((await joint1()) - 30) < 1e-9, 'the arm as it was at the release');
    await page.getByRole('button', { name: 'Undo', exact: true }).click();
    assert.equal(await page.getByTestId('gripped').textContent(), '');
    assert.ok(Math.abs(await joint1()) < 1e-9, 'the arm as it was at the grip');
    // Away from the box, "Grip" says so.
    await setSlider(page, 'L1', 30);
    await openTab(page, 'Program');
    await page.getByRole('button', { name: 'Grip', exact: true }).click();
    assert.match(await alertText(page) ?? '', /touches no object/, 'joint 1 at 30°: the tool is away from the box');
  });

  step('a box dragged in the 3D view follows the pointer, and Undo takes the drag back in one step', async () => {
    const start = await boxAt();
    const canvas = page.getByTestId('viewport');
    await page.waitForFunction(() => /^[\d.]+,[\d.]+/.test(document.querySelector('[data-testid=viewport]')?.dataset.objects ?? ''), null, { timeout: WAIT_MS });
    const [x, y] = (await canvas.getAttribute('data-objects')).split(';')[0].split(',').map(Number);
    await canvas.scrollIntoViewIfNeeded();
    const box = await canvas.boundingBox();
    await page.mouse.move(box.x + x, box.y + y);
    await page.mouse.down();
    for (let i = 1; i <= 10; i++) await page.mouse.move(box.x + x + 6 * i, box.y + y - 2 * i);
    await page.mouse.up();
    const dropped = await boxAt();
    const moved = Math.hypot(...dropped.map((v, k) => v - start[k]));
    assert.ok(moved > 0.02, `the box moved with the pointer: ${start} → ${dropped}`);
    const [nx, ny] = (await canvas.getAttribute('data-objects')).split(';')[0].split(',').map(Number);
    assert.ok(Math.hypot(nx - (x + 60), ny - (y - 20)) < 3, `its centre stays under the pointer: (${nx}, ${ny}) vs (${x + 60}, ${y - 20})`);
    await page.getByRole('button', { name: 'Undo', exact: true }).click();
    const back = await boxAt();
    back.forEach((v, k) => assert.ok(Math.abs(v - start[k]) < 1e-9, `Undo puts it back: ${back} vs ${start}`));
  });

  step('the arrow keys jog the selected joint by the step, stop at its limit, and a burst is one Undo step', async () => {
    await setSlider(page, 'L1', 0);
    await press('1', 'ArrowRight', 'ArrowRight');
    assert.ok(Math.abs(await joint1() - 2) < 1e-6, `two 1° steps: ${await joint1()}`);
    await openTab(page, 'Joints');
    const max = Number(await page.getByRole('slider', { name: 'L1', exact: true }).getAttribute('max'));
    await setSlider(page, 'L1', max - 0.5);
    await page.waitForTimeout(800);
    await press('ArrowRight', 'ArrowRight');
    assert.ok(Math.abs(await joint1() - max) < 1e-6, `at the limit: ${await joint1()} vs ${max}`);
    assert.equal(await alertText(page), 'Joint 1 is at its upper limit: the jog stopped.');
    await page.keyboard.press('Control+z');
    assert.ok(Math.abs(await joint1() - (max - 0.5)) < 1e-6, `Undo takes back the burst: ${await joint1()}`);
  });

  step('in the base frame, Page Up jogs the tool 5 mm up', async () => {
    await setSlider(page, 'L1', 0);
    await openTab(page, 'Joints');
    await page.getByLabel('Jog mode', { exact: true }).selectOption('base');
    const before = await readEe(page);
    await press('PageUp');
    const after = await readEe(page);
    assert.ok(Math.abs(after[2] - before[2] - 0.005) < 2e-4 && Math.abs(after[0] - before[0]) < 2e-4, `${before} → ${after}`);
    assert.equal(await alertText(page), null, 'no error');
  });
});
