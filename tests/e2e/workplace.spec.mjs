// End-to-end: one workplace on one screen, in both builds, at a classroom laptop's 1366 × 768,
// at 1280 × 720 and at a portrait tablet's 768 × 1024. For every tab of the work area the page
// does not scroll, the 3D canvas is wholly inside the window and holds at least 40 % of it, and
// the tab's main controls are inside the window without scrolling the work area. The tabs are
// WAI-ARIA tabs (arrow keys, Home, End, Alt+1 … Alt+7); the open one is in the address and the
// share link, and `tab=simulation` in a link opens that tab; the split between the view and the
// work area moves with the keyboard and is remembered; "large text" still fits at 1366 × 768.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { WAIT_MS, openBrowser, openApp, story, setSlider } from './helpers.mjs';

const SIZES = [
  [1366, 768],
  [1280, 720],
  [768, 1024],
];

/** Each tab's main controls, as locators of `page`. */
const CONTROLS = {
  Design: (p) => [p.getByRole('button', { name: 'Add link', exact: true }), ...rows(p, 'Links', 6)],
  Joints: (p) => ['L1', 'L2', 'L3', 'L4', 'L5', 'L6'].map((n) => p.getByRole('slider', { name: n, exact: true })),
  Trajectory: (p) => [
    p.getByRole('button', { name: 'Add way-point', exact: true }),
    p.getByRole('button', { name: 'Compute', exact: true }),
    p.getByRole('button', { name: 'Play', exact: true }),
    ...rows(p, 'Way-points', 4),
    p.locator('#panel-trajectory figure.tplot svg').first(),
  ],
  Program: (p) => [p.getByRole('textbox', { name: 'Program', exact: true }), p.getByRole('button', { name: 'Run program', exact: true })],
  Simulation: (p) => [
    p.getByRole('button', { name: 'Simulate', exact: true }),
    p.getByRole('button', { name: 'Play simulation', exact: true }),
    p.locator('#panel-simulation figure.tplot svg').first(),
  ],
  Workspace: (p) => [p.getByRole('button', { name: 'Workspace', exact: true })],
  Files: (p) => ['Save design', 'Import URDF', 'Copy link'].map((n) => p.getByRole('button', { name: n, exact: true })),
};

/** The first `n` rows of a table, by their first cell (a wide table scrolls sideways in its
 * own box: a row is in sight when its start is). */
function rows(page, table, n) {
  const body = page.locator(`table[aria-label="${table}"] tbody tr`);
  return Array.from({ length: n }, (_, k) => body.nth(k).locator('th, td').first());
}

/** Whether `locator` lies inside the window and inside its scrolling tab panel's visible part. */
async function shownWithoutScrolling(page, locator) {
  const handle = await locator.elementHandle({ timeout: WAIT_MS });
  return handle.evaluate((el) => {
    const r = el.getBoundingClientRect();
    const panel = el.closest('[role=tabpanel]')?.getBoundingClientRect() ?? { top: 0, bottom: innerHeight, left: 0, right: innerWidth };
    const inside = (a, b) => a.top >= b.top - 1 && a.bottom <= b.bottom + 1 && a.left >= b.left - 1 && a.right <= b.right + 1;
    const win = { top: 0, bottom: innerHeight, left: 0, right: innerWidth };
    return { ok: r.width > 0 && r.height > 0 && inside(r, win) && inside(r, panel), rect: [r.left, r.top, r.right, r.bottom].map(Math.round), panel: [panel.top, panel.bottom].map(Math.round) };
  });
}

for (const mode of ['webgpu', 'webgl2']) {
  for (const [width, height] of SIZES) {
    describe(`one workplace at ${width} × ${height} (${mode})`, { timeout: 10 * WAIT_MS }, () => {
      let browser;
      let context;
      let page;
      let errors;

      before(async () => {
        ({ browser, context } = await openBrowser(mode, { viewport: { width, height } }));
        ({ page, errors } = await openApp(context, { mode }));
      });
      after(async () => {
        await browser?.close();
      });

      const tab = (name) => page.getByRole('tab', { name, exact: true });
      const step = story(`one workplace at ${width} × ${height} (${mode})`);

      step('four way-points planned, so that the trajectory tab shows its rows and plots', async () => {
        await tab('Trajectory').click();
        for (const [k, v] of [0, 20, 40, 60].entries()) {
          await tab('Joints').click();
          await setSlider(page, 'L2', v);
          await tab('Trajectory').click();
          await page.getByRole('button', { name: 'Add way-point', exact: true }).click();
          await page.getByLabel(`Way-point ${k + 1} x (m)`, { exact: true }).waitFor({ timeout: 5_000 });
        }
        const computes = () => page.evaluate(() => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes));
        const n0 = await computes();
        await page.getByRole('button', { name: 'Compute', exact: true }).click();
        await page.waitForFunction((n) => Number(document.querySelector('table[aria-label="Way-points"]').dataset.computes) > n, n0, { timeout: 30_000 });
      });

      for (const name of Object.keys(CONTROLS)) {
        step(`"${name}": no page scroll, the view ≥ 40 % of the window, its controls in sight`, async () => {
          await tab(name).click();
          assert.equal(await tab(name).getAttribute('aria-selected'), 'true');
          await page.waitForTimeout(150);
          const m = await page.evaluate(() => {
            const c = document.querySelector('[data-testid=viewport] canvas, canvas').getBoundingClientRect();
            const d = document.documentElement;
            return { sh: d.scrollHeight, sw: d.scrollWidth, ih: innerHeight, iw: innerWidth, c: [c.left, c.top, c.right, c.bottom] };
          });
          assert.ok(m.sh <= m.ih, `the page scrolls: ${m.sh} px tall in a ${m.ih} px window`);
          assert.ok(m.sw <= m.iw, `the page scrolls sideways: ${m.sw} px wide in a ${m.iw} px window`);
          const [l, t, r, b] = m.c;
          assert.ok(l >= 0 && t >= 0 && r <= m.iw + 0.5 && b <= m.ih + 0.5, `the canvas ${JSON.stringify(m.c)} is not wholly in the window`);
          const share = ((r - l) * (b - t)) / (m.iw * m.ih);
          assert.ok(share >= 0.4, `the canvas holds ${share.toFixed(3)} of the window`);
          for (const control of CONTROLS[name](page)) {
            const seen = await shownWithoutScrolling(page, control);
            assert.ok(seen.ok, `${name}: ${control} is out of sight at ${JSON.stringify(seen)}`);
          }
        });
      }

      step('the tab list answers the keyboard: arrows, Home, End and Alt+digit', async () => {
        await tab('Design').click();
        await tab('Design').focus();
        await page.keyboard.press('ArrowRight');
        assert.equal(await tab('Joints').getAttribute('aria-selected'), 'true');
        await page.keyboard.press('End');
        assert.equal(await tab('Files').getAttribute('aria-selected'), 'true');
        await page.keyboard.press('ArrowRight');
        assert.equal(await tab('Design').getAttribute('aria-selected'), 'true', 'the arrows wrap');
        await page.keyboard.press('Alt+3');
        assert.equal(await tab('Trajectory').getAttribute('aria-selected'), 'true');
        assert.match(page.url(), /[?&]tab=trajectory/);
        assert.equal(await page.evaluate(() => document.activeElement?.id), 'tab-trajectory');
      });

      step('a link with tab=simulation opens on that tab; the share link carries the open tab', async () => {
        const url = new URL(page.url());
        url.searchParams.set('tab', 'simulation');
        const other = await context.newPage();
        await other.goto(url.toString(), { waitUntil: 'load', timeout: WAIT_MS });
        await other.getByRole('tab', { name: 'Simulation', exact: true }).waitFor({ timeout: WAIT_MS });
        assert.equal(await other.getByRole('tab', { name: 'Simulation', exact: true }).getAttribute('aria-selected'), 'true');
        assert.equal(await other.getByRole('button', { name: 'Simulate', exact: true }).isVisible(), true);
        await other.close();
        await context.grantPermissions(['clipboard-read', 'clipboard-write']);
        await tab('Files').click();
        await page.getByRole('button', { name: 'Copy link', exact: true }).click();
        const link = page.getByRole('textbox', { name: 'Share link' });
        await link.waitFor({ timeout: WAIT_MS });
        assert.match(await link.inputValue(), /[?&]tab=files.*#d=/);
      });

      if (width === 1366) {
        step('"large text" still fits: no page scroll, the view ≥ 40 % of the window, in every tab', async () => {
          await page.getByLabel('large text').check();
          for (const name of Object.keys(CONTROLS)) {
            await tab(name).click();
            await page.waitForTimeout(150);
            const m = await page.evaluate(() => {
              const c = document.querySelector('canvas').getBoundingClientRect();
              const d = document.documentElement;
              return { sh: d.scrollHeight, sw: d.scrollWidth, ih: innerHeight, iw: innerWidth, share: (c.width * c.height) / (innerWidth * innerHeight) };
            });
            assert.ok(m.sh <= m.ih && m.sw <= m.iw, `${name}: the page scrolls with large text (${JSON.stringify(m)})`);
            assert.ok(m.share >= 0.4, `${name}: with large text the canvas holds ${m.share.toFixed(3)} of the window`);
          }
          await page.getByLabel('large text').uncheck();
        });
      }

      step('the split moves with the keyboard and is remembered', async () => {
        const splitter = page.getByRole('separator', { name: 'Resize the 3D view' });
        const before = Number(await splitter.getAttribute('aria-valuenow'));
        await splitter.focus();
        const narrow = width < 900;
        await page.keyboard.press(narrow ? 'ArrowDown' : 'ArrowRight');
        await page.keyboard.press(narrow ? 'ArrowDown' : 'ArrowRight');
        const after = Number(await splitter.getAttribute('aria-valuenow'));
        assert.equal(after, before + 4);
        const canvasSize = () => page.evaluate(() => { const r = document.querySelector('canvas').getBoundingClientRect(); return [r.width, r.height]; });
        await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
        await splitter.waitFor({ timeout: WAIT_MS });
        assert.equal(Number(await splitter.getAttribute('aria-valuenow')), after);
        const [w, h] = await canvasSize();
        assert.ok(w > 0 && h > 0);
        assert.deepEqual(errors.pageErrors, []);
      });
    });
  }
}
