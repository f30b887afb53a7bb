// End-to-end: the 3D viewport on both backends. It reports its backend, orbiting changes the
// picture, four views draw the arm each with its own camera; and it prints (as # METRIC lines) the main-thread time per frame while orbiting the
// 7-DOF preset and the time from navigation start to the first frame a user can see: the first
// animation frame after the page's first draw call, as ../shared/bench/first-frame measures it.
// Speeds are figures, not pass/fail: only generous sanity bounds are asserted.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import pngjs from 'pngjs';
import { launch, appUrl, modeConfig, watchErrors } from './browser.mjs';
import { WAIT_MS, median, metric, frames, waitFramesAbove, openTab } from './helpers.mjs';
import { diffFraction, foregroundFraction, viewOf, writeDifference } from './image.mjs';

const { PNG } = pngjs;
const HERE = dirname(fileURLToPath(import.meta.url));
const RESULTS = join(HERE, 'test-results');

const FRAME_MS_TARGET = 8; // print-only
const FRAME_MS_SANITY = 200;
const ORBIT_MOVES = 60;
const FIRST_FRAME_RUNS = 5;
const FIRST_FRAME_TARGET_MS = 550; // print-only

// Marks the first WebGL draw call or WebGPU submit, then the first animation frame after it:
// when the drawn frame can reach the screen (a long task after the draw delays it).
const FIRST_FRAME_PROBE = `(() => {
  const w = window; w.__firstFrame = {};
  function mark() {
    if (w.__firstFrame.draw !== undefined) return;
    w.__firstFrame.draw = performance.now();
    requestAnimationFrame(() => { w.__firstFrame.frame = performance.now(); });
  }
  for (const C of [w.WebGLRenderingContext, w.WebGL2RenderingContext]) {
    if (!C) continue;
    for (const f of ['drawElements', 'drawArrays', 'drawElementsInstanced', 'drawArraysInstanced', 'drawRangeElements']) {
      const o = C.prototype[f]; if (!o) continue;
      C.prototype[f] = function (...a) { mark(); return o.apply(this, a); };
    }
  }
  if (w.GPUQueue) { const o = GPUQueue.prototype.submit; GPUQueue.prototype.submit = function (...a) { mark(); return o.apply(this, a); }; }
})();`;

async function waitDrawn(page) {
  await page.waitForFunction(
    () => Number(document.querySelector('[data-testid=viewport]')?.getAttribute('data-frames')) >= 1,
    null,
    { timeout: WAIT_MS },
  );
}

/** Waits until no frame has been drawn for `quietMs` (the view redraws only on change). */
async function waitIdle(page, quietMs = 300) {
  let n = await frames(page);
  for (let i = 0; i < 50; i++) {
    await page.waitForTimeout(quietMs);
    const m = await frames(page);
    if (m === n) return;
    n = m;
  }
}

for (const mode of ['webgpu', 'webgl2']) {
  const backend = modeConfig(mode).backend;

  describe(`viewport on ${backend}`, { timeout: 10 * WAIT_MS }, () => {
    let browser;
    let page;
    let errors;
    let canvas;

    before(async () => {
      browser = await launch(mode);
      page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
      errors = watchErrors(page);
      await page.goto(appUrl(mode), { waitUntil: 'load', timeout: WAIT_MS });
      canvas = page.getByTestId('viewport');
      await canvas.waitFor({ state: 'visible', timeout: WAIT_MS });
      await waitDrawn(page);
    });

    after(async () => {
      await browser?.close();
    });

    test(`reports data-backend=${backend}`, async () => {
      assert.equal(await canvas.getAttribute('data-backend'), backend);
      assert.equal(await canvas.getAttribute('data-error'), null, 'no draw error');
    });

    test('the grid shows its x and y axis labels on the canvas and its cell size', async () => {
      await waitIdle(page);
      const box = await canvas.boundingBox();
      for (const id of ['x-axis-label', 'y-axis-label']) {
        const label = page.getByTestId(id);
        await label.waitFor({ state: 'visible', timeout: WAIT_MS });
        const b = await label.boundingBox();
        const [x, y] = [b.x + b.width / 2, b.y + b.height / 2];
        assert.ok(x >= box.x && x <= box.x + box.width && y >= box.y && y <= box.y + box.height,
          `${id} at (${x}, ${y}) is outside the canvas ${JSON.stringify(box)}`);
      }
      assert.match(await page.getByTestId('grid-scale').textContent(), /^grid \d+(\.\d+)? (mm|m)$/);
    });

    test('orbiting (drag 200 px) changes the picture', async (t) => {
      await waitIdle(page);
      const before = PNG.sync.read(await canvas.screenshot({ timeout: WAIT_MS }));
      const xLabelBefore = await page.getByTestId('x-axis-label').boundingBox();
      const box = await canvas.boundingBox();
      const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
      const n = await frames(page);
      await page.mouse.move(cx - 100, cy);
      await page.mouse.down();
      await page.mouse.move(cx + 100, cy, { steps: 10 });
      await page.mouse.up();
      await waitFramesAbove(page, n, 10_000);
      await waitIdle(page);
      const shot = await canvas.screenshot({ timeout: WAIT_MS });
      const afterPng = PNG.sync.read(shot);
      mkdirSync(RESULTS, { recursive: true });
      writeFileSync(join(RESULTS, `orbit-${mode}.png`), shot);
      const fraction = diffFraction(before, afterPng);
      t.diagnostic(`${backend}: ${(100 * fraction).toFixed(2)} % of pixels changed after orbiting`);
      if (fraction < 0.01) {
        const diff = writeDifference(join(RESULTS, `orbit-${mode}.difference.png`), before, afterPng);
        assert.fail(`orbiting changed only ${(100 * fraction).toFixed(3)} % of the pixels (difference in ${diff})`);
      }
      const xLabelAfter = await page.getByTestId('x-axis-label').boundingBox();
      assert.ok(xLabelBefore, 'the x axis label was on the canvas before orbiting');
      assert.ok(xLabelAfter, 'the x axis label is on the canvas after orbiting');
      const moved = Math.hypot(xLabelAfter.x - xLabelBefore.x, xLabelAfter.y - xLabelBefore.y);
      assert.ok(moved > 5, `the x axis label follows the orbit (moved ${moved.toFixed(1)} px)`);
    });

    /** Orbits from (x, y) by small steps and returns the main-thread ms of each frame drawn. */
    async function orbitFrameMs(x, y) {
      await page.mouse.move(x, y);
      await page.mouse.down();
      const ms = [];
      try {
        for (let i = 0; i < ORBIT_MOVES; i++) {
          const n = await frames(page);
          x += 3;
          y += i % 2 ? 1 : -1;
          await page.mouse.move(x, y);
          await waitFramesAbove(page, n, 10_000);
          ms.push(Number(await canvas.getAttribute('data-frame-ms')));
        }
      } finally {
        await page.mouse.up();
      }
      assert.ok(ms.every(Number.isFinite), `data-frame-ms values: ${ms}`);
      return ms;
    }

    /** Prints a frame-time figure and asserts only its sanity bound. */
    function reportFrameMs(t, name, what, ms) {
      const med = median(ms);
      const sorted = [...ms].sort((a, b) => a - b);
      const p90 = sorted[Math.floor(0.9 * (sorted.length - 1))];
      metric(name, { preset: 'redundant7', frames: ms.length, median: med, p90, max: sorted.at(-1) });
      t.diagnostic(`${backend}, ${what}: frame ms median ${med.toFixed(3)}, p90 ${p90.toFixed(3)}, max ${sorted.at(-1).toFixed(3)} (target ${FRAME_MS_TARGET} ms, print-only)`);
      assert.ok(med <= FRAME_MS_SANITY, `median main-thread frame time ${med.toFixed(3)} ms on ${backend}: the viewport is stuck`);
    }

    test('frame time while orbiting the 7-DOF preset (a figure; sanity bound only)', async (t) => {
      const n0 = await frames(page);
      await page.locator('select[aria-label=Preset]').selectOption('redundant7');
      await openTab(page, 'Joints');
      await page.getByRole('slider', { name: 'L7', exact: true }).waitFor({ state: 'attached', timeout: 10_000 });
      await waitFramesAbove(page, n0, 10_000);
      await waitIdle(page);
      const box = await canvas.boundingBox();
      const ms = await orbitFrameMs(box.x + box.width / 2 - 90, box.y + box.height / 2);
      reportFrameMs(t, `orbit_frame_ms_${backend}`, 'one view', ms);
    });

    test('four views: each draws the arm with its own camera, and an orbit or a standard view turns only the view it is aimed at', async (t) => {
      const shot = async () => PNG.sync.read(await canvas.screenshot({ timeout: WAIT_MS }));
      const n0 = await frames(page);
      await page.locator('select[aria-label=Views]').selectOption('4');
      assert.equal(await canvas.getAttribute('data-views'), '4');
      await waitFramesAbove(page, n0, 10_000);
      await waitIdle(page);
      const box = await canvas.boundingBox();
      // A click in the top-right view makes it the active one (its outline is marked).
      await page.mouse.click(box.x + 0.75 * box.width, box.y + 0.25 * box.height);
      await page.getByTestId('view-2').and(page.locator('.active')).waitFor({ timeout: 10_000 });
      assert.equal(await page.locator('.view-outline').count(), 4, 'an outline over each view');
      assert.deepEqual(await page.locator('.view-outline').allTextContents(), ['iso', 'front', 'side', 'top'], 'each view is labelled with its standard view');
      const outline = await page.getByTestId('view-4').boundingBox();
      assert.ok(Math.abs(outline.x + outline.width - (box.x + box.width)) < 2 && Math.abs(outline.width - box.width / 2) < 2,
        `the fourth view's outline covers the bottom-right quarter (${JSON.stringify(outline)} in ${JSON.stringify(box)})`);
      await waitIdle(page);
      const four = await shot();
      mkdirSync(RESULTS, { recursive: true });
      writeFileSync(join(RESULTS, `four-views-${mode}.png`), PNG.sync.write(four));
      const views = [0, 1, 2, 3].map((i) => viewOf(four, i));
      views.forEach((v, i) => {
        const drawn = foregroundFraction(v);
        t.diagnostic(`${backend}: view ${i + 1} draws ${(100 * drawn).toFixed(1)} % of its pixels`);
        assert.ok(drawn > 0.01, `view ${i + 1} shows the arm (${(100 * drawn).toFixed(2)} % drawn)`);
        for (let j = 0; j < i; j++) {
          const d = diffFraction(v, views[j]);
          assert.ok(d > 0.01, `views ${j + 1} and ${i + 1} differ (${(100 * d).toFixed(2)} %)`);
        }
      });
      // Each change touches the active view only.
      const onlyView2Changes = async (what, act) => {
        const before = await shot();
        const n = await frames(page);
        await act();
        await waitFramesAbove(page, n, 10_000);
        await waitIdle(page);
        const after = await shot();
        for (let i = 0; i < 4; i++) {
          const d = diffFraction(viewOf(before, i), viewOf(after, i));
          if (i === 1) assert.ok(d > 0.01, `${what} changed view 2 (${(100 * d).toFixed(2)} %)`);
          else assert.ok(d < 0.002, `${what} left view ${i + 1} as it was (${(100 * d).toFixed(2)} % changed)`);
        }
      };
      await onlyView2Changes('an orbit in view 2', async () => {
        let [x, y] = [box.x + 0.75 * box.width, box.y + 0.25 * box.height];
        await page.mouse.move(x, y);
        await page.mouse.down();
        for (let i = 0; i < 10; i++) await page.mouse.move((x += 8), y);
        await page.mouse.up();
      });
      assert.equal(await page.getByTestId('view-2').textContent(), '', 'an orbited view loses its label');
      await onlyView2Changes('the Top button', () => page.getByRole('button', { name: 'Top', exact: true }).click());
      assert.equal(await page.getByTestId('view-2').textContent(), 'top');
    });

    test('frame time while orbiting the 7-DOF preset in four views (a figure; sanity bound only)', async (t) => {
      assert.equal(await canvas.getAttribute('data-views'), '4');
      const box = await canvas.boundingBox();
      const ms = await orbitFrameMs(box.x + box.width / 4 - 60, box.y + box.height / 4);
      reportFrameMs(t, `orbit_frame_ms_four_views_${backend}`, 'four views', ms);
      const n = await frames(page);
      await page.locator('select[aria-label=Views]').selectOption('1');
      assert.equal(await canvas.getAttribute('data-views'), '1');
      await waitFramesAbove(page, n, 10_000);
      assert.equal(await page.locator('.view-outline').count(), 0, 'one view has no outlines');
    });

    test('raised no page error', () => {
      assert.deepEqual(errors.pageErrors, []);
    });
  });

  describe(`time to first frame on ${backend}`, { timeout: (FIRST_FRAME_RUNS + 2) * WAIT_MS }, () => {
    test(`navigation start → first frame on screen, median of ${FIRST_FRAME_RUNS} fresh browsers`, async (t) => {
      const runs = [];
      const parts = [];
      for (let i = 0; i < FIRST_FRAME_RUNS; i++) {
        const b = await launch(mode);
        try {
          // bypassCSP only so that the probe may run; the page itself is unchanged.
          const p = await b.newPage({ viewport: { width: 1280, height: 800 }, bypassCSP: true });
          await p.addInitScript(FIRST_FRAME_PROBE);
          await p.goto(appUrl(mode), { waitUntil: 'load', timeout: WAIT_MS });
          await waitDrawn(p);
          await p.waitForFunction(() => window.__firstFrame?.frame !== undefined, null, { timeout: WAIT_MS });
          const m = await p.evaluate(() => ({
            first: window.__firstFrame.frame,
            draw: window.__firstFrame.draw,
            submitted: performance.getEntriesByName('linklab-first-frame')[0]?.startTime ?? null,
            dcl: performance.getEntriesByType('navigation')[0]?.domContentLoadedEventEnd ?? null,
            wasm: performance.getEntriesByType('resource').find((r) => r.name.endsWith('.wasm'))?.responseEnd ?? null,
          }));
          assert.ok(Number.isFinite(m.first) && m.first >= m.draw, `first frame ${m.first} after the draw call ${m.draw}`);
          assert.ok(Number.isFinite(m.submitted), 'the app marks linklab-first-frame when it submits its first draw');
          runs.push(m.first);
          parts.push(`${m.first.toFixed(0)} (draw call ${m.draw.toFixed(0)}, wasm fetched ${m.wasm?.toFixed(0)}, DOMContentLoaded ${m.dcl?.toFixed(0)})`);
        } finally {
          await b.close();
        }
      }
      const med = median(runs);
      metric(`first_frame_ms_${backend}`, {
        median: med,
        runs: runs.map((r) => r.toFixed(1)).join(','),
        target: FIRST_FRAME_TARGET_MS,
        met: med <= FIRST_FRAME_TARGET_MS,
      });
      t.diagnostic(`${backend}: first frame at ${parts.join('; ')} ms (median ${med.toFixed(1)} ms; target ${FIRST_FRAME_TARGET_MS} ms, print-only)`);
      assert.ok(med < 5000, `median time to first frame ${med.toFixed(1)} ms`);
    });
  });
}
