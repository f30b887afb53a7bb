// End-to-end: a real URDF imported with its meshes — the SO-100 of TheRobotStudio/SO-ARM100,
// its URDF and 13 binary STL files as published (tests/fixtures/urdf-meshes/so100.zip) — in
// both builds: "Import URDF" of the .zip draws the arm with its meshes, at its size (a grid in
// a round size near a tenth of its 0.50 m reach: 50 mm), differently from LinkLab's own solids
// ("Skeleton"); the drag-IK handle moves it; a reload draws the meshes again (kept in
// IndexedDB), and so does "Open" of the design saved in the library; "Import URDF folder" of
// the unpacked folder with a mesh taken out names that mesh and draws the rest; a storage too
// full for the meshes says so; and the share link says it carries no meshes.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import pngjs from 'pngjs';
import { WAIT_MS, openBrowser, openApp, story, dragToolHandle, waitForTable, openTab } from './helpers.mjs';
import { colouredBox, diffFraction } from './image.mjs';

const { PNG } = pngjs;
const ZIP = fileURLToPath(new URL('../fixtures/urdf-meshes/so100.zip', import.meta.url));
const UR10 = fileURLToPath(new URL('../fixtures/urdf-corpus/ur10.urdf', import.meta.url));

/** Share of the view's pixels in the SO-100's yellow (its URDF's material, about #ffd100). */
function yellowFraction(png) {
  let n = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (r > 120 && g > 90 && b < 0.5 * g && r - b > 80) n++;
  }
  return n / (png.width * png.height);
}

for (const mode of ['webgpu', 'webgl2']) {
  describe(`the SO-100 imported with its meshes (${mode})`, { timeout: 10 * WAIT_MS }, () => {
    let browser;
    let context;
    let page;
    let errors;
    let folder;

    before(async () => {
      ({ browser, context } = await openBrowser(mode));
      ({ page, errors } = await openApp(context, { mode }));
      // The zip unpacked, as a user's folder (Python's zipfile: no unzip tool needed).
      folder = mkdtempSync(join(tmpdir(), 'linklab-so100-'));
      execFileSync('python3', ['-m', 'zipfile', '-e', ZIP, join(folder, 'SO100')]);
      rmSync(join(folder, 'SO100', 'assets', 'Upper_Arm.stl'));
    });
    after(async () => {
      await browser?.close();
      if (folder) rmSync(folder, { recursive: true, force: true });
    });

    const button = (name) => page.getByRole('button', { name, exact: true });
    const status = () => page.evaluate(() => document.querySelector('[role=status]')?.textContent ?? '');
    const shot = async () => PNG.sync.read(await page.getByTestId('viewport').screenshot({ timeout: WAIT_MS }));
    const settle = async () => page.waitForTimeout(700);

    const step = story(`the SO-100 imported with its meshes (${mode})`);
    let withMeshes;

    step('"Import URDF" of the .zip reads the arm and its 13 meshes', async () => {
      const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
      await openTab(page, 'Files');
      await button('Import URDF').click();
      await (await chooser).setFiles(ZIP);
      await page.waitForFunction(() => /Imported so100\.urdf/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      const text = await status();
      assert.match(text, /^Imported so100\.urdf: 6 joints, from base to jaw\./);
      assert.match(text, /Drawn with 13 of its meshes \(\d+ triangles\)\./);
      assert.match(text, /A share link carries the arm, not its visuals or meshes/);
      await openTab(page, 'Joints');
      await page.getByRole('slider', { name: 'shoulder_pan', exact: true, includeHidden: true }).waitFor({ state: 'attached', timeout: WAIT_MS });
      assert.deepEqual(errors.pageErrors, []);
    });

    step('it is drawn with its meshes, at its size', async () => {
      await page.waitForFunction(() => document.querySelector('[data-testid=grid-scale]')?.textContent === 'grid 50 mm', null, { timeout: WAIT_MS });
      await settle();
      withMeshes = await shot();
      const box = colouredBox(withMeshes);
      assert.ok(Math.max(box.w, box.h) >= 0.3, `the arm spans ${JSON.stringify(box)} of the view`);
      const yellow = yellowFraction(withMeshes);
      assert.ok(yellow > 0.03, `the SO-100's yellow covers ${yellow} of the view`);
      // LinkLab's own solids (the kinematic skeleton) are another picture.
      await page.getByLabel('Skeleton').check();
      await settle();
      const skeleton = await shot();
      const changed = diffFraction(withMeshes, skeleton);
      assert.ok(changed > 0.02, `meshes and skeleton differ in ${changed} of the view`);
      await page.getByLabel('Skeleton').uncheck();
      await settle();
      assert.ok(diffFraction(await shot(), withMeshes) < 0.01, 'unchecking draws the meshes again');
    });

    step('the drag-IK handle moves it', async () => {
      const { before, after } = await dragToolHandle(page);
      const moved = Math.hypot(...after.map((v, k) => v - before[k]));
      assert.ok(moved > 0.005, `the tool moved ${moved} m`);
      await button('Undo').click();
      await settle();
    });

    step('a reload draws the meshes again, kept in the browser', async () => {
      await page.waitForTimeout(1500); // the autosave
      await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(page);
      await openTab(page, 'Joints');
      await page.getByRole('slider', { name: 'shoulder_pan', exact: true, includeHidden: true }).waitFor({ state: 'attached', timeout: WAIT_MS });
      await page.waitForFunction(() => document.querySelector('[data-testid=grid-scale]')?.textContent === 'grid 50 mm', null, { timeout: WAIT_MS });
      let yellow = 0;
      for (let k = 0; k < 20 && yellow <= 0.03; k++) {
        await settle();
        yellow = yellowFraction(await shot());
      }
      assert.ok(yellow > 0.03, `after the reload the yellow covers ${yellow} of the view`);
      const changed = diffFraction(await shot(), withMeshes);
      assert.ok(changed < 0.02, `the reloaded arm differs from the imported one in ${changed} of the view`);
    });

    step('"Copy link" says the link carries no meshes', async () => {
      await context.grantPermissions(['clipboard-read', 'clipboard-write']);
      await openTab(page, 'Files');
      await button('Copy link').click();
      await page.waitForFunction(() => /Link copied|clipboard was refused/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      assert.match(await status(), /A share link carries the arm, not its visuals or meshes/);
    });

    step('a design saved in the library keeps its meshes: opened after another arm, it is drawn with them', async () => {
      await openTab(page, 'Files');
      await page.getByLabel('Design name').fill('SO-100 with meshes');
      await openTab(page, 'Files');
      await button('Save design').click();
      await page.waitForFunction(() => /Saved “SO-100 with meshes”/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      await page.waitForTimeout(1000); // its meshes written beside it
      const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
      await openTab(page, 'Files');
      await button('Import URDF').click();
      await (await chooser).setFiles(UR10);
      await page.waitForFunction(() => /Imported ur10\.urdf/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      assert.match(await status(), /Its meshes are not drawn \(LinkLab's solids stand in\): import the URDF with its mesh files/);
      await settle();
      assert.ok(yellowFraction(await shot()) < 0.01, 'the UR10 is not drawn in SO-100 yellow');
      await openTab(page, 'Files');
      await button('Open SO-100 with meshes').click();
      let yellow = 0;
      for (let k = 0; k < 20 && yellow <= 0.03; k++) {
        await settle();
        yellow = yellowFraction(await shot());
      }
      assert.ok(yellow > 0.03, `the opened design's yellow covers ${yellow} of the view`);
    });

    step('"Import URDF folder" with a mesh taken out names it and draws the others', async () => {
      const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
      await openTab(page, 'Files');
      await button('Import URDF folder').click();
      await (await chooser).setFiles(join(folder, 'SO100'));
      await page.waitForFunction(() => /Imported SO100\/so100\.urdf/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      const text = await status();
      assert.match(text, /Drawn with 12 of its meshes/);
      assert.match(text, /One mesh is not drawn \(its link is shown as LinkLab's solids\): assets\/Upper_Arm\.stl \(link 2\) is not among the files\./);
      await settle();
      assert.ok(yellowFraction(await shot()) > 0.02, 'the other meshes are drawn');
      assert.deepEqual(errors.pageErrors, []);
    });

    step('a browser storage too full for the meshes says so, and the arm is still drawn with them', async () => {
      const cdp = await context.newCDPSession(page);
      const origin = new URL(page.url()).origin;
      await cdp.send('Storage.clearDataForOrigin', { origin, storageTypes: 'indexeddb' });
      await cdp.send('Storage.overrideQuotaForOrigin', { origin, quotaSize: 200_000 });
      const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
      await openTab(page, 'Files');
      await button('Import URDF').click();
      await (await chooser).setFiles(ZIP);
      await page.waitForFunction(() => /The meshes are not kept/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, { timeout: WAIT_MS });
      assert.match(await status(), /The meshes are not kept: the browser's storage is full: the meshes \([\d.]+ MB\) show until this page is closed/);
      await settle();
      assert.ok(yellowFraction(await shot()) > 0.03, 'drawn with its meshes all the same');
      await cdp.send('Storage.overrideQuotaForOrigin', { origin });
      assert.deepEqual(errors.pageErrors, []);
    });
  });
}
