// End-to-end: designs leave and come back intact. Export JSON → Import JSON, an invalid file
// refused with every message, the share link (same arm, library untouched, its length for the
// Puma 560), tampered share links, and corrupted localStorage entries.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { baseUrl } from './browser.mjs';
import {
  WAIT_MS, AUTOSAVE_WAIT_MS, openBrowser, openApp, waitForTable, readTable, readEe, slider, setSlider, setCell,
  alertText, waitForAlert, readStorage, readLibrary, metric,
  story,
  openTab,
} from './helpers.mjs';

const WORKING_KEY = 'linklab.v1.working';
const DESIGN_PREFIX = 'linklab.v1.design.';

function designEntries(storage) {
  return Object.fromEntries(Object.entries(storage).filter(([k]) => k.startsWith(DESIGN_PREFIX)));
}

async function statusText(page) {
  const s = page.locator('[role=status]');
  return (await s.isVisible()) ? (await s.textContent()).trim() : null;
}

async function sliderValues(page, names) {
  const out = [];
  for (const n of names) out.push(Number(await slider(page, n).inputValue()));
  return out;
}

/** Clicks "Copy link" and returns the share URL (from the clipboard, else the fallback field). */
async function copyLink(page) {
  await openTab(page, 'Files');
  await page.getByRole('button', { name: 'Copy link', exact: true }).click();
  const field = page.locator('input[aria-label="Share link"]');
  await field.waitFor({ state: 'visible', timeout: 10_000 });
  const fromField = await field.inputValue();
  const fromClipboard = await page.evaluate(() => navigator.clipboard.readText()).catch(() => null);
  return { url: fromClipboard || fromField, fromField, fromClipboard };
}

describe('persistence: files, share links and storage', { timeout: 10 * WAIT_MS }, () => {
  let browser;
  let context;
  let page;
  let errors;
  let dir;
  let pumaTable; // the default arm (Puma 560) as the table shows it
  let pumaEe;
  let exportedText;
  let sharedUrl; // share URL of a non-default arm

  before(async () => {
    dir = mkdtempSync(join(tmpdir(), 'linklab-e2e-'));
    ({ browser, context } = await openBrowser('webgpu'));
    await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(baseUrl()).origin });
    ({ page, errors } = await openApp(context));
    pumaTable = await readTable(page);
    pumaEe = await readEe(page);
  });

  after(async () => {
    await browser?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  /** Clicks "Export JSON" and returns { text, name } of the downloaded file. */
  async function exportJson(p, file) {
    const download = p.waitForEvent('download', { timeout: 10_000 });
    await openTab(p, 'Files');
    await p.getByRole('button', { name: 'Export JSON', exact: true }).click();
    const d = await download;
    const path = join(dir, file);
    await d.saveAs(path);
    return { path, text: readFileSync(path, 'utf8'), name: d.suggestedFilename() };
  }

  const step = story('files, share links and storage, one after another');

  step('Export JSON then Import JSON brings back the exported design', async () => {
    const exported = await exportJson(page, 'exported.json');
    exportedText = exported.text;
    const json = JSON.parse(exportedText);
    assert.equal(json.format, 'linklab.robot');
    assert.deepEqual(
      json.links.map((l) => l.name),
      pumaTable.map((r) => r.name),
      'the exported file holds the links of the table',
    );
    assert.match(exported.name, /\.json$/);

    // Change the arm: one link fewer and a different cell.
    await openTab(page, 'Design');
    await page.getByRole('button', { name: 'Delete link', exact: true }).click();
    const n = (await readTable(page))[0].name;
    await setCell(page, `${n} a (m)`, 0.123);
    const changed = await exportJson(page, 'changed.json');
    assert.notEqual(changed.text, exportedText, 'the arm was changed before importing');

    await page.locator('input[type=file][accept^=".json"]').setInputFiles(exported.path);
    await page.waitForFunction(() => /Imported/.test(document.querySelector('[role=status]')?.textContent ?? ''), null, {
      timeout: 10_000,
    });
    assert.equal(await alertText(page), null, 'no error after a good import');
    // The design now in the app, exported again, is the very file that was imported.
    const again = await exportJson(page, 'again.json');
    assert.deepEqual(JSON.parse(again.text), json, 'the re-exported design equals the imported file');
    assert.deepEqual(await readEe(page), pumaEe, 'the end effector is back at the exported arm\'s home pose');
  });

  step('after the import the link table shows the imported values', async () => {
    assert.deepEqual(await readTable(page), pumaTable, 'the table shows the imported (exported) arm');
  });

  step('an invalid design file changes nothing and shows an error', async () => {
    assert.ok(exportedText, 'needs the exported file of the previous test');
    const json = JSON.parse(exportedText);
    json.links[1].alpha = 'x';
    json.links[2].mass = -1;
    const path = join(dir, 'invalid.json');
    writeFileSync(path, JSON.stringify(json, null, 1));
    const before = await readTable(page);
    const beforeEe = await readEe(page);
    await page.locator('input[type=file][accept^=".json"]').setInputFiles(path);
    const msg = await waitForAlert(page);
    assert.match(msg, /invalid\.json/, `the message names the file: ${msg}`);
    assert.match(msg, /nothing changed/i, `the message says nothing changed: ${msg}`);
    assert.deepEqual(await readTable(page), before, 'the table is unchanged');
    assert.deepEqual(await readEe(page), beforeEe, 'the pose is unchanged');
  });

  step('an invalid design file lists every problem (bad alpha AND negative mass)', async () => {
    assert.ok(exportedText, 'needs the exported file of the first test');
    const json = JSON.parse(exportedText);
    json.links[1].alpha = 'x';
    json.links[2].mass = -1;
    const path = join(dir, 'two-problems.json');
    writeFileSync(path, JSON.stringify(json, null, 1));
    await page.locator('input[type=file][accept^=".json"]').setInputFiles(path);
    await page.waitForFunction(() => /two-problems\.json/.test(document.querySelector('[role=alert]')?.textContent ?? ''), null, {
      timeout: 10_000,
    });
    const msg = await alertText(page);
    assert.match(msg, /links\[1\]\.alpha/, `the message names links[1].alpha: ${msg}`);
    assert.match(msg, /links\[2\]\.mass/, `the message names links[2].mass as well: ${JSON.stringify(msg)}`);
  });

  step('a shared link opens the same arm and pose and leaves the library alone', async () => {
    // A non-default arm and pose, and one saved design in the library.
    await openTab(page, 'Design');
    await page.getByRole('button', { name: 'Delete link', exact: true }).click();
    const names = (await readTable(page)).map((r) => r.name);
    await setCell(page, `${names[0]} a (m)`, 0.15);
    await setSlider(page, names[0], 40);
    await setSlider(page, names[1], 25);
    await openTab(page, 'Files');
    await page.getByLabel('Design name', { exact: true }).fill('Library arm');
    await openTab(page, 'Files');
    await page.getByRole('button', { name: 'Save design', exact: true }).click();
    await openTab(page, 'Files');
    await page.getByRole('list', { name: 'Saved designs' }).getByText('Library arm').waitFor({ timeout: 5_000 });
    await page.waitForTimeout(AUTOSAVE_WAIT_MS);

    const table = await readTable(page);
    const ee = await readEe(page);
    const q = await sliderValues(page, names);
    const { url, fromField, fromClipboard } = await copyLink(page);
    assert.equal(fromField, url, 'the fallback field shows the same link as the clipboard');
    assert.ok(fromClipboard !== null, 'the clipboard could be read (permission granted)');
    assert.match(url, /#d=1\./, `share URL ${url}`);
    sharedUrl = url;
    const libraryBefore = await readLibrary(page);
    const storageBefore = await readStorage(page);
    assert.equal(libraryBefore.length, 1);

    const other = await context.newPage();
    try {
      await other.goto(url, { waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(other);
      assert.deepEqual(await readTable(other), table, 'same table values');
      assert.deepEqual(await readEe(other), ee, 'same end-effector position');
      assert.deepEqual(await sliderValues(other, names), q, 'same joint values');
      assert.match((await statusText(other)) ?? '', /shared design/i, 'says a shared design was opened');
      assert.equal(await alertText(other), null, 'no error');
      assert.deepEqual(await readLibrary(other), libraryBefore, 'the library lists the same entries');
      await other.waitForTimeout(AUTOSAVE_WAIT_MS);
      const storageAfter = await readStorage(other);
      assert.deepEqual(designEntries(storageAfter), designEntries(storageBefore), 'library entries unchanged in localStorage');
      assert.equal(storageAfter[WORKING_KEY], storageBefore[WORKING_KEY], 'opening a link alone does not overwrite the working copy');
    } finally {
      await other.close();
    }
  });

  step('a saved design is renamed, deleted, and Undo delete brings it back', async () => {
    await openTab(page, 'Files');
    const list = page.getByRole('list', { name: 'Saved designs' });
    page.once('dialog', (d) => d.accept('Renamed arm'));
    await openTab(page, 'Files');
    await page.getByRole('button', { name: 'Rename Library arm', exact: true }).click();
    await list.getByText('Renamed arm').waitFor({ timeout: 5_000 });
    assert.deepEqual((await readLibrary(page)).map((e) => e.name), ['Renamed arm']);
    await openTab(page, 'Files');
    await page.getByRole('button', { name: 'Delete Renamed arm', exact: true }).click();
    await list.getByText('No saved designs yet.').waitFor({ timeout: 5_000 });
    await openTab(page, 'Files');
    await page.getByRole('button', { name: 'Undo delete', exact: true }).click();
    await list.getByText('Renamed arm').waitFor({ timeout: 5_000 });
    assert.deepEqual((await readLibrary(page)).map((e) => e.name), ['Renamed arm']);
  });

  step('share URL length of the default Puma 560', async (t) => {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    try {
      const { page: p } = await openApp(ctx);
      assert.deepEqual(await readTable(p), pumaTable, 'a fresh browser shows the Puma 560');
      const { fromField: url } = await copyLink(p);
      const fragment = new URL(url).hash;
      t.diagnostic(`Puma 560 share URL: ${url}`);
      metric('share_url_chars_puma560', { url: url.length, fragment: fragment.length, origin: new URL(url).origin });
      assert.match(fragment, /^#d=1\./);
      assert.ok(url.length < 2000, `the Puma 560 share URL is ${url.length} characters`);
    } finally {
      await ctx.close();
    }
  });

  step('a garbage share fragment says so and loads the default design', async () => {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    try {
      const { page: p } = await openApp(ctx, { hash: '#d=1.' + 'zz!!~~not-a-design~~' });
      const msg = await waitForAlert(p);
      assert.match(msg, /shared link could not be opened/i, msg);
      assert.deepEqual(await readTable(p), pumaTable, 'the default arm is loaded');
      assert.deepEqual(await readEe(p), pumaEe, 'at its home pose');
    } finally {
      await ctx.close();
    }
  });

  step('a truncated share link says so and loads the working design', async () => {
    assert.ok(sharedUrl, 'needs the share URL of an earlier test');
    await page.waitForTimeout(AUTOSAVE_WAIT_MS);
    const working = await readTable(page);
    const workingEe = await readEe(page);
    const hash = new URL(sharedUrl).hash;
    const truncated = sharedUrl.slice(0, sharedUrl.length - Math.floor((hash.length - 5) / 2));
    const p = await context.newPage();
    try {
      await p.goto(truncated, { waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(p);
      const msg = await waitForAlert(p);
      assert.match(msg, /shared link could not be opened/i, msg);
      assert.deepEqual(await readTable(p), working, 'the autosaved working design is loaded');
      assert.deepEqual(await readEe(p), workingEe, 'at its working pose');
    } finally {
      await p.close();
    }
  });

  step('corrupted localStorage entries are reported, listed, kept, and the good one still opens', async () => {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    try {
      const { page: p } = await openApp(ctx);
      // Save one good design (5 links).
      await openTab(p, 'Design');
      await p.getByRole('button', { name: 'Delete link', exact: true }).click();
      const good = await readTable(p);
      assert.equal(good.length, pumaTable.length - 1);
      await openTab(p, 'Files');
      await p.getByLabel('Design name', { exact: true }).fill('Good arm');
      await openTab(p, 'Files');
      await p.getByRole('button', { name: 'Save design', exact: true }).click();
      await openTab(p, 'Files');
      await p.getByRole('list', { name: 'Saved designs' }).getByText('Good arm').waitFor({ timeout: 5_000 });
      await p.waitForTimeout(AUTOSAVE_WAIT_MS);

      await p.evaluate(([w, d]) => {
        localStorage.setItem(d, '{not json');
        localStorage.setItem(w, 'garbage');
      }, [WORKING_KEY, DESIGN_PREFIX + 'bad']);
      await p.reload({ waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(p);

      const msg = await waitForAlert(p);
      assert.match(msg, /autosaved design was corrupted/i, msg);
      assert.deepEqual(await readTable(p), pumaTable, 'starts from the default arm');

      const lib = await readLibrary(p);
      const bad = lib.find((e) => e.name.includes('linklab.v1.design.bad'));
      assert.ok(bad, `the corrupted entry is listed: ${JSON.stringify(lib)}`);
      assert.ok(bad.corrupted, 'it is marked corrupted');
      assert.match(bad.text, /corrupted/i, 'its row says corrupted');
      assert.ok(
        await p.getByRole('button', { name: `Open ${bad.name}`, exact: true }).isDisabled(),
        'the corrupted entry cannot be opened',
      );
      const goodEntry = lib.find((e) => e.name === 'Good arm');
      assert.ok(goodEntry && !goodEntry.corrupted, `the good entry is listed and readable: ${JSON.stringify(lib)}`);

      await openTab(p, 'Files');
      await p.getByRole('button', { name: 'Open Good arm', exact: true }).click();
      await p.waitForFunction((k) => document.querySelectorAll('table[aria-label="Links"] tbody tr').length === k, good.length, {
        timeout: 5_000,
      });
      assert.deepEqual(await readTable(p), good, 'the good entry opens');
      await p.waitForTimeout(AUTOSAVE_WAIT_MS);

      const storage = await readStorage(p);
      assert.equal(storage[DESIGN_PREFIX + 'bad'], '{not json', 'the corrupted library entry is untouched');
      const rescued = Object.entries(storage).filter(([, v]) => v === 'garbage').map(([k]) => k);
      assert.ok(rescued.length >= 1, `the corrupted working copy's raw value is still stored somewhere: ${Object.keys(storage)}`);

      // And it stays listed after another reload.
      await p.reload({ waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(p);
      assert.ok((await readLibrary(p)).some((e) => e.corrupted && e.name.includes('linklab.v1.design.bad')));
      assert.equal((await readStorage(p))[DESIGN_PREFIX + 'bad'], '{not json');
    } finally {
      await ctx.close();
    }
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
