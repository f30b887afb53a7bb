// End-to-end: the simulation panel on the Puma 560. PD with gravity compensation holds the pose;
// with no controller the arm falls and the energy readout shows; a payload typed under "Payload"
// changes the torques; a torque limit (the link property tau_max) saturates and the plot shades
// it; bad gains are refused by name and change nothing; a divergent run stops with the time and
// the joint and plots nothing that is not finite; the simulation CSV equals `linklab simulate` on
// the exported design to 1e-9. The "Manipulability ellipsoid" is drawn at the tool, live, and
// flattens at the elbow singularity. The workspace samples in the worker with a progress bar and
// Cancel, 100,000 samples within 2 s and no long main-thread task, and draws a cloud, whole or as
// a section (both builds).

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import pngjs from 'pngjs';
import { diffFraction } from './image.mjs';
import { WAIT_MS, openBrowser, openApp, waitForAlert, story, metric, setSlider, frames, waitFramesAbove, openTab } from './helpers.mjs';

const { PNG } = pngjs;

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');

/** The simulation CSV as { header, rows: number[][] }. */
function parseCsv(text) {
  const lines = text.trim().split('\n');
  return { header: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(',').map(Number)) };
}

/** Column `name` (e.g. `q2`) of a parsed CSV. */
function column(csv, name) {
  const i = csv.header.indexOf(name);
  assert.ok(i >= 0, `column ${name}`);
  return csv.rows.map((r) => r[i]);
}

for (const mode of ['webgpu', 'webgl2']) describe(`the simulation panel (${mode})`, { timeout: 10 * WAIT_MS }, () => {
  let browser;
  let context;
  let page;
  let dir;

  before(async () => {
    dir = mkdtempSync(join(tmpdir(), 'linklab-sim-'));
    ({ browser, context } = await openBrowser(mode));
    ({ page } = await openApp(context, { mode }));
    await openTab(page, 'Simulation');
    await page.getByRole('button', { name: 'Simulate', exact: true }).waitFor({ timeout: WAIT_MS });
  });

  after(async () => {
    await browser?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  const runs = () => page.getByTestId('sim-stop').evaluate((el) => Number(el.dataset.runs));

  /** Clicks Simulate and waits for the result; returns how long it took (ms). */
  async function simulate() {
    const n0 = await runs();
    const t0 = Date.now();
    await openTab(page, 'Simulation');
    await page.getByRole('button', { name: 'Simulate', exact: true }).click();
    await page.waitForFunction((n) => Number(document.querySelector('[data-testid=sim-stop]').dataset.runs) > n, n0, { timeout: 30_000 });
    return Date.now() - t0;
  }

  async function download(button, file) {
    const tab = { 'Export JSON': 'Files', 'Export simulation CSV': 'Simulation', 'Export samples CSV': 'Trajectory', 'Export CSV': 'Trajectory' }[button];
    if (tab) await openTab(page, tab);
    const d = page.waitForEvent('download', { timeout: 10_000 });
    await page.getByRole('button', { name: button, exact: true }).click();
    const path = join(dir, file);
    await (await d).saveAs(path);
    return path;
  }

  const csv = async (file) => parseCsv(readFileSync(await download('Export simulation CSV', file), 'utf8'));

  async function type(label, value) {
    const input = page.getByLabel(label, { exact: true });
    await input.fill(String(value));
    await input.press('Enter');
  }

  const step = story(`simulating the Puma 560 (${mode})`);

  step('PD with gravity compensation holds the pose for 2 s; the plots draw every joint', async () => {
    await openTab(page, 'Simulation');
    assert.equal(await page.getByLabel('Controller', { exact: true }).inputValue(), 'pd');
    await openTab(page, 'Simulation');
    const gains = page.getByRole('table', { name: 'Gains' }).locator('tbody tr');
    assert.equal(await gains.count(), 6);
    await openTab(page, 'Simulation');
    const kp1 = Number(await page.getByLabel('Kp 2 (N·m/rad)', { exact: true }).inputValue());
    assert.ok(kp1 > 0, `a default Kp from the inertia (${kp1})`);
    const ms = await simulate();
    metric('simulate_2s_pd_ui', { mode, ms });
    const s = await csv('hold.csv');
    assert.equal(s.rows.length, 2001, '2 s at 1 ms');
    for (let j = 1; j <= 6; j++) {
      const err = column(s, `q${j}`).map((q, k) => Math.abs(q - column(s, `q_ref${j}`)[k]));
      assert.ok(Math.max(...err) < 1e-3, `joint ${j} holds (${Math.max(...err)} rad)`);
    }
    const plot = page.getByRole('figure', { name: 'Simulated joint values' });
    assert.equal(await plot.locator('polyline').count(), 6);
  });

  step('with no controller the arm falls and the energy readout shows', async () => {
    await openTab(page, 'Simulation');
    await page.getByLabel('Controller', { exact: true }).selectOption('none');
    await simulate();
    const s = await csv('fall.csv');
    const q2 = column(s, 'q2');
    assert.ok(Math.abs(q2[q2.length - 1] - q2[0]) > 0.1, `joint 2 falls (${q2[0]} → ${q2[q2.length - 1]})`);
    const energy = await page.getByTestId('sim-energy').textContent();
    assert.match(energy, /Energy \(kinetic \+ potential\): .* J at the start/);
    assert.ok(await page.getByTestId('sim-energy').isVisible());
  });

  step('the run plays back: the arm falls on the screen, and the time slider scrubs', async () => {
    const z0 = await page.getByTestId('ee-z').textContent();
    await openTab(page, 'Simulation');
    await page.getByLabel('Simulation speed', { exact: true }).selectOption('4');
    await openTab(page, 'Simulation');
    await page.getByRole('button', { name: 'Play simulation', exact: true }).click();
    await page.waitForFunction(() => /^2 s$/.test(document.querySelector('[data-testid=simulation-time]').textContent), null, { timeout: 10_000 });
    assert.notEqual(await page.getByTestId('ee-z').textContent(), z0, 'the arm moved');
    await openTab(page, 'Simulation');
    await page.getByLabel('Simulation time', { exact: true }).evaluate((el) => {
      el.value = '0';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await page.waitForFunction((z) => document.querySelector('[data-testid=ee-z]').textContent === z, z0, { timeout: 5_000 });
  });

  step('bad gains are refused by name and change nothing', async () => {
    await openTab(page, 'Simulation');
    await page.getByLabel('Controller', { exact: true }).selectOption('pd');
    const before = await runs();
    await type('Kp 1 (N·m/rad)', '-5');
    await openTab(page, 'Simulation');
    await page.getByRole('button', { name: 'Simulate', exact: true }).click();
    const alert = await waitForAlert(page);
    assert.match(alert, /simulation\.kp\[0\]/);
    assert.match(alert, /must not be negative/);
    assert.equal(await runs(), before, 'nothing ran');
    await type('Kp 1 (N·m/rad)', '300');
  });

  step('a payload changes the torques; it travels in the exported design', async () => {
    const bare = column(await csv('bare.csv'), 'tau2')[0];
    await simulate();
    const plain = column(await csv('plain.csv'), 'tau2')[0];
    await type('Payload mass (kg)', '5');
    await type('Payload COM z (m)', '0.1');
    await page.waitForFunction(() => document.querySelector('input[aria-label="Payload mass (kg)"]').value === '5');
    await simulate();
    const loaded = column(await csv('loaded.csv'), 'tau2')[0];
    assert.ok(Math.abs(loaded - plain) > 1, `joint 2 holds the load: ${plain} → ${loaded} N·m (bare run ${bare})`);
    const design = JSON.parse(readFileSync(await download('Export JSON', 'loaded.json'), 'utf8'));
    assert.deepEqual([design.payload.mass, design.payload.com[2]], [5, 0.1]);
  });

  step('the simulation CSV equals linklab simulate on the exported design to 1e-9', async () => {
    const design = await download('Export JSON', 'design.json');
    const s = await csv('app.csv');
    const kp = [];
    const kd = [];
    for (let j = 1; j <= 6; j++) {
      kp.push(Number(await page.getByLabel(`Kp ${j} (N·m/rad)`, { exact: true }).inputValue()));
      kd.push(Number(await page.getByLabel(`Kd ${j} (N·m·s/rad)`, { exact: true }).inputValue()));
    }
    const q0 = [1, 2, 3, 4, 5, 6].map((j) => column(s, `q${j}`)[0]);
    const request = { q0, duration: 2, dt: 0.001, integrator: 'rk4', controller: { kind: 'pd', kp, kd, gravity_compensation: true } };
    const requestFile = join(dir, 'request.json');
    writeFileSync(requestFile, JSON.stringify(request));
    const lines = execFileSync('cargo', ['run', '--quiet', '-p', 'linklab-cli', '--', 'simulate', '--robot', design], {
      cwd: ROOT, encoding: 'utf8', input: readFileSync(requestFile), maxBuffer: 64 << 20,
    }).trim().split('\n').map((l) => JSON.parse(l));
    assert.equal(lines.length, s.rows.length, 'the same samples');
    for (const k of [1, 1000, lines.length - 1]) {
      const row = s.rows[k];
      const cli = lines[k];
      assert.ok(Math.abs(row[0] - cli.t) < 1e-12, `t at ${k}`);
      for (let j = 0; j < 6; j++) {
        for (const [name, v] of [['q', cli.q[j]], ['qd', cli.qd[j]], ['tau', cli.tau[j]]]) {
          const got = row[s.header.indexOf(`${name}${j + 1}`)];
          assert.ok(Math.abs(got - v) <= 1e-9 * Math.max(1, Math.abs(v)), `row ${k} ${name}${j + 1}: app ${got}, cli ${v}`);
        }
      }
    }
  });

  step('a torque limit saturates the command and the plot shades where', async () => {
    await openTab(page, 'Design');
    await page.getByRole('row').filter({ has: page.getByLabel('Link 2 name', { exact: true }) }).click();
    await type('L2 torque limit tau_max', '20');
    await page.waitForFunction(() => document.querySelector('input[aria-label="L2 torque limit tau_max"]')?.value === '20');
    await simulate();
    const s = await csv('limited.csv');
    assert.ok(column(s, 'saturated2').some((v) => v === 1), 'joint 2 saturates');
    assert.ok(column(s, 'tau2').every((v) => Math.abs(v) <= 20 + 1e-12), '|tau2| ≤ 20 N·m');
    const shaded = await page.getByRole('figure', { name: 'Commanded torque' }).locator('rect.limit').count();
    assert.ok(shaded > 0, 'the saturated span is shaded');
    await openTab(page, 'Design');
    await type('L2 torque limit tau_max', '');
  });

  step('a divergent run stops with the time and the joint, and plots only finite numbers', async () => {
    // Held at rest where it is, with gravity compensated, the arm has nothing to diverge from:
    // without the compensation it sags, and a step far too long for the gains blows that up.
    await openTab(page, 'Simulation');
    await page.getByLabel('gravity compensation (PD)').uncheck();
    await type('Step (ms)', '20');
    for (let j = 1; j <= 6; j++) await type(`Kp ${j} (N·m/rad)`, '1e6');
    await simulate();
    const stop = await page.getByTestId('sim-stop').textContent();
    assert.match(stop, /^The simulation stopped at t = [0-9.]+ s: joint \d \(L\d\) /);
    assert.match(stop, /diverged/);
    const points = await page.getByRole('figure', { name: 'Simulated joint values' }).locator('polyline').evaluateAll((ls) => ls.map((l) => l.getAttribute('points')).join(' '));
    assert.ok(points.length > 0 && !/NaN|Infinity/.test(points), 'finite plot points');
    // The page still answers.
    assert.equal(await page.evaluate(() => 1 + 1), 2);
    await type('Step (ms)', '1');
  });

  /** Pixels of the canvas close to the ellipsoid's colour (sRGB 0.45, 0.9, 1.0). */
  async function cyanPixels() {
    const png = PNG.sync.read(await page.getByTestId('viewport').screenshot({ timeout: WAIT_MS }));
    let n = 0;
    for (let i = 0; i < png.data.length; i += 4) {
      const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (Math.abs(r - 115) < 40 && Math.abs(g - 230) < 30 && b > 220) n++;
    }
    return n;
  }

  /** The semi-axis lengths the matrix readout shows. */
  async function semiAxes() {
    const text = await page.getByTestId('ellipsoid').textContent();
    return text.replace(/^.*: /, '').replace(/ m\/s.*$/, '').split(', ').map(Number);
  }

  step('the manipulability ellipsoid is drawn at the tool, live, and flattens at the elbow singularity', async () => {
    const before = await cyanPixels();
    const n0 = await frames(page);
    await page.getByLabel('Manipulability ellipsoid').check();
    await waitFramesAbove(page, n0);
    const shown = await cyanPixels();
    assert.ok(shown > before + 50, `the ellipsoid shows (${before} → ${shown} pixels of its colour)`);
    const [a, , c] = await semiAxes();
    assert.ok(a > 0.1 && c > 0.01 * a, `a round ellipsoid at the nominal pose: ${a}, ${c}`);
    // The elbow singularity: q3 = −90° + atan2(a3, d4) with the Puma's a3 = 0.0203 m, d4 = 0.4318 m.
    const q3 = -90 + (Math.atan2(0.0203, 0.4318) * 180) / Math.PI;
    // The sliders are in degrees (the app's default).
    for (const [name, deg] of [['L1', 0], ['L2', 0], ['L3', q3], ['L4', 0], ['L5', 0], ['L6', 0]]) {
      await setSlider(page, name, deg);
    }
    // The readout follows the sliders (it may take a frame).
    await page.waitForFunction(() => {
      const t = document.querySelector('[data-testid=ellipsoid]').textContent.replace(/^.*: /, '').replace(/ m\/s.*$/, '').split(', ').map(Number);
      return t[2] < 0.02 * t[0];
    }, null, { timeout: 5_000 }).catch(() => {});
    const [a2, , c2] = await semiAxes();
    const q = await Promise.all(['L1', 'L2', 'L3', 'L4', 'L5', 'L6'].map((n) => page.getByRole('slider', { name: n, exact: true }).inputValue()));
    assert.ok(c2 < 0.02 * a2, `flattened at the singularity: ${a2}, ${c2} (sliders ${q})`);
    assert.match(await page.getByTestId('singularity').textContent(), /Singular|Close to a singularity/);
    await page.getByLabel('Manipulability ellipsoid').uncheck();
  });

  const shot = async () => PNG.sync.read(await page.getByTestId('viewport').screenshot({ timeout: WAIT_MS }));

  step('a long workspace sampling shows its progress, and Cancel stops it', async () => {
    await openTab(page, 'Workspace');
    await type('Workspace samples', '2000000');
    await openTab(page, 'Workspace');
    await page.getByRole('button', { name: 'Workspace', exact: true }).click();
    const progress = page.getByRole('progressbar', { name: 'Workspace progress' });
    await progress.waitFor({ timeout: 10_000 });
    await page.getByRole('button', { name: 'Cancel', exact: true }).click();
    await page.waitForFunction(() => /workspace sampling was cancelled/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: 10_000 });
    assert.equal(await progress.count(), 0, 'the progress bar goes');
    assert.ok(await page.getByTestId('workspace-legend').isHidden(), 'no cloud');
  });

  step('100,000 workspace samples draw a cloud within 2 s, with no main-thread task over 50 ms', async () => {
    const before = await shot();
    await type('Workspace samples', '100000');
    const run = await page.evaluate(async () => {
      const long = [];
      const observer = new PerformanceObserver((list) => long.push(...list.getEntries().map((e) => e.duration)));
      observer.observe({ type: 'longtask' });
      const legend = document.querySelector('[data-testid=workspace-legend]');
      const canvas = document.querySelector('[data-testid=viewport]');
      const button = [...document.querySelectorAll('#panel-workspace button')].find((b) => b.textContent === 'Workspace');
      const t0 = performance.now();
      button.click();
      // Shown once the cloud's 200,000 dash ends are on the GPU (a slice a frame; thinned on
      // WebGL2 with a software renderer).
      await new Promise((resolve) => {
        const poll = () => (legend.dataset.samples === '100000' && /\/200000$/.test(canvas.dataset.cloud ?? '') ? resolve() : setTimeout(poll, 0));
        poll();
      });
      const shown = performance.now() - t0;
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r())));
      const drawn = performance.now() - t0;
      observer.disconnect();
      return { shown, drawn, longest: long.length ? Math.max(...long) : 0, cloud: canvas.dataset.cloud };
    });
    metric(`workspace_100k_${mode}`, { shown_ms: run.shown, drawn_ms: run.drawn, longest_task_ms: run.longest, drawn_vertices: run.cloud });
    assert.ok(run.drawn <= 2000, `100,000 samples drawn after ${run.drawn} ms`);
    assert.ok(run.longest <= 50, `a main-thread task of ${run.longest} ms`);
    assert.match(await page.getByTestId('workspace-legend').textContent(), /^manipulability 0 .* \(m³\/s³, translational\)$/);
    const cloud = await shot();
    const changed = diffFraction(before, cloud);
    assert.ok(changed > 0.01, `the cloud shows (${(100 * changed).toFixed(1)} % of the view changed)`);
    await page.getByLabel('Section view (the plane y = 0 through the base)').check();
    await page.waitForTimeout(300);
    const section = await shot();
    assert.ok(diffFraction(cloud, section) > 0.005, 'the section view draws fewer points');
    await openTab(page, 'Workspace');
    await page.getByRole('button', { name: 'Clear workspace', exact: true }).click();
    await page.getByTestId('workspace-legend').waitFor({ state: 'hidden', timeout: 5_000 });
  });
});
