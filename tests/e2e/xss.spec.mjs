// End-to-end: a link name is text everywhere. Renaming link 1 to an HTML payload must not
// create an element or run script, in the table, the slider label, the matrices, or after a
// reload from the autosaved copy.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { WAIT_MS, AUTOSAVE_WAIT_MS, openBrowser, openApp, waitForTable, readTable, slider, story, openTab } from './helpers.mjs';

const PAYLOAD = '<img src=x onerror=alert(1)>';

describe('a link named like HTML stays text', { timeout: 4 * WAIT_MS }, () => {
  let browser;
  let page;
  let errors;
  const dialogs = [];

  before(async () => {
    let context;
    ({ browser, context } = await openBrowser('webgpu'));
    context.on('page', (p) =>
      p.on('dialog', (d) => {
        dialogs.push(`${d.type()}: ${d.message()}`);
        d.dismiss().catch(() => {});
      }),
    );
    // Count alert() calls from before any page script runs (a dialog is also caught above).
    await context.addInitScript(() => {
      window.__xss = 0;
      const orig = window.alert;
      window.alert = (...a) => {
        window.__xss++;
        return orig.apply(window, a);
      };
    });
    ({ page, errors } = await openApp(context));
  });

  after(async () => {
    await browser?.close();
  });

  async function assertInert(where) {
    // Give a failed image load time to fire its onerror.
    await page.waitForTimeout(500);
    const imgs = await page.locator('img').count();
    assert.equal(imgs, 0, `${where}: an <img> element appeared in the page`);
    assert.deepEqual(dialogs, [], `${where}: a dialog was opened`);
    assert.equal(await page.evaluate(() => window.__xss ?? 0), 0, `${where}: alert() was called`);
    const s = slider(page, PAYLOAD);
    assert.equal(await s.count(), 1, `${where}: the slider's accessible name is the literal payload`);
    const label = page.locator('label[for="joint-0"]');
    assert.equal(await label.textContent(), PAYLOAD, `${where}: the slider label shows the literal text`);
    await openTab(page, 'Design');
    assert.equal(await page.getByLabel('Link 1 name', { exact: true }).inputValue(), PAYLOAD, `${where}: name cell`);
    assert.ok(
      (await page.getByLabel(`${PAYLOAD} a (m)`, { exact: true }).count()) === 1,
      `${where}: the a cell of link 1 is labelled with the literal name`,
    );
  }

  const step = story('a renamed link, then a reload');

  step('renaming link 1 creates no element and fires no dialog', async () => {
    assert.equal(await page.locator('img').count(), 0, 'the app itself has no <img>');
    await openTab(page, 'Design');
    const name = page.getByLabel('Link 1 name', { exact: true });
    await name.fill(PAYLOAD);
    await name.press('Enter');
    await page.waitForFunction((n) => document.querySelector('label[for="joint-0"]')?.textContent === n, PAYLOAD, {
      timeout: 5_000,
    });
    assert.equal((await readTable(page))[0].name, PAYLOAD);
    await assertInert('after renaming');
  });

  step('the name stays text after a reload from the autosaved copy', async () => {
    await page.waitForTimeout(AUTOSAVE_WAIT_MS);
    await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
    await waitForTable(page);
    await assertInert('after reload');
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
