// End-to-end: a real arm imported from a public URDF file — the UR10 of
// tests/fixtures/urdf-corpus (example-robot-data, byte for byte) — is a first-class arm, in both
// builds: it is drawn at its size, the drag-IK handle moves it, a trajectory with each of the
// three interpolations computes, the keyboard jogs it, the manipulability ellipsoid shows, a
// program's MoveL runs on it and an unreachable one is named as a sentence, the simulation and
// the workspace run on it, and the share link reopens it.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { fileURLToPath } from 'node:url';
import pngjs from 'pngjs';
import { WAIT_MS, openBrowser, openApp, readEe, setSlider, story, dragToolHandle, openTab } from './helpers.mjs';
import { colouredBox } from './image.mjs';

const { PNG } = pngjs;
const UR10 = fileURLToPath(new URL('../fixtures/urdf-corpus/ur10.urdf', import.meta.url));
const JOINTS = ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint', 'wrist_2_joint', 'wrist_3_joint'];

for (const mode of ['webgpu', 'webgl2']) {
  describe(`an imported UR10 (${mode})`, { timeout: 10 * WAIT_MS }, () => {
    let browser;
    let context;
    let page;
    let errors;

    before(async () => {
      ({ browser, context } = await openBrowser(mode));
      ({ page, errors } = await openApp(context, { mode }));
    });
    after(async () => {
      await browser?.close();
    });

    const button = (name) => page.getByRole('button', { name, exact: true });
    const status = () => page.evaluate(() => document.querySelector('[role=status]')?.textContent ?? '');
    const shot = async () => PNG.sync.read(await page.getByTestId('viewport').screenshot({ timeout: WAIT_MS }));
    const near = (a, b, tol) => a.every((v, k) => Math.abs(v - b[k]) <= tol);

    const step = story(`an imported UR10 (${mode})`);

    step('Import URDF reads the chain from the file as published', async () => {
      const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
      await openTab(page, 'Files');
      await button('Import URDF').click();
      await (await chooser).setFiles(UR10);
      await page.waitForFunction(() => /Imported ur10\.urdf/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      assert.match(await status(), /^Imported ur10\.urdf: 6 joints, from world to /);
      for (const j of JOINTS) await page.getByRole('slider', { name: j, exact: true, includeHidden: true }).waitFor({ state: 'attached', timeout: WAIT_MS });
      assert.deepEqual(errors.pageErrors, []);
    });

    step('it is drawn at its size: the grid in a round size near a tenth of its reach, the arm across the view', async () => {
      // The reach bound of this file's chain (its joint origins and the tool) is 1.88 m: a tenth
      // is 0.19 m, the nearest 1-2-5 size 200 mm. (Summing DH lengths, as before, gave about 0
      // for an imported arm: a hairline arm over a 20 mm grid.)
      await page.waitForFunction(() => document.querySelector('[data-testid=grid-scale]')?.textContent === 'grid 200 mm', null, { timeout: WAIT_MS });
      // Bend the arm so that it is seen side on, not end on.
      for (const [j, v] of [['shoulder_lift_joint', -60], ['elbow_joint', 90], ['wrist_2_joint', 45]]) await setSlider(page, j, v);
      await page.waitForTimeout(500);
      const box = colouredBox(await shot());
      assert.ok(Math.max(box.w, box.h) >= 0.25, `the arm's coloured pixels span ${JSON.stringify(box)} of the view`);
    });

    step('the drag-IK handle moves the tool, and Undo puts it back', async () => {
      const { before, after } = await dragToolHandle(page);
      const moved = Math.hypot(...after.map((v, k) => v - before[k]));
      assert.ok(moved > 0.02, `the tool moved ${moved} m`);
      await button('Undo').click();
      assert.ok(near(await readEe(page), before, 1e-9), 'Undo puts the tool back');
    });

    step('a trajectory through three poses, one segment of each interpolation, computes and reaches each', async () => {
      const poses = [[-60, 90, 45], [-45, 70, 30], [-70, 100, 60]];
      for (const [i, [lift, elbow, wrist]] of poses.entries()) {
        for (const [j, v] of [['shoulder_lift_joint', lift], ['elbow_joint', elbow], ['wrist_2_joint', wrist]]) await setSlider(page, j, v);
        await openTab(page, 'Trajectory');
        await button('Add way-point').click();
        await openTab(page, 'Trajectory');
        await page.getByLabel(`Way-point ${i + 1} x (m)`, { exact: true }).waitFor({ timeout: 5_000 });
      }
      const rows = page.locator('table[aria-label="Way-points"] tbody tr');
      await rows.nth(1).locator('select[aria-label=Interpolation]').selectOption('joint_trapezoidal');
      await rows.nth(2).locator('select[aria-label=Interpolation]').selectOption('cartesian_line');
      const computes = () => page.evaluate(() => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes));
      const n0 = await computes();
      await openTab(page, 'Trajectory');
      await button('Compute').click();
      await page.waitForFunction((n) => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes) > n, n0, { timeout: 30_000 });
      const statuses = await rows.evaluateAll((trs) => trs.map((tr) => tr.querySelector('td.status').textContent));
      assert.deepEqual(statuses, ['converged', 'converged', 'converged']);
      assert.equal(await page.getByTestId('segment-problems').textContent(), '', 'no segment problem');
    });

    step('the keyboard jogs the tool 5 mm up in the base frame', async () => {
      await openTab(page, 'Joints');
      await page.getByLabel('Jog mode', { exact: true }).selectOption('base');
      const before = await readEe(page);
      await page.locator('h1').click();
      await page.keyboard.press('PageUp');
      await page.waitForFunction((z) => Math.abs(Number(document.querySelector('[data-testid=ee-z]')?.textContent) - z - 0.005) < 2e-4, before[2], { timeout: 5_000 });
      const after = await readEe(page);
      assert.ok(Math.abs(after[0] - before[0]) < 2e-4 && Math.abs(after[1] - before[1]) < 2e-4, `${before} → ${after}`);
    });

    step('the manipulability ellipsoid is drawn at the tool', async () => {
      await page.getByLabel('Manipulability ellipsoid').check();
      await page.waitForFunction(() => /m\/s/.test(document.querySelector('[data-testid=ellipsoid]')?.textContent ?? ''), null, { timeout: 5_000 });
      const axes = (await page.getByTestId('ellipsoid').textContent()).replace(/^.*: /, '').replace(/ m\/s.*$/, '').split(', ').map(Number);
      assert.equal(axes.length, 3);
      // About a metre per second per rad/s at the tool of a 1.3 m arm, not a hairline's.
      assert.ok(axes[0] > 0.3 && axes[0] < 5, `semi-axes ${axes} m/s`);
      await page.getByLabel('Manipulability ellipsoid').uncheck();
    });

    step('a program moves it along a straight line; an unreachable MoveL is named as a sentence', async () => {
      await openTab(page, 'Program');
      const editor = page.getByRole('textbox', { name: 'Program', exact: true });
      const runs = () => page.getByTestId('program-runs').evaluate((el) => Number(el.dataset.runs));
      const run = async (text) => {
        await editor.fill(text);
        await editor.blur();
        const n0 = await runs();
        await openTab(page, 'Program');
        await button('Run program').click();
        await page.waitForFunction((n) => Number(document.querySelector('[data-testid=program-runs]').dataset.runs) > n
          || !document.querySelector('[data-testid=program-error]').hidden, n0, { timeout: 30_000 });
      };
      const [x, y, z] = await readEe(page);
      await run(`MoveJ 0 -60deg 90deg 0 45deg 0\nMoveL ${x} ${y} ${z - 0.2}\n`);
      assert.ok(await page.getByTestId('program-error').isHidden(), 'the program compiles');
      assert.doesNotMatch(await page.getByTestId('program-problems').textContent(), /line/);
      await page.waitForFunction((zz) => Math.abs(Number(document.querySelector('[data-testid=ee-z]')?.textContent) - zz) < 1e-6, z - 0.2, { timeout: 30_000 });
      assert.ok(near(await readEe(page), [x, y, z - 0.2], 1e-6), 'the tool ends 0.2 m lower');
      await run('MoveJ 0 -60deg 90deg 0 45deg 0\nMoveL 5 0 0.5\n');
      assert.match(await page.getByTestId('program-problems').textContent(), /line 2: the target cannot be reached/);
    });

    step('the simulation and the workspace run on it', async () => {
      const runs = () => page.getByTestId('sim-stop').evaluate((el) => Number(el.dataset.runs));
      const n0 = await runs();
      await openTab(page, 'Simulation');
      await button('Simulate').click();
      await page.waitForFunction((n) => Number(document.querySelector('[data-testid=sim-stop]').dataset.runs) > n, n0, { timeout: 60_000 });
      const plot = page.getByRole('figure', { name: 'Simulated joint values' });
      assert.ok((await plot.locator('polyline').count()) >= 6, 'a curve per joint');
      await openTab(page, 'Workspace');
      await button('Workspace').click();
      await page.waitForFunction(() => Number(document.querySelector('[data-testid=workspace-legend]')?.dataset.samples) > 0, null, { timeout: 60_000 });
      assert.match(await page.getByTestId('workspace-legend').textContent(), /^manipulability 0 /);
    });

    step('the share link reopens the same arm at the same joint values', async () => {
      for (const [j, v] of [['shoulder_pan_joint', 30], ['shoulder_lift_joint', -45]]) await setSlider(page, j, v);
      const ee = await readEe(page);
      await openTab(page, 'Files');
      await button('Copy link').click();
      const field = page.locator('input[aria-label="Share link"]');
      await field.waitFor({ state: 'visible', timeout: 10_000 });
      const url = await field.inputValue();
      assert.match(url, /#d=4?[0-9]\./, `a share link: ${url.slice(0, 80)}`);
      const other = await context.newPage();
      await other.goto(url);
      await openTab(other, 'Joints');
      await other.getByRole('slider', { name: 'wrist_3_joint', exact: true }).waitFor({ state: 'attached', timeout: WAIT_MS });
      assert.ok(near(await readEe(other), ee, 1e-4), 'the tool where it was in the page that made the link');
      await other.close();
      assert.deepEqual(errors.pageErrors, []);
    });
  });
}
