// End-to-end: the trajectory panel on the Puma 560. Way-points typed into the "Way-points"
// table compute with a status per point; playback moves the arm; the plots' last values and the
// samples CSV equal `linklab plan` on the exported design file; an unreachable point and a wrist
// singularity say so; the way-point CSV round-trips and a bad one changes nothing; a share link
// reopens the way-points; the plots export as PNG and SVG files.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { WAIT_MS, openBrowser, openApp, waitForAlert, story, metric, setSlider, openTab } from './helpers.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const DEG = 180 / Math.PI;

/** The way-points to type: x, y, z (m) and roll, pitch, yaw (°), Cartesian lines after the first. */
const POSES = [
  [0.45, 0.15, 0.3, 0, 90, 0],
  [0.45, -0.15, 0.3, 0, 90, 0],
  [0.35, -0.15, 0.45, 0, 90, 0],
];
const NAMES = ['x', 'y', 'z', 'roll', 'pitch', 'yaw'];

/** The way-point table as data: per row, its time and every value cell (as shown). */
async function readWaypoints(page) {
  return page.evaluate(() => {
    const table = document.querySelector('table[aria-label="Way-points"]');
    return [...table.querySelectorAll('tbody tr')].map((tr) => ({
      cells: Object.fromEntries([...tr.querySelectorAll('input')].map((i) => [i.getAttribute('aria-label'), i.value])),
      interp: tr.querySelector('select[aria-label=Interpolation]').value,
      status: tr.querySelector('td.status').textContent,
      failed: tr.classList.contains('failed'),
    }));
  });
}

async function setCell(page, label, value) {
  const cell = page.getByLabel(label, { exact: true });
  await cell.fill(String(value));
  await cell.press('Enter');
  await page.waitForFunction(([l, v]) => {
    const el = [...document.querySelectorAll('table[aria-label="Way-points"] input')].find((i) => i.getAttribute('aria-label') === l);
    return el && Number(el.value) === v;
  }, [label, Number(value)], { timeout: 5_000 });
}

async function statuses(page) {
  return (await readWaypoints(page)).map((r) => r.status);
}

/** Clicks Compute and waits until the plan is applied, the plots included. */
async function compute(page) {
  const computes = () => page.evaluate(() => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes));
  const n0 = await computes();
  await openTab(page, 'Trajectory');
  await page.getByRole('button', { name: 'Compute', exact: true }).click();
  await page.waitForFunction((n) => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes) > n, n0, { timeout: 20_000 });
  assert.ok([...(await statuses(page))].every((s) => s !== 'not computed'), 'every way-point has a status');
}

for (const mode of ['webgpu', 'webgl2']) describe(`the trajectory panel (${mode})`, { timeout: 10 * WAIT_MS }, () => {
  let browser;
  let context;
  let page;
  let errors;
  let dir;

  before(async () => {
    dir = mkdtempSync(join(tmpdir(), 'linklab-traj-'));
    ({ browser, context } = await openBrowser(mode));
    ({ page, errors } = await openApp(context, { mode }));
  });

  after(async () => {
    await browser?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  async function download(button, file, within = page) {
    const tab = { 'Export JSON': 'Files', 'Export simulation CSV': 'Simulation', 'Export samples CSV': 'Trajectory', 'Export CSV': 'Trajectory' }[button];
    if (tab) await openTab(page, tab);
    const d = page.waitForEvent('download', { timeout: 10_000 });
    await within.getByRole('button', { name: button, exact: true }).click();
    const path = join(dir, file);
    await (await d).saveAs(path);
    return path;
  }

  const step = story(`a 3-way-point Cartesian trajectory on the Puma 560 (${mode})`);

  step('three way-points typed into the table compute, every point converged', async () => {
    for (let i = 0; i < POSES.length; i++) {
      await openTab(page, 'Trajectory');
      await page.getByRole('button', { name: 'Add way-point', exact: true }).click();
      await openTab(page, 'Trajectory');
      await page.getByLabel(`Way-point ${i + 1} x (m)`, { exact: true }).waitFor({ timeout: 5_000 });
      for (let k = 0; k < 6; k++) {
        const unit = k < 3 ? 'm' : '°';
        await setCell(page, `Way-point ${i + 1} ${NAMES[k]} (${unit})`, POSES[i][k]);
      }
      if (i > 0) {
        await page.locator('table[aria-label="Way-points"] tbody tr').nth(i).locator('select[aria-label=Interpolation]').selectOption('cartesian_line');
      }
    }
    const rows = await readWaypoints(page);
    assert.deepEqual(rows.map((r) => r.cells[`Way-point ${rows.indexOf(r) + 1} t (s)`]), ['0', '1', '2']);
    assert.deepEqual(rows.map((r) => r.interp), ['joint_quintic', 'cartesian_line', 'cartesian_line']);
    await compute(page);
    assert.deepEqual(await statuses(page), ['converged', 'converged', 'converged']);
  });

  step('playback moves the arm and scrubbing sets the time', async () => {
    const x0 = await page.getByTestId('ee-x').textContent();
    await openTab(page, 'Trajectory');
    await page.getByLabel('Speed', { exact: true }).selectOption('4');
    await openTab(page, 'Trajectory');
    await page.getByRole('button', { name: 'Play', exact: true }).click();
    await page.waitForFunction(() => /^2 s$/.test(document.querySelector('[data-testid=playback-time]').textContent), null, { timeout: 10_000 });
    assert.notEqual(await page.getByTestId('ee-x').textContent(), x0, 'the arm moved');
    await openTab(page, 'Trajectory');
    await page.getByLabel('Playback time', { exact: true }).evaluate((el) => {
      el.value = '1';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await page.waitForFunction(() => /^1 s$/.test(document.querySelector('[data-testid=playback-time]').textContent), null, { timeout: 5_000 });
    // At t = 1 s the tool is at way-point 2.
    const x = Number(await page.getByTestId('ee-x').textContent());
    assert.ok(Math.abs(x - POSES[1][0]) < 1e-4, `tool x at t = 1 s is ${x}`);
    // Clicking a plot scrubs too.
    const plot = page.getByRole('figure', { name: 'Joint position', exact: true }).locator('svg[role=img]');
    const box = await plot.boundingBox();
    await page.mouse.click(box.x + box.width * 0.98, box.y + box.height / 2);
    const t = Number((await page.getByTestId('playback-time').textContent()).replace(' s', ''));
    assert.ok(t > 1.8, `a click near the right end of the plot scrubs to ${t} s`);
    assert.match(await page.getByTestId('plot-hover').textContent(), /^Joint position at t = /);
  });

  step('the samples equal linklab plan on the exported design file to 1e-9', async () => {
    const design = await download('Export JSON', 'design.json');
    const samples = readFileSync(await download('Export samples CSV', 'samples.csv'), 'utf8').trim().split('\n');
    const planned = execFileSync('cargo', ['run', '--quiet', '-p', 'linklab-cli', '--', 'plan', '--robot', design, '--csv'], { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20 }).trim().split('\n');
    assert.equal(samples[0], planned[0], 'the same columns');
    assert.equal(samples.length, planned.length, 'the same samples');
    for (const k of [1, Math.floor(samples.length / 2), samples.length - 1]) {
      const a = samples[k].split(',').map(Number);
      const b = planned[k].split(',').map(Number);
      a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) <= 1e-9 * Math.max(1, Math.abs(b[i])), `row ${k}, column ${samples[0].split(',')[i]}: ${v} vs ${b[i]}`));
    }
  });

  step('the plots export as PNG and SVG files', async () => {
    const figure = page.getByRole('figure', { name: 'Joint torque', exact: true });
    const svg = readFileSync(await download('Export SVG', 'torque.svg', figure), 'utf8');
    assert.match(svg, /^<svg[^>]*xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    assert.equal((svg.match(/<polyline /g) || []).length, 6, 'one line per joint');
    const png = readFileSync(await download('Export PNG', 'torque.png', figure));
    assert.deepEqual([...png.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], 'a PNG signature');
    assert.ok(png.length > 2000, `a PNG of ${png.length} bytes`);
  });

  step('the way-point CSV round-trips exactly; a bad CSV changes nothing and names the cells', async () => {
    const before = await readWaypoints(page);
    const path = await download('Export CSV', 'waypoints.csv');
    const text = readFileSync(path, 'utf8');
    assert.match(text.split('\n')[0], /^t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,q1_rad/);
    // Through the button, as a user picks the file: its click on the hidden input must not
    // re-enter the toolbar's handler (that threw "closure invoked recursively" into the page).
    const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
    await openTab(page, 'Trajectory');
    await page.getByRole('button', { name: 'Import CSV', exact: true }).click();
    await (await chooser).setFiles(path);
    await page.waitForFunction(() => /Imported the way-points/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: 5_000 });
    assert.deepEqual((await readWaypoints(page)).map((r) => r.cells), before.map((r) => r.cells));
    assert.deepEqual(errors.pageErrors, [], 'no error thrown into the page');
    const bad = join(dir, 'bad.csv');
    writeFileSync(bad, 't_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,interp\n0,0.4,0,0.3,0,0,0,joint_quintic\nsoon,0.4,0,0.3,0,0,0,spline\n');
    await page.locator('input[type=file][accept^=".csv"]').setInputFiles(bad);
    const msg = await waitForAlert(page);
    assert.match(msg, /bad\.csv was not imported/);
    assert.match(msg, /row 3, column t_s/);
    assert.match(msg, /row 3, column interp/);
    assert.deepEqual((await readWaypoints(page)).map((r) => r.cells), before.map((r) => r.cells), 'nothing changed');
  });

  step('the share link reopens the design with the same way-points', async () => {
    const before = await readWaypoints(page);
    await openTab(page, 'Files');
    await page.getByRole('button', { name: 'Copy link', exact: true }).click();
    const field = page.locator('input[aria-label="Share link"]');
    await field.waitFor({ state: 'visible', timeout: 10_000 });
    const url = await field.inputValue();
    const other = await context.newPage();
    await other.goto(url, { waitUntil: 'load', timeout: WAIT_MS });
    await openTab(other, 'Trajectory');
    await other.getByRole('table', { name: 'Way-points' }).locator('tbody tr').nth(2).waitFor({ timeout: WAIT_MS });
    assert.deepEqual((await readWaypoints(other)).map((r) => [r.cells, r.interp]), before.map((r) => [r.cells, r.interp]));
    await other.close();
  });

  step('Compute of a 1000- and a 10,000-sample Cartesian trajectory (figures: time and longest main-thread task)', async (t) => {
    await openTab(page, 'Trajectory');
    const rate = page.getByLabel('Samples per second', { exact: true });
    for (const [hz, samples] of [[500, 1001], [5000, 10001]]) {
      await rate.fill(String(hz));
      await rate.press('Enter');
      await page.waitForFunction((v) => [...document.querySelectorAll('label')]
        .some((l) => l.textContent.startsWith('Samples per second') && l.querySelector('input')?.value === String(v)), hz, { timeout: 5_000 });
      const runs = [];
      for (let k = 0; k < 3; k++) {
        runs.push(await page.evaluate(async () => {
          const long = [];
          const observer = new PerformanceObserver((list) => long.push(...list.getEntries().map((e) => e.duration)));
          observer.observe({ type: 'longtask' });
          const table = document.querySelector('table[aria-label="Way-points"]');
          const n0 = Number(table.dataset.computes);
          const button = [...document.querySelectorAll('button')].find((b) => b.textContent === 'Compute');
          const t0 = performance.now();
          button.click();
          // Applied: the new plan is in the table and the plots; drawn: the next frame after it.
          await new Promise((resolve) => {
            const poll = () => (Number(table.dataset.computes) > n0 ? resolve() : setTimeout(poll, 0));
            poll();
          });
          const applied = performance.now() - t0;
          await new Promise((r) => requestAnimationFrame(() => r()));
          const drawn = performance.now() - t0;
          observer.disconnect();
          return { applied, drawn, longest: long.length ? Math.max(...long) : 0 };
        }));
      }
      const lines = readFileSync(await download('Export samples CSV', `samples-${hz}.csv`), 'utf8').trim().split('\n');
      assert.equal(lines.length - 1, samples, `${samples} samples at ${hz} per second`);
      const med = (key) => runs.map((r) => r[key]).sort((a, b) => a - b)[1];
      const longest = Math.max(...runs.map((r) => r.longest));
      metric(`trajectory_compute_ms_${samples - 1}_${mode}`, { samples, applied_median: med('applied'), drawn_median: med('drawn'), longest_task_ms: longest });
      t.diagnostic(
        `Compute, ${samples} samples (2 Cartesian segments, Puma 560, with torques): median ${med('applied').toFixed(1)} ms until applied, ` +
          `${med('drawn').toFixed(1)} ms until the next frame; longest main-thread task ${longest ? longest.toFixed(1) + ' ms' : 'under 50 ms (no long task)'}`,
      );
    }
    await rate.fill('100');
    await rate.press('Enter');
  });

  step('a long Compute shows its progress and Cancel stops it, keeping the last plan', async () => {
    await openTab(page, 'Trajectory');
    const rate = page.getByLabel('Samples per second', { exact: true });
    await setCell(page, 'Way-point 3 t (s)', 30);
    await rate.fill('10000');
    await rate.press('Enter');
    await openTab(page, 'Trajectory');
    await page.getByRole('button', { name: 'Compute', exact: true }).click();
    const cancel = page.getByRole('button', { name: 'Cancel', exact: true });
    await cancel.waitFor({ timeout: 10_000 });
    await openTab(page, 'Trajectory');
    assert.ok(await page.getByLabel('Compute progress', { exact: true }).isVisible(), 'a progress bar');
    await cancel.click();
    await page.waitForFunction(() => /Compute was cancelled/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: 10_000 });
    assert.equal(await cancel.count(), 0, 'the progress bar and Cancel go');
    await setCell(page, 'Way-point 3 t (s)', 2);
    await rate.fill('100');
    await rate.press('Enter');
    await compute(page);
    assert.deepEqual(await statuses(page), ['converged', 'converged', 'converged']);
  });

  step('an unreachable way-point is flagged and the others still compute', async () => {
    await setCell(page, 'Way-point 2 x (m)', 3);
    await compute(page);
    const rows = await readWaypoints(page);
    assert.match(rows[1].status, /^unreachable \(position error [0-9.]+ m/);
    assert.ok(rows[1].failed, 'the failed point is highlighted');
    assert.equal(rows[0].status, 'converged');
    assert.equal(rows[2].status, 'converged');
    assert.match(await page.getByTestId('segment-problems').textContent(), /way-point 2 cannot be reached/);
    await setCell(page, 'Way-point 2 x (m)', POSES[1][0]);
  });

  step('a way-point at a wrist singularity says "near a singularity"', async () => {
    // Joint values with q5 = 0 line up the Puma's wrist axes.
    await page.locator('table[aria-label="Way-points"] tbody tr').nth(2).locator('select[aria-label="Way-point 3 target"]').selectOption('joints');
    for (const [j, v] of [[1, 20], [2, 30], [3, -40], [4, 10], [5, 0], [6, 15]]) {
      await openTab(page, 'Trajectory');
      const cell = page.getByLabel(`Way-point 3 q${j} (°)`, { exact: true });
      await cell.fill(String(v));
      await cell.press('Enter');
    }
    await page.locator('table[aria-label="Way-points"] tbody tr').nth(2).locator('select[aria-label=Interpolation]').selectOption('joint_quintic');
    await compute(page);
    assert.equal((await statuses(page))[2], 'near a singularity');
  });

  step('playback of 7 joints × 1000 samples: main-thread time per frame (a figure; sanity bound only)', async (t) => {
    await page.getByRole('combobox', { name: 'Preset' }).selectOption('redundant7');
    await openTab(page, 'Joints');
    await page.getByRole('slider', { name: 'L7', exact: true }).waitFor({ state: 'attached', timeout: 10_000 });
    const rows = page.locator('table[aria-label="Way-points"] tbody tr');
    while ((await rows.count()) > 0) await page.getByRole('button', { name: 'Delete way-point', exact: true }).click();
    for (const [name, v] of [['L2', 30], ['L4', -60], ['L6', 45]]) await setSlider(page, name, v);
    await openTab(page, 'Trajectory');
    await page.getByRole('button', { name: 'Add way-point', exact: true }).click();
    for (const [name, v] of [['L1', 60], ['L2', 10], ['L4', -90]]) await setSlider(page, name, v);
    await openTab(page, 'Trajectory');
    await page.getByRole('button', { name: 'Add way-point', exact: true }).click();
    await setCell(page, 'Way-point 2 t (s)', 4);
    await openTab(page, 'Trajectory');
    const rate = page.getByLabel('Samples per second', { exact: true });
    await rate.fill('250');
    await rate.press('Enter');
    await compute(page);
    // Each frame's main-thread work: from the first animation-frame callback (registered before
    // the app's) to the first task after the frame (style, layout, paint and the canvas's commit
    // included), over 1.5 s of playback from the start; once with the plots, once without them
    // (display: none), side by side: the difference is the plots' redraw.
    const playback = (showPlots) => page.evaluate(async (showPlots) => {
      const plots = document.querySelector('.tplots');
      plots.style.display = showPlots ? '' : 'none';
      const button = (name) => [...document.querySelectorAll('button')].find((b) => b.textContent === name);
      button('Pause').click();
      const scrub = document.querySelector('input[aria-label="Playback time"]');
      scrub.value = '0';
      scrub.dispatchEvent(new Event('input', { bubbles: true }));
      const out = [];
      let running = true;
      const loop = () => {
        if (!running) return;
        const t0 = performance.now();
        requestAnimationFrame(loop);
        const ch = new MessageChannel();
        ch.port1.onmessage = () => out.push(performance.now() - t0);
        ch.port2.postMessage(0);
      };
      requestAnimationFrame(loop);
      await new Promise((r) => requestAnimationFrame(() => r()));
      button('Play').click();
      await new Promise((r) => setTimeout(r, 1500));
      running = false;
      button('Pause').click();
      plots.style.display = '';
      return out.slice(2).sort((a, b) => a - b);
    }, showPlots);
    const stats = (xs) => ({ frames: xs.length, median: xs[Math.floor(xs.length / 2)], p90: xs[Math.floor(0.9 * (xs.length - 1))] });
    const withPlots = stats(await playback(true));
    const without = stats(await playback(false));
    const samples = readFileSync(await download('Export samples CSV', 'samples-7dof.csv'), 'utf8').trim().split('\n').length - 1;
    assert.equal(samples, 1001);
    metric(`playback_frame_ms_redundant7_${mode}`, {
      joints: 7,
      samples,
      frames_with_plots: withPlots.frames,
      median_with_plots: withPlots.median,
      p90_with_plots: withPlots.p90,
      frames_without_plots: without.frames,
      median_without_plots: without.median,
      plots_median_share: withPlots.median - without.median,
    });
    t.diagnostic(
      `${mode}: playback of 7 joints × ${samples} samples, main-thread per frame median ${withPlots.median.toFixed(2)} ms with the plots ` +
        `(${withPlots.frames} frames in 1.5 s), ${without.median.toFixed(2)} ms without them (${without.frames} frames): the plots' share ` +
        `${(withPlots.median - without.median).toFixed(2)} ms (target ≤ 4 ms)`,
    );
    assert.ok(withPlots.frames >= 5, `${withPlots.frames} frames in 1.5 s of playback: the page is stuck`);
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
