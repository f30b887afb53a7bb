// End-to-end: inverse kinematics, a planned move and the link-properties panel.
// IK: a pose the arm can reach is reached (and the readout agrees); one 10 m away is reported
// as out of reach and the joints stay put. A move plays back, ends at the target and draws plots.
// Properties: a dynamics edit is applied, an invalid one is refused with its place.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { WAIT_MS, openBrowser, openApp, readEe, waitForAlert, frames, waitFramesAbove } from './helpers.mjs';

describe('IK, moves and link properties', { timeout: 4 * WAIT_MS }, () => {
  let browser;
  let page;
  let errors;

  before(async () => {
    let context;
    ({ browser, context } = await openBrowser('webgpu'));
    ({ page, errors } = await openApp(context));
  });

  after(async () => {
    await browser?.close();
  });

  const target = (name) => page.getByRole('textbox', { name: new RegExp(`^Target ${name} \\(`) });
  const button = (name) => page.getByRole('button', { name, exact: true });

  test('a reachable target is reached and the readout agrees', async () => {
    await button('Use current pose').click();
    const z0 = Number(await target('z').inputValue());
    await target('x').fill('0.3');
    await target('y').fill('0.2');
    await target('z').fill(String(z0 - 0.3));
    await button('Solve IK').click();
    const status = page.getByTestId('ik-status');
    await page.waitForFunction(() => document.querySelector('[data-testid=ik-status]')?.textContent.length > 0);
    assert.match(await status.textContent(), /^Reached the target/);
    const [x, y, z] = await readEe(page);
    assert.ok(Math.abs(x - 0.3) < 1e-4 && Math.abs(y - 0.2) < 1e-4 && Math.abs(z - (z0 - 0.3)) < 1e-4, `tool at ${x}, ${y}, ${z}`);
  });

  test('an unreachable target says so and leaves the joints alone', async () => {
    const before = await readEe(page);
    await target('x').fill('10');
    await button('Solve IK').click();
    await page.waitForFunction(() => /out of reach/.test(document.querySelector('[data-testid=ik-status]')?.textContent));
    assert.deepEqual(await readEe(page), before);
  });

  test('a move plays back to the target, draws its path and plots', async () => {
    await button('Use current pose').click();
    const start = await readEe(page);
    await target('x').fill(String(start[0] - 0.2));
    await page.getByRole('textbox', { name: 'Move duration (s)' }).fill('0.5');
    const f0 = await frames(page);
    await button('Move there').click();
    await page.getByRole('img', { name: 'Torque τ' }).waitFor({ timeout: WAIT_MS });
    await waitFramesAbove(page, f0 + 5);
    await page.waitForTimeout(900);
    const [x] = await readEe(page);
    assert.ok(Math.abs(x - (start[0] - 0.2)) < 1e-4, `after the move the tool is at x = ${x}`);
    const lines = await page.getByRole('img', { name: 'Joint position q' }).locator('polyline').count();
    assert.equal(lines, 6, 'one curve per joint of the Puma 560');
  });

  test('link properties: a mass edit applies, a negative mass is refused with its place', async () => {
    const mass = page.getByRole('textbox', { name: 'L1 mass', exact: true });
    await mass.fill('3.5');
    await mass.press('Enter');
    await page.waitForFunction(() => document.querySelector('input[aria-label="L1 mass"]')?.value === '3.5');
    await mass.fill('-1');
    await mass.press('Enter');
    const alert = await waitForAlert(page);
    assert.match(alert, /links\[0\]\.mass: must not be negative/);
    assert.equal(await mass.inputValue(), '-1', 'the typed text stays for correction');
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
