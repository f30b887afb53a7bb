// End-to-end: `?embed=1` in an <iframe> of a page from another origin (a course page): only the
// 3D view and the joint sliders, filling the frame; the shared design of `#d=…&embed=1`; the
// sliders move the arm; nothing is written to the app's storage.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { serve } from './serve.mjs';
import { appUrl, watchErrors } from './browser.mjs';
import { WAIT_MS, openBrowser, openApp, waitForTable, story, openTab } from './helpers.mjs';

const FRAME = { width: 640, height: 420 };

for (const mode of ['webgpu', 'webgl2']) {
  describe(`embed (${mode})`, { timeout: 10 * WAIT_MS }, () => {
    let browser;
    let context;
    let course; // the embedding page's server (another origin: its own port)
    let dir;
    let page;
    let errors;
    let shared; // the share fragment of the Stanford arm
    let stanfordNames;
    let stanfordSliders; // [label, min, max] of each slider

    /** [label, min, max] of each slider (the ranges tell arms with the same link names apart). */
    const sliderSignature = (sliders) => sliders.evaluateAll((els) => els.map((e) => [e.getAttribute('aria-label'), e.min, e.max]));

    before(async () => {
      ({ browser, context } = await openBrowser(mode));
      dir = mkdtempSync(join(tmpdir(), 'linklab-embed-'));
      course = await serve({ dir, port: 0, quiet: true });
    });
    after(async () => {
      await browser?.close();
      course?.server.close();
      if (dir) rmSync(dir, { recursive: true, force: true });
    });

    /** Opens the course page with an iframe of `src`; returns the frame once its view drew. */
    async function embedIn(src) {
      writeFileSync(
        join(dir, 'index.html'),
        `<!doctype html><html><head><title>Course</title></head><body><h1>Week 3: the Stanford arm</h1>` +
          `<iframe title="LinkLab" src="${src}" width="${FRAME.width}" height="${FRAME.height}"></iframe></body></html>`,
      );
      page = await context.newPage();
      errors = watchErrors(page);
      await page.goto(course.url, { waitUntil: 'load', timeout: WAIT_MS });
      const frame = page.frames().find((f) => f !== page.mainFrame());
      assert.ok(frame, 'the iframe is there');
      await frame.getByRole('group', { name: 'Joint values' }).getByRole('slider').first().waitFor({ timeout: WAIT_MS });
      await frame.waitForFunction(() => Number(document.querySelector('[data-testid=viewport]')?.getAttribute('data-frames')) > 0, null, { timeout: WAIT_MS });
      return frame;
    }

    const step = story(`embed (${mode}): the view and the sliders, nothing else`);

    step('the app gives a share link of the Stanford arm', async () => {
      const app = await openApp(context, { mode });
      await app.page.getByRole('combobox', { name: 'Preset' }).selectOption('stanford');
      await waitForTable(app.page);
      stanfordNames = await app.page.evaluate(() => [...document.querySelectorAll('table[aria-label="Links"] tbody tr input[aria-label$=" name"]')].map((i) => i.value));
      await openTab(app.page, 'Joints');
      stanfordSliders = await sliderSignature(app.page.getByRole('group', { name: 'Joint values' }).getByRole('slider'));
      await openTab(app.page, 'Files');
      await app.page.getByRole('button', { name: 'Copy link', exact: true }).click();
      const field = app.page.locator('input[aria-label="Share link"]');
      await field.waitFor({ state: 'visible', timeout: 10_000 });
      shared = new URL(await field.inputValue()).hash.slice(1);
      assert.match(shared, /^d=/);
      // The app's own storage is cleared, so that anything the embed writes would show: from a
      // page of its origin that runs no app (the app's pending autosave dies with its page).
      await app.page.close();
      const blank = await context.newPage();
      await blank.goto(new URL('/favicon.svg', appUrl(mode)).href);
      await blank.evaluate(() => localStorage.clear());
      await blank.close();
    });

    step('#d=…&embed=1 in a cross-origin iframe: the shared arm, its sliders and the view only', async () => {
      const frame = await embedIn(`${appUrl(mode)}#${shared}&embed=1`);
      assert.notEqual(new URL(frame.url()).origin, new URL(course.url).origin, 'the frame is cross-origin');
      const sliders = frame.getByRole('group', { name: 'Joint values' }).getByRole('slider');
      assert.equal(await sliders.count(), stanfordNames.length);
      const labels = await sliders.evaluateAll((els) => els.map((e) => e.getAttribute('aria-label')));
      assert.deepEqual(labels, stanfordNames, 'one slider per link of the shared arm');
      assert.deepEqual(await sliderSignature(sliders), stanfordSliders, 'with its joint ranges');
      // Nothing else: no toolbar, link table, panels, buttons or other form fields that a user sees.
      const seen = await frame.evaluate(() => {
        const visible = (e) => e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
        return {
          controls: [...document.querySelectorAll('button, select, textarea, input:not([type=range])')].filter(visible).length,
          headers: [...document.querySelectorAll('header, table, h1')].filter(visible).length,
          canvas: document.querySelector('canvas[data-testid=viewport]').getBoundingClientRect().toJSON(),
          page: { width: innerWidth, height: innerHeight, scrollHeight: document.scrollingElement.scrollHeight },
        };
      });
      assert.equal(seen.controls, 0, 'no control besides the sliders');
      assert.equal(seen.headers, 0, 'no toolbar or table');
      assert.ok(seen.page.scrollHeight <= seen.page.height + 1, `the page fits its frame (${seen.page.scrollHeight} > ${seen.page.height})`);
      assert.ok(seen.canvas.width >= 0.9 * FRAME.width, `the view is the frame's width (${seen.canvas.width})`);
      assert.ok(seen.canvas.height >= 0.4 * FRAME.height, `the view takes most of the frame's height (${seen.canvas.height})`);
      assert.deepEqual(errors.pageErrors, []);
    });

    step('a slider moves the arm in the view, and the embed keeps nothing in storage', async () => {
      const frame = page.frames().find((f) => f !== page.mainFrame());
      const canvas = frame.locator('canvas[data-testid=viewport]');
      const before = await canvas.screenshot();
      const first = frame.getByRole('group', { name: 'Joint values' }).getByRole('slider').first();
      await first.evaluate((el) => {
        el.value = String(Number(el.min) + 0.8 * (Number(el.max) - Number(el.min)));
        el.dispatchEvent(new Event('input', { bubbles: true }));
      });
      await page.waitForTimeout(1_000);
      const after = await canvas.screenshot();
      assert.ok(!before.equals(after), 'the view changed');
      assert.deepEqual(await frame.evaluate(() => Object.keys(localStorage)), [], 'nothing stored');
      await page.close();
    });

    step('?embed=1 with no design opens the default arm, not the visitor\'s working copy', async () => {
      // The app's own origin (no iframe: the browser partitions a framed page's storage, which
      // would hide the working copy whatever the embed did).
      const app = await openApp(context, { mode });
      await app.page.getByRole('combobox', { name: 'Preset' }).selectOption('stanford');
      await app.page.waitForFunction(() => (localStorage.getItem('linklab.v1.working') ?? '').includes('Stanford'), null, { timeout: WAIT_MS });
      await app.page.goto(appUrl(mode, 'embed=1'), { waitUntil: 'load', timeout: WAIT_MS });
      const sliders = app.page.getByRole('group', { name: 'Joint values' }).getByRole('slider');
      await sliders.first().waitFor({ timeout: WAIT_MS });
      const signature = await sliderSignature(sliders);
      assert.equal(signature.length, 6, 'the Puma 560 has six joints');
      assert.notDeepEqual(signature, stanfordSliders, 'not the Stanford arm of the working copy');
      assert.ok((await app.page.evaluate(() => localStorage.getItem('linklab.v1.working'))).includes('Stanford'), 'the working copy is untouched');
      await app.page.close();
    });
  });
}
