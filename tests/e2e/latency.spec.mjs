// End-to-end: latency from a joint slider's `input` event to (a) the updated end-effector
// readout in the matrices panel and (b) the next drawn frame, on the 7-DOF preset, on both
// backends.
// Both are figures (# METRIC lines), not pass/fail: the target of a median ≤ 4 ms to the
// matrices is printed with the figure, and only a generous sanity bound is asserted, so a
// loaded CI machine cannot turn the suite red.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { WAIT_MS, openBrowser, openApp, median, metric, setSlider, waitFramesAbove, frames, openTab } from './helpers.mjs';

const ITERATIONS = 50;
const MATRICES_TARGET_MS = 4; // print-only
const MATRICES_SANITY_MS = 250;

for (const mode of ['webgpu', 'webgl2']) describe(`slider → matrices → frame latency (7-DOF preset, ${mode})`, { timeout: 4 * WAIT_MS }, () => {
  let browser;
  let page;
  let errors;

  before(async () => {
    let context;
    ({ browser, context } = await openBrowser(mode));
    ({ page, errors } = await openApp(context, { mode }));
    await page.waitForFunction(() => Number(document.querySelector('[data-testid=viewport]')?.getAttribute('data-frames')) >= 1, null, {
      timeout: WAIT_MS,
    });
    const n = await frames(page);
    await page.locator('select[aria-label=Preset]').selectOption('redundant7');
    await openTab(page, 'Joints');
    await page.getByRole('slider', { name: 'L7', exact: true }).waitFor({ state: 'attached', timeout: 10_000 });
    await waitFramesAbove(page, n, 10_000);
    // Bend the shoulder so that turning the base joint moves the tool in x (at home the arm is
    // vertical and x stays 0).
    await setSlider(page, 'L2', 40);
    await page.waitForTimeout(300);
  });

  after(async () => {
    await browser?.close();
  });

  test('slider input → matrices → frame latency (figures; sanity bound only)', async (t) => {
    const result = await page.evaluate(async (iterations) => {
      const input = document.getElementById('joint-0');
      const canvas = document.querySelector('[data-testid=viewport]');
      const eeText = () => document.querySelector('[data-testid=ee-x]')?.textContent;
      // The readout may be re-rendered as new nodes: watch the panel that holds it.
      const panel = document.querySelector('[data-testid=ee-x]').closest('section') ?? document.body;
      const lo = Number(input.min);
      const hi = Number(input.max);
      const toMatrices = [];
      const toFrame = [];
      const failures = [];
      for (let i = 0; i < iterations; i++) {
        // Alternate between two sweeps so that every value differs from the last.
        const target = lo + (hi - lo) * (0.2 + 0.6 * ((i * 7) % iterations) / iterations);
        const beforeText = eeText();
        const beforeFrames = Number(canvas.getAttribute('data-frames'));
        input.value = String(target);
        let t0 = 0;
        const sample = await new Promise((resolve) => {
          let tText = null;
          let tFrame = null;
          const done = () => {
            if (tText !== null && tFrame !== null) {
              textObs.disconnect();
              frameObs.disconnect();
              clearTimeout(timer);
              resolve({ tText, tFrame });
            }
          };
          const textObs = new MutationObserver(() => {
            if (tText === null && eeText() !== beforeText) {
              tText = performance.now();
              done();
            }
          });
          const frameObs = new MutationObserver(() => {
            if (tFrame === null && Number(canvas.getAttribute('data-frames')) > beforeFrames) {
              tFrame = performance.now();
              done();
            }
          });
          textObs.observe(panel, { subtree: true, childList: true, characterData: true });
          frameObs.observe(canvas, { attributes: true, attributeFilter: ['data-frames'] });
          const timer = setTimeout(() => {
            textObs.disconnect();
            frameObs.disconnect();
            resolve({ tText, tFrame, timeout: true });
          }, 2000);
          t0 = performance.now();
          input.dispatchEvent(new Event('input', { bubbles: true }));
        });
        if (sample.timeout) {
          failures.push({ i, value: input.value, text: sample.tText !== null, frame: sample.tFrame !== null });
        } else {
          toMatrices.push(sample.tText - t0);
          toFrame.push(sample.tFrame - t0);
        }
        // Pause 40–56 ms: the previous frame (software GPU here) is done, and inputs land at
        // different phases of the 60 Hz frame clock, so to-frame samples the real wait for the
        // next animation frame rather than a fixed one or a backlog.
        await new Promise((r) => setTimeout(r, 40 + ((i * 7) % 17)));
      }
      return { toMatrices, toFrame, failures };
    }, ITERATIONS);

    assert.deepEqual(result.failures, [], 'every slider move updated the readout and drew a frame within 2 s');
    assert.equal(result.toMatrices.length, ITERATIONS);
    const mMat = median(result.toMatrices);
    const mFrame = median(result.toFrame);
    const p90 = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(0.9 * (xs.length - 1))];
    const max = (xs) => Math.max(...xs);
    const backend = await page.getByTestId('viewport').getAttribute('data-backend');
    assert.equal(backend, mode);
    for (const [name, xs, med] of [['slider_to_matrices_ms', result.toMatrices, mMat], ['slider_to_frame_ms', result.toFrame, mFrame]]) {
      metric(name, { backend, preset: 'redundant7', n: xs.length, median: med, p90: p90(xs), max: max(xs) });
    }
    t.diagnostic(
      `${backend}: input → matrices median ${mMat.toFixed(3)} ms (target ${MATRICES_TARGET_MS} ms, ` +
        `${mMat <= MATRICES_TARGET_MS ? 'met' : 'not met'}); input → frame median ${mFrame.toFixed(3)} ms`,
    );
    assert.ok(mMat <= MATRICES_SANITY_MS, `median input → matrices ${mMat.toFixed(3)} ms: the app is stuck`);
    assert.ok(mFrame >= mMat, 'the frame is not counted before the readout changes');
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
