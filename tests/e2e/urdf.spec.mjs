// End-to-end: URDF in the app, in both builds. "Export URDF" then "Import URDF" gives the same
// arm in the general link form (origin and axis columns, the same tool pose); its cells edit like
// DH cells, with Undo; "Convert to DH" gives the same arm back in standard DH; a share link of a
// general design reopens it; a URDF with a branch and fixed joints is dropped on the page; a URDF
// that is not a tree is refused, naming the joint, and nothing changes.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { WAIT_MS, openBrowser, openApp, waitForTable, readTable, readEe, setCell, setSlider, slider, waitForAlert, story, openTab } from './helpers.mjs';

const FIXTURE = new URL('../fixtures/planar_branch.urdf', import.meta.url);

/** The link table's column headings. */
async function headings(page) {
  return page.evaluate(() => [...document.querySelectorAll('table[aria-label="Links"] thead th')].map((th) => th.textContent.trim()));
}

async function convention(page) {
  return page.getByRole('combobox', { name: 'DH convention' }).inputValue();
}

/** Waits until the notice line says something matching `re` (the last action's notice: an
 * earlier one may still be shown while an import runs in the worker) and returns it. */
async function notice(page, re) {
  const shown = await page.waitForFunction(
    (source) => {
      const s = document.querySelector('[role=status]');
      const text = s && !s.hidden ? s.textContent.trim() : '';
      return new RegExp(source).test(text) && text;
    },
    re.source,
    { timeout: WAIT_MS },
  );
  return shown.jsonValue();
}

/** Waits until the end-effector readout differs from `before` (an edit or import landed). */
async function eeChanged(page, before) {
  await page.waitForFunction(
    (b) => ['ee-x', 'ee-y', 'ee-z'].some((id, k) => Number(document.querySelector(`[data-testid=${id}]`)?.textContent) !== b[k]),
    before,
    { timeout: WAIT_MS },
  );
  return readEe(page);
}

const close = (a, b, tol = 1e-4) => a.every((x, k) => Math.abs(x - b[k]) <= tol);

for (const mode of ['webgpu', 'webgl2']) {
  describe(`URDF in the app (${mode})`, { timeout: 10 * WAIT_MS }, () => {
    let browser;
    let context;
    let page;
    let errors;
    let dir;
    let pumaEe;
    let urdfPath;

    before(async () => {
      dir = mkdtempSync(join(tmpdir(), 'linklab-urdf-'));
      ({ browser, context } = await openBrowser(mode));
      ({ page, errors } = await openApp(context, { mode }));
    });
    after(async () => {
      await browser?.close();
      if (dir) rmSync(dir, { recursive: true, force: true });
    });

    /** Picks `path` in the file chooser that button `label` opens. */
    async function pick(label, path) {
      const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
      await page.getByRole('button', { name: label, exact: true }).click();
      await (await chooser).setFiles(path);
    }

    const step = story(`URDF in the app (${mode})`);

    step('Export URDF then Import URDF: the same arm, in origin-and-axis form', async () => {
      pumaEe = await readEe(page);
      const names = ['L1', 'L2', 'L3', 'L4', 'L5', 'L6'];
      const q = [];
      for (const n of names) q.push(Number(await slider(page, n).inputValue()));
      const download = page.waitForEvent('download', { timeout: WAIT_MS });
      await openTab(page, 'Files');
      await page.getByRole('button', { name: 'Export URDF', exact: true }).click();
      urdfPath = join(dir, 'puma.urdf');
      await (await download).saveAs(urdfPath);
      const written = readFileSync(urdfPath, 'utf8');
      assert.match(written, /<robot name="Puma 560">/);
      // The Puma's motor inertia and asymmetric Coulomb friction: named in the notice and the file.
      const left = await notice(page, /leaves out what its format cannot carry/);
      assert.match(left, /^Puma 560\.urdf leaves out what its format cannot carry: joint 1 "L1": the motor inertia .* kg·m² \(gear ratio .*\) is left out: URDF has no armature\./);
      assert.match(left, /the Coulomb friction \+.* is written as its mean/);
      assert.match(written, /<!-- Not carried by URDF: joint 1 "L1": the motor inertia/);
      await pick('Import URDF', urdfPath);
      assert.match(await notice(page, /Imported puma\.urdf/), /Imported puma\.urdf: 6 joints, from world to tool\./);
      assert.equal(await convention(page), 'general');
      const heads = await headings(page);
      for (const h of ['x (m)', 'y (m)', 'z (m)', 'roll (°)', 'pitch (°)', 'yaw (°)', 'axis x', 'axis y', 'axis z']) {
        assert.ok(heads.includes(h), `a "${h}" column in ${JSON.stringify(heads)}`);
      }
      assert.ok(!heads.includes('a (m)'), 'no DH columns');
      const table = await readTable(page);
      assert.deepEqual(table.map((r) => r.name), ['L1', 'L2', 'L3', 'L4', 'L5', 'L6']);
      assert.equal(table[0].cells['axis z'], '1');
      // The import opens at the URDF's zero; at the joint values the DH arm had, the same tool pose.
      for (const [k, n] of names.entries()) await setSlider(page, n, q[k]);
      await page.waitForFunction((b) => ['ee-x', 'ee-y', 'ee-z'].every((id, k) => Math.abs(Number(document.querySelector(`[data-testid=${id}]`)?.textContent) - b[k]) < 1e-3), pumaEe, { timeout: WAIT_MS });
      assert.ok(close(await readEe(page), pumaEe), 'the tool is where the DH arm had it');
      assert.deepEqual(errors.pageErrors, []);
    });

    step('an origin cell edits like a DH cell: the whole arm rises, and Undo takes it back', async () => {
      const before = await readEe(page);
      const z = Number((await readTable(page))[0].cells['z (m)']);
      await setCell(page, 'L1 z (m)', (z + 0.1).toFixed(6));
      const after = await eeChanged(page, before);
      assert.ok(Math.abs(after[2] - before[2] - 0.1) < 1e-4, `z rose by 0.1 m (${before[2]} → ${after[2]})`);
      assert.ok(close(after.slice(0, 2), before.slice(0, 2)), 'x and y stay');
      await page.getByRole('button', { name: 'Undo', exact: true }).click();
      assert.ok(close(await eeChanged(page, after), before), 'Undo puts it back');
    });

    step('Convert to DH: the same arm in standard DH, joint values kept', async () => {
      const before = await readEe(page);
      await openTab(page, 'Files');
      await page.getByRole('button', { name: 'Convert to DH', exact: true }).click();
      await page.waitForFunction(() => document.querySelector('select[aria-label="DH convention"]')?.value === 'standard', null, { timeout: WAIT_MS });
      assert.match(await notice(page, /Converted to/), /Converted to standard DH/);
      assert.ok((await headings(page)).includes('a (m)'));
      assert.ok(close(await readEe(page), before), 'the tool has not moved');
      await openTab(page, 'Files');
      assert.ok(await page.getByRole('button', { name: 'Convert to DH', exact: true }).isHidden(), 'nothing left to convert');
      // And back: "general" in the DH select writes it in the general form again.
      await page.getByRole('combobox', { name: 'DH convention' }).selectOption('general');
      await page.waitForFunction(() => document.querySelector('select[aria-label="DH convention"]')?.value === 'general', null, { timeout: WAIT_MS });
      assert.ok(close(await readEe(page), before));
    });

    step('a share link of a general design reopens it', async () => {
      const ee = await readEe(page);
      await openTab(page, 'Files');
      await page.getByRole('button', { name: 'Copy link', exact: true }).click();
      const field = page.locator('input[aria-label="Share link"]');
      await field.waitFor({ state: 'visible', timeout: 10_000 });
      const url = await field.inputValue();
      const other = await context.newPage();
      await other.goto(url, { waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(other);
      assert.equal(await convention(other), 'general');
      assert.ok(close(await readEe(other), ee));
      await other.close();
    });

    step('a URDF dropped on the page: a branch held still and fixed joints folded', async () => {
      const text = readFileSync(FIXTURE, 'utf8');
      await page.evaluate((t) => {
        const dt = new DataTransfer();
        dt.items.add(new File([t], 'planar_branch.urdf', { type: 'application/xml' }));
        window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
      }, text);
      const message = await notice(page, /Imported planar_branch/);
      assert.match(message, /Imported planar_branch\.urdf: 2 joints, from world to hand\./);
      assert.match(message, /camera_mount.*held at zero/);
      await page.waitForFunction(() => document.querySelectorAll('table[aria-label="Links"] tbody tr').length === 2, null, { timeout: WAIT_MS });
      const table = await readTable(page);
      assert.deepEqual(table.map((r) => r.name), ['shoulder', 'elbow']);
      // At home (0, 0) the hand is 2 m out along x, 0.5 m up.
      assert.ok(close(await readEe(page), [2, 0, 0.5]), `the hand at (2, 0, 0.5): ${await readEe(page)}`);
    });

    step('a URDF that is not a tree is refused, naming the joint, and nothing changes', async () => {
      const before = await readTable(page);
      const bad = join(dir, 'two-parents.urdf');
      writeFileSync(bad, `<robot name="bad"><link name="a"/><link name="b"/><link name="c"/>
<joint name="j1" type="revolute"><parent link="a"/><child link="c"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/></joint></robot>`);
      await pick('Import URDF', bad);
      const alert = await waitForAlert(page);
      assert.match(alert, /two-parents\.urdf was not imported; nothing changed/);
      assert.match(alert, /joint "j2" \(line 3\): link "c" already hangs from joint "j1"/);
      assert.deepEqual(await readTable(page), before);
      assert.deepEqual(errors.pageErrors, []);
    });
  });
}
