// Screenshots of every tab of the work area at 1366 × 768, in both builds, for the README and
// docs/ (scripts/screenshots.sh builds and serves the site, then runs this):
// docs/screenshots/<build>-<tab>.jpg. The Puma 560 with a planned trajectory (four way-points)
// and a simulation run, so that the plots have curves.
//
//   LINKLAB_URL=http://127.0.0.1:8123/ node tests/e2e/screenshots.mjs docs/screenshots

import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { openBrowser, openApp, setSlider, WAIT_MS } from './helpers.mjs';

const out = process.argv[2] || 'docs/screenshots';
mkdirSync(out, { recursive: true });
const TABS = ['Design', 'Joints', 'Trajectory', 'Program', 'Simulation', 'Workspace', 'Files'];

for (const mode of ['webgpu', 'webgl2']) {
  const { browser, context } = await openBrowser(mode, { viewport: { width: 1366, height: 768 } });
  const { page } = await openApp(context, { mode });
  const tab = (name) => page.getByRole('tab', { name, exact: true }).click();
  const button = (name) => page.getByRole('button', { name, exact: true });
  for (const [k, v] of [0, 25, 50, 70].entries()) {
    await tab('Joints');
    await setSlider(page, 'L2', v);
    await setSlider(page, 'L3', -v);
    await tab('Trajectory');
    await button('Add way-point').click();
    await page.getByLabel(`Way-point ${k + 1} x (m)`, { exact: true }).waitFor({ timeout: WAIT_MS });
  }
  await button('Compute').click();
  await page.waitForTimeout(1500);
  await tab('Simulation');
  await button('Simulate').click();
  await page.waitForFunction(() => Number(document.querySelector('[data-testid=sim-stop]')?.dataset.runs) > 0, null, { timeout: WAIT_MS });
  for (const name of TABS) {
    await tab(name);
    await page.waitForTimeout(500);
    const path = join(out, `${mode}-${name.toLowerCase()}.jpg`);
    await page.screenshot({ path, type: 'jpeg', quality: 80 });
    console.log(`wrote ${path}`);
  }
  await browser.close();
}
