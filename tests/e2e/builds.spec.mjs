// End-to-end: the page's two builds (see index.html and www/loader.js). A browser with WebGPU
// downloads only the lean WebGPU build; ?backend=gl downloads only the WebGL2 build; and where
// navigator.gpu gives no adapter (Chromium with --disable-gpu) the page switches to the WebGL2
// build under ?backend=gl, keeping the design the link carried: in place when the loader learns
// it before the WebGPU build is ready, else by reopening itself. Also prints the time to the
// first frame in a plain headless Chromium (no GPU flags), counted from the first navigation
// (print-only target: 550 ms). A browser without WebAssembly SIMD, which both builds need, is
// told so on the page.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { launch, baseUrl, watchErrors } from './browser.mjs';
import { WAIT_MS, median, metric, waitForTable, readTable, openTab } from './helpers.mjs';

const WEBGPU_WASM = /\/linklab-web-[0-9a-f]+_bg\.wasm$/;
const GL_WASM = /\/linklab-web-gl-[0-9a-f]+_bg\.wasm$/;

/** Opens `url` in a fresh browser for `mode`, after `prepare(page)` if given; returns the page,
 * its browser and its errors. */
async function open(mode, url, prepare = async () => {}) {
  const browser = await launch(mode);
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = watchErrors(page);
  await prepare(page);
  await page.goto(url, { waitUntil: 'load', timeout: WAIT_MS });
  return { browser, page, errors };
}

/** The backend the viewport settled on ('webgpu', 'webgl2' or 'none'). */
async function backendOf(page) {
  const canvas = page.getByTestId('viewport');
  await page.waitForFunction(
    () => {
      const b = document.querySelector('[data-testid=viewport]')?.getAttribute('data-backend');
      return b && b !== 'pending';
    },
    null,
    { timeout: WAIT_MS },
  );
  return canvas.getAttribute('data-backend');
}

/** The .wasm files this page fetched. */
async function wasmFetched(page) {
  return page.evaluate(() => performance.getEntriesByType('resource').map((r) => r.name).filter((n) => n.endsWith('.wasm')));
}

describe('the page loads one build', { timeout: 6 * WAIT_MS }, () => {
  /** Opens `url` in `mode` (after `prepare(page)` if given) and checks the viewport's backend
   * and the one wasm fetched. */
  async function expectOneBuild(mode, url, backend, wasmName, prepare) {
    const { browser, page, errors } = await open(mode, url, prepare);
    try {
      assert.equal(await backendOf(page), backend);
      const wasm = await wasmFetched(page);
      assert.equal(wasm.length, 1, `fetched ${wasm.join(', ')}`);
      assert.match(wasm[0], wasmName);
      assert.deepEqual(errors.pageErrors, []);
    } finally {
      await browser.close();
    }
  }

  test('WebGPU browser: only the WebGPU build', () => expectOneBuild('webgpu', baseUrl(), 'webgpu', WEBGPU_WASM));

  test('a browser without WebGPU (no navigator.gpu): only the WebGL2 build', () =>
    expectOneBuild('webgl2', baseUrl(), 'webgl2', GL_WASM, (page) =>
      // As in a browser that never had WebGPU: navigator.gpu is undefined.
      page.addInitScript(() => delete Navigator.prototype.gpu),
    ));

  test('no WebGPU adapter, known before the loader runs: the WebGL2 build at once, under ?backend=gl', async () => {
    // index.html's first script asks for the adapter and starts the WebGPU build's download
    // (which the loader then cancels); here the answer (none) comes at once.
    const { browser, page, errors } = await open('webgpu', baseUrl(), (p) =>
      p.addInitScript(() => {
        if (navigator.gpu) navigator.gpu.requestAdapter = () => Promise.resolve(null);
      }),
    );
    try {
      assert.equal(await backendOf(page), 'webgl2');
      const wasm = await wasmFetched(page);
      assert.ok(wasm.some((name) => GL_WASM.test(name)), `fetched ${wasm.join(', ')}`);
      const js = await page.evaluate(() => performance.getEntriesByType('resource').map((r) => r.name).filter((n) => n.endsWith('.js')));
      assert.ok(!js.some((name) => /\/linklab-web-[0-9a-f]+\.js$/.test(name)), `the WebGPU build was not started: ${js.join(', ')}`);
      assert.equal(new URL(page.url()).searchParams.get('backend'), 'gl');
      assert.deepEqual(errors.pageErrors, []);
    } finally {
      await browser.close();
    }
  });

  test('?backend=gl: only the WebGL2 build', () => {
    const url = new URL(baseUrl());
    url.searchParams.set('backend', 'gl');
    return expectOneBuild('webgl2', url.toString(), 'webgl2', GL_WASM);
  });

  /** A design link for the SCARA preset, made by the app itself. */
  async function scaraLink() {
    const { browser, page } = await open('webgpu', baseUrl());
    try {
      await waitForTable(page);
      await page.getByRole('combobox', { name: 'Preset' }).selectOption('scara');
      await openTab(page, 'Files');
      await page.getByRole('button', { name: 'Copy link', exact: true }).click();
      const field = page.locator('input[aria-label="Share link"]');
      await field.waitFor({ state: 'visible', timeout: 10_000 });
      const link = new URL(await field.inputValue()).hash;
      assert.match(link, /^#d=/, 'the app put a design link in the address');
      return link;
    } finally {
      await browser.close();
    }
  }

  /** Opens the SCARA link in Chromium with --disable-gpu (navigator.gpu without an adapter),
   * after `prepare(page)`; checks that the WebGL2 build runs the linked SCARA under
   * ?backend=gl, and returns how many documents the page went through. */
  async function handOver(prepare) {
    const link = await scaraLink();
    const { browser, page, errors } = await open('webgl2', baseUrl() + link, async (p) => {
      await p.addInitScript(() => {
        const n = Number(sessionStorage.getItem('linklab-documents') ?? 0);
        sessionStorage.setItem('linklab-documents', String(n + 1));
      });
      await prepare(p);
    });
    try {
      assert.equal(await backendOf(page), 'webgl2');
      const url = new URL(page.url());
      assert.equal(url.searchParams.get('backend'), 'gl', `now at ${page.url()}`);
      assert.equal(url.hash, link, 'the design link is kept');
      await waitForTable(page);
      const rows = await readTable(page);
      assert.equal(rows.length, 4, 'the SCARA from the link (4 joints), not the default arm');
      assert.deepEqual(errors.pageErrors, []);
      return Number(await page.evaluate(() => sessionStorage.getItem('linklab-documents')));
    } finally {
      await browser.close();
    }
  }

  test('no WebGPU adapter, known before the WebGPU build is ready: the WebGL2 build starts in place, with the linked design', async () => {
    // Hold the WebGPU build's wasm back so the adapter's answer surely comes first.
    const documents = await handOver((page) =>
      page.route(WEBGPU_WASM, async (route) => {
        await new Promise((resolve) => setTimeout(resolve, 1500));
        await route.continue().catch(() => {});
      }),
    );
    assert.equal(documents, 1, 'the page was not reloaded');
  });

  test('no WebGPU adapter, known only after the WebGPU build is ready: the page reopens with ?backend=gl, keeping the linked design', async () => {
    // Delay the adapter's answer (none) until the WebGPU build has surely loaded.
    const documents = await handOver((page) =>
      page.addInitScript(() => {
        const request = navigator.gpu?.requestAdapter.bind(navigator.gpu);
        if (request && !location.search.includes('backend=gl')) {
          navigator.gpu.requestAdapter = (options) =>
            new Promise((resolve) => setTimeout(resolve, 1500)).then(() => request(options));
        }
      }),
    );
    assert.equal(documents, 2, 'one reload, to the WebGL2 build');
  });

  test('plain headless Chromium: navigation → first frame through the switch to WebGL2, median of 5', async (t) => {
    const runs = [];
    for (let i = 0; i < 5; i++) {
      const browser = await launch('plain');
      try {
        const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
        // The loader may reopen the page before any evaluate could run in the first document, so
        // each document records its time origin in sessionStorage (kept across location.replace)
        // and only the first one is kept.
        await page.addInitScript(() => {
          if (sessionStorage.getItem('linklab-first-origin') === null) {
            sessionStorage.setItem('linklab-first-origin', String(performance.timeOrigin));
          }
        });
        await page.goto(baseUrl(), { waitUntil: 'commit', timeout: WAIT_MS });
        await page.waitForFunction(() => performance.getEntriesByName('linklab-first-frame').length > 0, null, { timeout: WAIT_MS });
        const m = await page.evaluate(() => ({
          firstOrigin: Number(sessionStorage.getItem('linklab-first-origin')),
          origin: performance.timeOrigin,
          first: performance.getEntriesByName('linklab-first-frame')[0].startTime,
          backend: document.querySelector('[data-testid=viewport]')?.getAttribute('data-backend'),
        }));
        assert.equal(m.backend, 'webgl2');
        assert.ok(m.firstOrigin > 0 && m.firstOrigin <= m.origin, `first origin ${m.firstOrigin}, this one ${m.origin}`);
        runs.push(m.origin + m.first - m.firstOrigin);
      } finally {
        await browser.close();
      }
    }
    const med = median(runs);
    metric('first_frame_ms_plain_headless', { median: med, runs: runs.map((r) => r.toFixed(1)).join(','), target: 550, met: med <= 550 });
    t.diagnostic(`plain headless: first frame ${runs.map((r) => r.toFixed(0)).join(', ')} ms after the first navigation (median ${med.toFixed(1)} ms; target 550 ms, print-only)`);
    assert.ok(med < 5000, `median time to first frame ${med.toFixed(1)} ms`);
  });

  test('a server that does not say application/wasm still starts the app', async () => {
    const browser = await launch('webgpu');
    try {
      const page = await browser.newPage();
      await page.route(/\.wasm$/, async (route) => {
        const response = await route.fetch();
        await route.fulfill({ response, headers: { ...response.headers(), 'content-type': 'application/octet-stream' } });
      });
      await page.goto(baseUrl(), { waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(page);
    } finally {
      await browser.close();
    }
  });

  test('a wasm that cannot be fetched is said on the page', async () => {
    const browser = await launch('webgpu');
    try {
      const page = await browser.newPage();
      await page.route(/\.wasm$/, (route) => route.fulfill({ status: 404, body: 'gone' }));
      await page.goto(baseUrl(), { waitUntil: 'load', timeout: WAIT_MS });
      const alert = page.getByRole('alert');
      await alert.waitFor({ timeout: WAIT_MS });
      assert.match(await alert.textContent(), /LinkLab could not start: .*404.*Reload/);
    } finally {
      await browser.close();
    }
  });

  test('a browser without WebAssembly SIMD is told so, and fetches no wasm', async () => {
    const { browser, page } = await open('webgpu', baseUrl(), (p) =>
      // As in a browser whose WebAssembly predates SIMD: modules that use it do not validate.
      p.addInitScript(() => {
        const validate = WebAssembly.validate;
        WebAssembly.validate = (bytes) => {
          const b = new Uint8Array(bytes.buffer ?? bytes);
          return !b.some((x, i) => x === 0xfd && i > 8) && validate(bytes);
        };
      }),
    );
    try {
      const alert = page.getByRole('alert');
      await alert.waitFor({ timeout: WAIT_MS });
      assert.equal(
        await alert.textContent(),
        "LinkLab could not start: this browser's WebAssembly has no SIMD. Chrome or Edge 91, Firefox 89, Safari 16.4 or a later version runs it.",
      );
      assert.deepEqual(await wasmFetched(page), []);
    } finally {
      await browser.close();
    }
  });
});
