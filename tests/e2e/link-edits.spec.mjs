// End-to-end, both builds: a link-table edit moves the tool by exactly what the kinematics say
// (raising the Puma 560's shoulder height d₁ raises the tool by the same amount), a value that
// is not a number is refused with its place in the design and changes nothing, and Undo takes
// the edit back.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { WAIT_MS, openBrowser, openApp, story, openTab, alertText, waitForAlert } from './helpers.mjs';

for (const mode of ['webgpu', 'webgl2']) {
  describe(`link-table edits (${mode})`, { timeout: 4 * WAIT_MS }, () => {
    let browser;
    let page;

    before(async () => {
      let context;
      ({ browser, context } = await openBrowser(mode));
      ({ page } = await openApp(context, { mode }));
    });
    after(async () => {
      await browser?.close();
    });

    const z = async () => Number(await page.getByTestId('ee-z').textContent());
    /** Types `value` into the cell labelled `label` and commits it (Enter fires change). */
    const type = async (label, value) => {
      await openTab(page, 'Design');
      const cell = page.getByLabel(label, { exact: true });
      await cell.fill(value);
      await cell.press('Enter');
    };
    const step = story(`link-table edits (${mode})`);
    let z0;
    let z1;

    step('raising d₁ of the Puma 560 from 0.67183 m to 1 m raises the tool by the difference', async () => {
      z0 = await z();
      await type('L1 d (m)', '1.0');
      await page.waitForFunction((before) => Number(document.querySelector('[data-testid=ee-z]').textContent) !== before, z0, { timeout: 5_000 });
      z1 = await z();
      assert.ok(Math.abs(z1 - z0 - (1.0 - 0.67183)) < 1e-4, `z went from ${z0} to ${z1}`);
    });

    step('"banana" for a is refused with its place, and nothing changes', async () => {
      await type('L2 a (m)', 'banana');
      await waitForAlert(page);
      assert.match(await alertText(page), /links\[1\]\.a/);
      assert.equal(await z(), z1);
    });

    step('Undo takes the shoulder height back', async () => {
      await page.getByRole('button', { name: 'Undo', exact: true }).click();
      await page.waitForFunction((before) => Number(document.querySelector('[data-testid=ee-z]').textContent) === before, z0, { timeout: 5_000 });
      assert.equal(await z(), z0);
    });
  });
}
