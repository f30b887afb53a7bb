// End-to-end: the first minute, as a teacher opening the link meets it (plain headless Chromium,
// so the page picks its build by itself). A console free of errors and no failed request (the
// favicon); the Puma 560 at the Toolbox's nominal pose, not singular, framed so the arm fills
// most of the view; the wheel and a trackpad pinch zoom in on wheel up / pinch-out, towards the
// pointer; the selected link is announced (aria-selected); an IK error reads as a number.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import pngjs from 'pngjs';
import { colouredBox } from './image.mjs';
import { launch, appUrl, watchErrors } from './browser.mjs';
import { WAIT_MS, waitFramesAbove, frames, openTab } from './helpers.mjs';

const { PNG } = pngjs;

describe('the first visit', { timeout: 4 * WAIT_MS }, () => {
  let browser;
  let page;
  let errors;
  const failed = [];

  before(async () => {
    browser = await launch('plain');
    page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    errors = watchErrors(page);
    page.on('response', (r) => r.status() >= 400 && failed.push(`${r.status()} ${r.url()}`));
    page.on('requestfailed', (r) => !/ERR_ABORTED/.test(r.failure()?.errorText ?? '') && failed.push(`${r.failure()?.errorText} ${r.url()}`));
    await page.goto(appUrl('plain'), { waitUntil: 'load', timeout: WAIT_MS });
    await openTab(page, 'Design');
    await page.getByRole('table', { name: 'Links' }).locator('tr:has(td)').first().waitFor({ timeout: WAIT_MS });
    await waitFramesAbove(page, 0);
    await page.waitForTimeout(500);
  });

  after(async () => {
    await browser?.close();
  });

  const canvas = () => page.getByTestId('viewport');
  const distance = async () => Number(await canvas().getAttribute('data-camera-distance'));

  test('opens the Puma 560 at its nominal pose, with no singularity warning', async () => {
    await openTab(page, 'Joints');
    const sliders = await Promise.all(
      [1, 2, 3, 4, 5, 6].map((j) => page.getByRole('slider', { name: `L${j}`, exact: true }).inputValue().then(Number)),
    );
    assert.deepEqual(sliders.map((v) => Math.round(v)), [0, 45, -180, 0, 45, 0], 'qn = (0, 45°, 180°, 0, 45°, 0)');
    const singularity = page.getByTestId('singularity');
    assert.equal(await singularity.evaluate((el) => el.classList.contains('warning')), false, await singularity.textContent());
  });

  test('frames the arm so that it fills most of the view', async (t) => {
    const png = PNG.sync.read(await canvas().screenshot({ timeout: WAIT_MS }));
    const box = colouredBox(png);
    t.diagnostic(`the arm spans ${(100 * box.w).toFixed(0)} % of the width and ${(100 * box.h).toFixed(0)} % of the height`);
    assert.ok(Math.max(box.w, box.h) >= 0.6, `the arm spans only ${JSON.stringify(box)} of the view`);
  });

  async function wheelAt(x, y, deltaY, ctrl = false) {
    const n = await frames(page);
    const before = await distance();
    await page.mouse.move(x, y);
    if (ctrl) await page.keyboard.down('Control');
    await page.mouse.wheel(0, deltaY);
    if (ctrl) await page.keyboard.up('Control');
    await waitFramesAbove(page, n, 10_000);
    await page.waitForFunction((d) => Number(document.querySelector('[data-testid=viewport]').dataset.cameraDistance) !== d, before, { timeout: 5_000 });
    return (await distance()) / before;
  }

  test('wheel up and a pinch-out zoom in, wheel down and a pinch-in zoom out', async () => {
    const box = await canvas().boundingBox();
    const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
    assert.ok((await wheelAt(cx, cy, -100)) < 1, 'wheel up comes closer');
    assert.ok((await wheelAt(cx, cy, 100)) > 1, 'wheel down backs off');
    assert.ok((await wheelAt(cx, cy, -10, true)) < 1, 'a pinch-out (ctrl + wheel up) comes closer');
    assert.ok((await wheelAt(cx, cy, 10, true)) > 1, 'a pinch-in backs off');
  });

  test('zooming in moves the view towards the pointer', async () => {
    const c = canvas();
    const box = await c.boundingBox();
    const tool = async () => [Number(await c.getAttribute('data-tool-x')), Number(await c.getAttribute('data-tool-y'))];
    const [tx, ty] = await tool();
    // The pointer a quarter of the view away from the tool's image.
    const [px, py] = [tx + box.width / 4, ty];
    const ratio = await wheelAt(box.x + px, box.y + py, -200);
    assert.ok(ratio < 1, 'closer');
    const [ax, ay] = await tool();
    const before = Math.hypot(tx - px, ty - py);
    const after = Math.hypot(ax - px, ay - py);
    // Points move away from the pointer by about the zoom (the tool is near the target plane).
    assert.ok(after > 1.2 * before, `the tool's image moved from ${before.toFixed(1)} to ${after.toFixed(1)} px from the pointer`);
    assert.ok(Math.abs(ay - py) < 0.25 * after, `and along the line from the pointer (${ax}, ${ay})`);
  });

  test('the selected link row says so to assistive technology', async () => {
    await openTab(page, 'Design');
    const rows = page.getByRole('table', { name: 'Links' }).locator('tr:has(td)');
    assert.equal(await rows.nth(0).getAttribute('aria-selected'), 'true');
    assert.equal(await rows.nth(1).getAttribute('aria-selected'), 'false');
    await rows.nth(2).locator('td').first().click();
    await page.waitForFunction(() => document.querySelectorAll('table[aria-label=Links] tr[aria-selected=true]').length === 1 &&
      document.querySelectorAll('table[aria-label=Links] tr:has(td)')[2].getAttribute('aria-selected') === 'true', null, { timeout: 5_000 });
  });

  test('an unreachable IK target reads its error as a number with its unit', async () => {
    const target = (name) => page.getByRole('textbox', { name: new RegExp(`^Target ${name} \\(`) });
    await openTab(page, 'Joints');
    await target('x').fill('5');
    await page.getByRole('button', { name: 'Solve IK', exact: true }).click();
    const status = page.getByTestId('ik-status');
    await page.waitForFunction(() => /out of reach/.test(document.querySelector('[data-testid=ik-status]')?.textContent ?? ''), null, { timeout: 10_000 });
    const text = await status.textContent();
    assert.match(text, /position error \d+(\.\d{1,2})? m, rotation error [0-9.e-]+°/, text);
    assert.doesNotMatch(text, /\de0\b/, text);
  });

  test('the console has no error and no request failed', () => {
    assert.deepEqual(errors.pageErrors, [], 'uncaught errors');
    assert.deepEqual(errors.consoleErrors, [], 'console errors');
    assert.deepEqual(failed, [], 'failed requests');
  });
});
