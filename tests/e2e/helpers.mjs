// Shared helpers for the e2e specs (not a spec itself: scripts/test.sh runs *.spec.mjs only).
//
// Everything here finds elements by accessible role / label or data-testid and reads values
// (input.value, textContent), never markup.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launch, appUrl, watchErrors } from './browser.mjs';

export const WAIT_MS = Number(process.env.LINKLAB_E2E_WAIT_MS || 60_000);

/** Median of a list of numbers. */
export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  const n = s.length;
  if (n === 0) return NaN;
  return n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

/** Prints one measured figure in the form the lead copies: `# METRIC name key=value …`. */
export function metric(name, fields) {
  const parts = Object.entries(fields).map(([k, v]) => `${k}=${typeof v === 'number' ? +v.toFixed(3) : v}`);
  console.log(`# METRIC ${name} ${parts.join(' ')}`);
}

/**
 * Launches a browser for `mode` and opens one context (downloads accepted).
 * Returns { browser, context, errors(page) }.
 */
export async function openBrowser(mode = 'webgpu', contextOptions = {}) {
  const browser = await launch(mode);
  const context = await browser.newContext({
    viewport: { width: 1280, height: 900 },
    acceptDownloads: true,
    ...contextOptions,
  });
  return { browser, context };
}

/** Opens the app in a new page of `context` and waits until the link table has rows. */
export async function openApp(context, { mode = 'webgpu', extra = '', hash = '' } = {}) {
  const page = await context.newPage();
  const errors = watchErrors(page);
  await page.goto(appUrl(mode, extra) + hash, { waitUntil: 'load', timeout: WAIT_MS });
  await waitForTable(page);
  return { page, errors };
}

export async function waitForTable(page) {
  // Built, whichever tab is open.
  await page
    .getByRole('table', { name: 'Links', includeHidden: true })
    .locator('tbody tr')
    .first()
    .waitFor({ state: 'attached', timeout: WAIT_MS });
}

/** The link table as data: one { name, joint, cells: { 'a (m)': '0.5', … } } per row. */
export async function readTable(page) {
  return page.evaluate(() => {
    const table = document.querySelector('table[aria-label="Links"]');
    return [...table.querySelectorAll('tbody tr')].map((tr, i) => {
      const nameInput = tr.querySelector(`input[aria-label="Link ${i + 1} name"]`);
      const joint = tr.querySelector(`select[aria-label="Link ${i + 1} joint type"]`);
      const name = nameInput?.value ?? null;
      const cells = {};
      for (const input of tr.querySelectorAll('input.num')) {
        // aria-label is "<name> <field> (<unit>)": key the cell by "<field> (<unit>)".
        const label = input.getAttribute('aria-label') ?? '';
        const key = name !== null && label.startsWith(name + ' ') ? label.slice(name.length + 1) : label;
        cells[key] = input.disabled ? null : input.value;
      }
      return { name, joint: joint?.value ?? null, cells };
    });
  });
}

/** The end-effector position readout, as numbers [x, y, z] (display units). */
export async function readEe(page) {
  const get = (id) => page.getByTestId(id).textContent({ timeout: WAIT_MS });
  const [x, y, z] = await Promise.all([get('ee-x'), get('ee-y'), get('ee-z')]);
  return [x, y, z].map((t) => {
    const v = Number(t.trim());
    assert.ok(Number.isFinite(v), `end-effector readout ${JSON.stringify(t)} is not a number`);
    return v;
  });
}

/** The tool's image on the 3D view's canvas (page px), after the view has settled. */
export async function toolOnCanvas(page) {
  const canvas = page.getByTestId('viewport');
  await canvas.scrollIntoViewIfNeeded();
  await page.waitForTimeout(300);
  const box = await canvas.boundingBox();
  return [box.x + Number(await canvas.getAttribute('data-tool-x')), box.y + Number(await canvas.getAttribute('data-tool-y'))];
}

/** Drags the tool handle from the tool's image by (dx, dy) page px, as a user's drag-IK
 * gesture; returns the end-effector readout before and after. */
export async function dragToolHandle(page, dx = 40, dy = 25) {
  const [tx, ty] = await toolOnCanvas(page);
  const before = await readEe(page);
  await page.mouse.move(tx, ty);
  await page.mouse.down();
  await page.mouse.move(tx + dx, ty + dy, { steps: 8 });
  await page.mouse.up();
  return { before, after: await readEe(page) };
}

/** A joint slider by its label (the link name), in the "Joints" tab whether it is open or not
 * (for reading its value). */
export function slider(page, name) {
  return page.getByRole('slider', { name, exact: true, includeHidden: true });
}

/**
 * Moves a range input to `value` the way a user's drag ends: sets the value and fires
 * `input` then `change`. Returns the value the browser kept (it snaps to the slider's step).
 */
export async function setSlider(page, name, value) {
  await openTab(page, 'Joints');
  const s = slider(page, name);
  await s.waitFor({ state: 'attached', timeout: WAIT_MS });
  return s.evaluate((el, v) => {
    el.value = String(v);
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
    return Number(el.value);
  }, value);
}

/** Types a value into a link-table cell (by its exact aria-label) and presses Enter. */
export async function setCell(page, label, value) {
  await openTab(page, 'Design');
  const input = page.getByLabel(label, { exact: true });
  await input.fill(String(value), { timeout: WAIT_MS });
  await input.press('Enter');
  // The table re-renders after an accepted edit; wait until the cell shows the value.
  await page.waitForFunction(
    ([l, v]) => {
      const el = [...document.querySelectorAll('table[aria-label="Links"] input')].find((i) => i.getAttribute('aria-label') === l);
      return el && Number(el.value) === Number(v);
    },
    [label, String(value)],
    { timeout: 5_000 },
  );
}

/** The text of the error banner ([role=alert]) when shown, else null. */
export async function alertText(page) {
  const alert = page.locator('[role=alert]');
  if (!(await alert.isVisible())) return null;
  return (await alert.textContent()).trim();
}

/** Waits until the error banner is shown and returns its text. */
export async function waitForAlert(page, timeout = 10_000) {
  const alert = page.locator('[role=alert]');
  await alert.waitFor({ state: 'visible', timeout });
  return (await alert.textContent()).trim();
}

/** Every localStorage entry of the page's origin. */
export async function readStorage(page) {
  return page.evaluate(() => Object.fromEntries(Object.keys(localStorage).map((k) => [k, localStorage.getItem(k)])));
}

/** The library entries as shown: [{ text, corrupted }]. */
export async function readLibrary(page) {
  await openTab(page, 'Files');
  const items = page.getByRole('list', { name: 'Saved designs' }).getByRole('listitem');
  const n = await items.count();
  const out = [];
  for (let i = 0; i < n; i++) {
    const item = items.nth(i);
    out.push({
      name: ((await item.locator('.entry-name').textContent().catch(() => null)) ?? '').trim(),
      text: ((await item.textContent()) ?? '').trim(),
      corrupted: await item.evaluate((el) => el.classList.contains('corrupted')),
    });
  }
  return out;
}

/** Waits for the autosave debounce (300 ms) to have run. */
export const AUTOSAVE_WAIT_MS = 1_000;

/** Standard-DH forward kinematics of a planar arm of revolute joints: [x, y, z]. */
export function planarFk(a, thetaDeg) {
  let x = 0;
  let y = 0;
  let cum = 0;
  for (let i = 0; i < a.length; i++) {
    cum += (thetaDeg[i] * Math.PI) / 180;
    x += a[i] * Math.cos(cum);
    y += a[i] * Math.sin(cum);
  }
  return [x, y, 0];
}

/** The canvas's drawn-frame counter. */
export async function frames(page) {
  return Number(await page.getByTestId('viewport').getAttribute('data-frames'));
}

/** Waits until the canvas has drawn more than `n` frames. */
export async function waitFramesAbove(page, n, timeout = WAIT_MS) {
  await page.waitForFunction(
    (k) => Number(document.querySelector('[data-testid=viewport]')?.getAttribute('data-frames')) > k,
    n,
    { timeout },
  );
}

/**
 * The steps of one story, as subtests of a single test, run in order: each step starts where the
 * one before it ended (the same page, the state it left), so the dependency is explicit. After a
 * failed step the rest are skipped, naming it, and the test fails.
 *
 *   const step = story('designing an arm by hand');
 *   step('deletes links down to one', async (t) => { … });
 */
export function story(name, options = {}) {
  const steps = [];
  test(`${name} (steps in order)`, options, async (t) => {
    let failed = null;
    for (const [title, fn] of steps) {
      if (failed) {
        await t.test(title, { skip: `needs the failed step "${failed}"` }, () => {});
        continue;
      }
      await t.test(title, async (st) => {
        try {
          await fn(st);
        } catch (e) {
          failed = title;
          throw e;
        }
      });
    }
  });
  return (title, fn) => steps.push([title, fn]);
}

/** Opens the work area's tab `name` ("Design", "Joints", "Trajectory", "Program", "Simulation",
 * "Workspace", "Files"). */
export async function openTab(page, name) {
  const tab = page.getByRole('tab', { name, exact: true });
  await tab.click({ timeout: WAIT_MS });
  await page.waitForFunction((n) => document.querySelector(`[role=tab][aria-selected=true]`)?.textContent === n, name, { timeout: WAIT_MS });
}
