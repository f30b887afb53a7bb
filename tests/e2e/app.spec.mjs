// End-to-end: the built site loads in headless Chromium, shows the "Links" table and
// draws the arm, once on WebGPU (SwiftShader) and once on WebGL2 (?backend=gl).
//
// Run by scripts/test.sh (which builds dist/, serves it and sets LINKLAB_URL), or by
// hand against a running `bash scripts/serve.sh`:
//   LINKLAB_URL=http://127.0.0.1:8080/ node --test tests/e2e/app.spec.mjs

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import pngjs from 'pngjs';
import { launch, appUrl, modeConfig, watchErrors } from './browser.mjs';
import { background, foregroundFraction, writeDifference } from './image.mjs';

const { PNG } = pngjs;
const HERE = dirname(fileURLToPath(import.meta.url));
const RESULTS = join(HERE, 'test-results');
const WAIT_MS = Number(process.env.LINKLAB_E2E_WAIT_MS || 60_000);

for (const mode of ['webgpu', 'webgl2']) {
  describe(`app in ${mode} mode`, { timeout: 4 * WAIT_MS }, () => {
    let browser;
    let page;
    let errors;

    before(async () => {
      browser = await launch(mode);
      page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
      errors = watchErrors(page);
      await page.goto(appUrl(mode), { waitUntil: 'load', timeout: WAIT_MS });
    });

    after(async () => {
      if (errors?.consoleErrors.length) {
        console.log(`[${mode}] console errors:\n  ${errors.consoleErrors.join('\n  ')}`);
      }
      await browser?.close();
    });

    test('shows the Links table with a row per link of the first-visit arm (Puma 560, 6 links)', async () => {
      const table = page.getByRole('table', { name: 'Links' });
      await table.waitFor({ state: 'visible', timeout: WAIT_MS });
      // Rows with data cells (the app may or may not wrap them in <tbody>).
      const rows = table.locator('tr:has(td)');
      await rows.first().waitFor({ state: 'attached', timeout: WAIT_MS });
      assert.equal(await rows.count(), 6, 'one Links row per joint of the Puma 560');
    });

    test(`draws the arm on ${modeConfig(mode).backend}`, async (t) => {
      const canvas = page.locator('[data-testid=viewport]');
      await canvas.waitFor({ state: 'visible', timeout: WAIT_MS });
      try {
        await page.waitForFunction(
          () => Number(document.querySelector('[data-testid=viewport]')?.getAttribute('data-frames')) >= 1,
          null,
          { timeout: WAIT_MS },
        );
      } catch (err) {
        const state = await canvas.evaluate((c) => ({ backend: c.dataset.backend, frames: c.dataset.frames }));
        throw new Error(
          `canvas never reported a drawn frame (${JSON.stringify(state)}); ` +
            `page errors: ${JSON.stringify(errors.pageErrors)}; console errors: ${JSON.stringify(errors.consoleErrors)}`,
          { cause: err },
        );
      }
      assert.equal(await canvas.getAttribute('data-backend'), modeConfig(mode).backend, 'data-backend');

      const shot = await canvas.screenshot({ timeout: WAIT_MS });
      mkdirSync(RESULTS, { recursive: true });
      writeFileSync(join(RESULTS, `app-${mode}.png`), shot);
      const png = PNG.sync.read(shot);
      assert.ok(png.width > 0 && png.height > 0, 'empty canvas screenshot');
      const fraction = foregroundFraction(png);
      t.diagnostic(`${mode}: ${png.width}x${png.height}, ${(100 * fraction).toFixed(2)} % of pixels differ from the background`);
      if (fraction < 0.005) {
        const diff = writeDifference(join(RESULTS, `app-${mode}.difference.png`), png, background(png));
        assert.fail(
          `only ${(100 * fraction).toFixed(3)} % of the canvas differs from its background pixel: nothing was drawn ` +
            `(screenshot in ${join(RESULTS, `app-${mode}.png`)}, difference in ${diff})`,
        );
      }
    });

    test('raised no page error', () => {
      assert.deepEqual(errors.pageErrors, [], 'uncaught errors in the page');
    });
  });
}
