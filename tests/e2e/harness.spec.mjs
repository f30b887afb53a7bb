// The e2e harness itself: a page error fails the spec whose browser it reached, even when the
// spec does not look for one (tests/e2e/browser.mjs, `launch`).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launch } from './browser.mjs';

test('an uncaught error in any page makes closing its browser fail, naming the error', async () => {
  const browser = await launch('webgl2');
  const context = await browser.newContext();
  const page = await context.newPage();
  await page.setContent('<script>setTimeout(() => { throw new Error("boom from the page"); }, 0)</script>');
  await page.waitForTimeout(200);
  await assert.rejects(browser.close(), /uncaught errors reached the page:[\s\S]*boom from the page/);
});

test('a browser whose pages stayed clean closes without complaint', async () => {
  const browser = await launch('webgl2');
  const page = await browser.newPage();
  await page.setContent('<p>fine</p>');
  await browser.close();
});
