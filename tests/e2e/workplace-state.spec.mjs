// End-to-end: the workplace's plots beside the moving arm, and state with one owner, in both
// builds at 1366 × 768. "Play" moves the arm in the visible view (its pixels change) while the
// plot's time cursor advances, with view and plot both inside the window; a click on a plot moves
// the arm to that time; a legend entry hides and shows its joint's curve; a link colour change
// keeps the computed trajectory and the camera (the user's zoom); deleting an object before a
// gripped one keeps the grip on the same object, and Undo restores both.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { PNG } from 'pngjs';
import { WAIT_MS, openBrowser, openApp, story, setSlider, openTab, readEe, frames, waitFramesAbove } from './helpers.mjs';
import { diffFraction } from './image.mjs';

for (const mode of ['webgpu', 'webgl2']) {
  describe(`plots beside the arm, state with one owner (${mode})`, { timeout: 10 * WAIT_MS }, () => {
    let browser;
    let page;
    let errors;

    before(async () => {
      let context;
      ({ browser, context } = await openBrowser(mode, { viewport: { width: 1366, height: 768 } }));
      ({ page, errors } = await openApp(context, { mode }));
    });
    after(async () => {
      await browser?.close();
    });

    const button = (name) => page.getByRole('button', { name, exact: true });
    const canvas = () => page.getByTestId('viewport');
    const shot = async () => PNG.sync.read(await canvas().screenshot());
    const plot = () => page.locator('#panel-trajectory').getByRole('figure', { name: 'Joint position', exact: true });
    /** The time cursor's x on the joint position plot (viewBox units), or null when none. */
    const cursorX = () => plot().locator('svg.tplot-cursor line.cursor').getAttribute('x1', { timeout: 2_000 }).then(Number).catch(() => null);
    const computes = () => page.evaluate(() => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes));
    const lines = () => plot().locator('svg[role=img] polyline').count();
    const toolOnView = async () => ['data-tool-x', 'data-tool-y'].map(async (a) => Number(await canvas().getAttribute(a)));
    /** Waits for the view's next frame (there is none when nothing changed: then for 1 s), so
     * that its attributes and pixels show the latest state. */
    const settle = async () => {
      const n = await frames(page);
      await waitFramesAbove(page, n, 1_000).catch(() => {});
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    };

    const step = story(`plots beside the arm, state with one owner (${mode})`);

    step('three way-points planned', async () => {
      for (const [k, [l2, l3]] of [[0, 0], [40, -30], [70, -60]].entries()) {
        await setSlider(page, 'L2', l2);
        await setSlider(page, 'L3', l3);
        await openTab(page, 'Trajectory');
        await button('Add way-point').click();
        await page.getByLabel(`Way-point ${k + 1} x (m)`, { exact: true }).waitFor({ timeout: 5_000 });
      }
      const n0 = await computes();
      await button('Compute').click();
      await page.waitForFunction((n) => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes) > n, n0, { timeout: 30_000 });
      assert.equal(await lines(), 6, 'one curve per joint');
    });

    step('"Play" moves the arm in the visible view while the plot cursor advances', async () => {
      await openTab(page, 'Trajectory');
      const inWindow = (b) => b && b.x >= 0 && b.y >= 0 && b.x + b.width <= 1366 + 1 && b.y + b.height <= 768 + 1;
      assert.ok(inWindow(await canvas().boundingBox()), 'the view is inside the window');
      assert.ok(inWindow(await plot().locator('svg[role=img]').boundingBox()), 'the plot is inside the window beside it');
      const x0 = await cursorX();
      const before = await shot();
      await button('Play').click();
      const seen = [];
      for (let k = 0; k < 3; k++) {
        await page.waitForTimeout(350);
        seen.push({ x: await cursorX(), png: await shot() });
      }
      assert.ok(seen[0].x > x0 && seen[1].x > seen[0].x, `the cursor advances: ${x0} → ${seen.map((s) => s.x).join(' → ')}`);
      const moved = diffFraction(before, seen[1].png);
      assert.ok(moved > 0.005, `the arm's pixels change while it plays (${(100 * moved).toFixed(2)} % of the view)`);
      await page.waitForFunction(() => document.querySelector('[data-testid=playback-time]')?.textContent === '2 s', null, { timeout: 10_000 });
    });

    step('a click on the plot moves the arm to that time, and the cursor to the click', async () => {
      const svg = plot().locator('svg[role=img]');
      const box = await svg.boundingBox();
      const at = async (frac) => {
        await page.mouse.click(box.x + box.width * frac, box.y + box.height / 2);
        await settle();
        return { t: Number((await page.getByTestId('playback-time').textContent()).replace(' s', '')), ee: await readEe(page), x: await cursorX() };
      };
      const early = await at(0.2);
      const late = await at(0.9);
      assert.ok(early.t < late.t, `later on the plot, later in time: ${early.t} s, ${late.t} s`);
      assert.ok(Math.hypot(...early.ee.map((v, k) => v - late.ee[k])) > 0.02, `the tool moved: ${early.ee} → ${late.ee}`);
      // The cursor sits where the click was (in the viewBox's units).
      const viewBoxW = await svg.evaluate((el) => el.viewBox.baseVal.width);
      assert.ok(Math.abs(late.x - 0.9 * viewBoxW) < 0.03 * viewBoxW, `the cursor at the click: ${late.x} of ${viewBoxW}`);
      const again = await at(0.2);
      assert.deepEqual(again.ee, early.ee, 'the same time, the same pose');
    });

    step('a legend entry hides and shows its joint\'s curve', async () => {
      const key = plot().getByRole('button', { name: 'L2', exact: true });
      assert.equal(await key.getAttribute('aria-pressed'), 'true');
      await key.click();
      assert.equal(await key.getAttribute('aria-pressed'), 'false');
      await page.waitForFunction(() => document.querySelectorAll('#panel-trajectory figure[aria-label="Joint position"] svg[role=img] polyline').length === 5, null, { timeout: 5_000 });
      await key.click();
      await page.waitForFunction(() => document.querySelectorAll('#panel-trajectory figure[aria-label="Joint position"] svg[role=img] polyline').length === 6, null, { timeout: 5_000 });
    });

    step('a link colour change keeps the computed trajectory and the camera', async () => {
      // The user's zoom: the wheel over the view.
      const box = await canvas().boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.wheel(0, -400);
      await settle();
      const zoomed = await Promise.all(await toolOnView());
      const n = await computes();
      const before = await shot();
      await openTab(page, 'Design');
      await page.getByLabel('Link 2 name', { exact: true }).focus(); // selects link 2: its properties
      const colour = page.getByLabel('L2 colour', { exact: true });
      await colour.evaluate((el) => {
        el.value = '#ff00ff';
        el.dispatchEvent(new Event('input', { bubbles: true }));
        el.dispatchEvent(new Event('change', { bubbles: true }));
      });
      await settle();
      const after = await shot();
      assert.ok(diffFraction(before, after) > 0.001, 'the link is drawn in its new colour');
      const now = await Promise.all(await toolOnView());
      assert.ok(Math.hypot(now[0] - zoomed[0], now[1] - zoomed[1]) < 0.5, `the camera kept the zoom: the tool at ${now} (was ${zoomed})`);
      await openTab(page, 'Trajectory');
      assert.equal(await computes(), n, 'not computed again');
      assert.equal(await lines(), 6, 'the plots still show the plan');
      const t0 = await page.getByTestId('playback-time').textContent();
      await button('Play').click();
      await page.waitForFunction((t) => document.querySelector('[data-testid=playback-time]')?.textContent !== t, t0, { timeout: 5_000 });
      assert.equal(await page.getByRole('alert').count(), 0, 'no "compute first" error');
      await page.locator('#panel-trajectory').getByRole('button', { name: 'Pause', exact: true }).click();
      await button('Fit arm').click();
      await settle();
    });

    step('deleting an object before a gripped one keeps the grip on the same object; Undo restores both', async () => {
      await openTab(page, 'Program');
      await button('Add box').click();
      await page.getByLabel('box 1 x (m)', { exact: true }).fill('0.9');
      await page.getByLabel('box 1 x (m)', { exact: true }).press('Enter');
      await page.waitForFunction(() => document.querySelector('input[aria-label="box 1 x (m)"]')?.value === '0.9', null, { timeout: 5_000 });
      await button('Add sphere').click();
      await button('Grip').click();
      const gripped = page.getByTestId('gripped');
      assert.equal(await gripped.textContent(), 'holding sphere 2');
      const rows = () => page.locator('table[aria-label=Objects] tbody tr').count();
      await page.locator('table[aria-label=Objects] tbody tr').first().getByRole('button', { name: 'Delete', exact: true }).click();
      await page.waitForFunction(() => document.querySelectorAll('table[aria-label=Objects] tbody tr').length === 1, null, { timeout: 5_000 });
      assert.equal(await gripped.textContent(), 'holding sphere 2', 'still the sphere');
      // It moves with the tool: its centre stays at the tool on the view.
      await setSlider(page, 'L1', 25);
      await settle();
      const [tx, ty] = await Promise.all(await toolOnView());
      const [ox, oy] = (await canvas().getAttribute('data-objects')).split(';')[0].split(',').map(Number);
      assert.ok(Math.hypot(ox - tx, oy - ty) < 40, `the sphere is carried at the tool: (${ox}, ${oy}) vs (${tx}, ${ty})`);
      await setSlider(page, 'L1', 0);
      await button('Undo').click(); // the slider moves are not Undo steps: this takes the delete back
      await page.waitForFunction(() => document.querySelectorAll('table[aria-label=Objects] tbody tr').length === 2, null, { timeout: 5_000 });
      await openTab(page, 'Program');
      assert.equal(await rows(), 2, 'the box is back');
      assert.equal(await gripped.textContent(), 'holding sphere 2', 'and the grip is on the sphere, not on the box now at its index');
      await button('Undo').click();
      assert.equal(await gripped.textContent(), '', 'Undo takes the grip back');
      assert.deepEqual(errors.pageErrors, []);
    });
  });
}
