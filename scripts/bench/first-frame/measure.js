// The first frame of a page in a fresh headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core, which the caller puts on NODE_PATH): the first requestAnimationFrame callback
// after the page's first draw call (a WebGL draw* or GPUQueue.submit), i.e. the moment the drawn
// frame can reach the screen; a long task after the draw delays it. Counted from the start of
// the first navigation, also where the page reopens itself (LinkLab's loader switching to its
// WebGL2 build does where it learns too late that there is no WebGPU adapter).
// Prints one JSON line: {name, ms, drawAt, documents, backend, error}.
//
//   node measure.js NAME URL [webgpu]
//
// Without `webgpu`, Chromium runs with --disable-gpu (WebGL2 on SwiftShader; navigator.gpu has
// no adapter); with it, WebGPU on SwiftShader's Vulkan, as tests/e2e/browser.mjs sets it up.
// Every run is a new browser with a new, empty --user-data-dir, removed afterwards.
'use strict';
const { chromium } = require('playwright-core');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');

const [name, url, mode] = process.argv.slice(2);
if (!name || !url || (mode !== undefined && mode !== 'webgpu')) {
  console.error('usage: node measure.js NAME URL [webgpu]');
  process.exit(2);
}
const CHROMIUM = process.env.LINKLAB_CHROMIUM || '/usr/bin/chromium';
const BASE = ['--headless', '--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync'];
// Playwright passes its own --enable-features; Chromium keeps only the last one, so this one
// repeats Playwright's next to Vulkan (as tests/e2e/browser.mjs does).
const WEBGPU = ['--enable-unsafe-webgpu', '--enable-features=Vulkan,CDPScreenshotNewSurface,SkipListAccountsWithoutGaiaCookies',
  '--use-vulkan=swiftshader', '--use-angle=swiftshader'];
const WAIT_MS = 60_000;

// Runs in every document before its own scripts.
const PROBE = `(() => {
  const w = window;
  if (!location.protocol.startsWith('http')) return;
  const m = w.__ff = { origin: performance.timeOrigin };
  try {
    if (sessionStorage.getItem('__ff_first_origin') === null) sessionStorage.setItem('__ff_first_origin', String(performance.timeOrigin));
    sessionStorage.setItem('__ff_documents', String(Number(sessionStorage.getItem('__ff_documents') || 0) + 1));
  } catch (e) {}
  function mark() {
    if (m.draw !== undefined) return;
    m.draw = performance.now();
    requestAnimationFrame(() => { m.frame = performance.now(); });
  }
  for (const C of [w.WebGLRenderingContext, w.WebGL2RenderingContext]) {
    if (!C) continue;
    for (const f of ['drawElements', 'drawArrays', 'drawElementsInstanced', 'drawArraysInstanced', 'drawRangeElements']) {
      const o = C.prototype[f];
      if (o) C.prototype[f] = function (...a) { mark(); return o.apply(this, a); };
    }
  }
  if (w.GPUQueue) {
    const o = GPUQueue.prototype.submit;
    GPUQueue.prototype.submit = function (...a) { mark(); return o.apply(this, a); };
  }
})();`;

function read() {
  const m = window.__ff;
  if (!m || m.frame === undefined) return null;
  return {
    origin: m.origin,
    frame: m.frame,
    draw: m.draw,
    firstOrigin: Number(sessionStorage.getItem('__ff_first_origin')),
    documents: Number(sessionStorage.getItem('__ff_documents')),
    backend: document.querySelector('[data-testid=viewport]')?.getAttribute('data-backend') ?? null,
  };
}

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'linklab-first-frame-'));
  let ctx;
  let out = { name };
  try {
    ctx = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM,
      headless: true,
      args: mode === 'webgpu' ? BASE.concat(WEBGPU) : BASE.concat(['--disable-gpu']),
      viewport: { width: 1280, height: 720 },
      // Only so that the probe may run in pages with a Content-Security-Policy; the pages are unchanged.
      bypassCSP: true,
      timeout: WAIT_MS,
    });
    await ctx.addInitScript(PROBE);
    const page = await ctx.newPage();
    await new Promise((r) => setTimeout(r, 500)); // let the new browser settle
    await page.goto(url, { waitUntil: 'commit', timeout: WAIT_MS });
    const deadline = Date.now() + WAIT_MS;
    let m = null;
    while (!m) {
      if (Date.now() > deadline) throw new Error(`no frame in ${WAIT_MS} ms`);
      try {
        m = await page.evaluate(read);
      } catch (e) {
        // the page is reopening itself: read the next document
        if (!/context was destroyed|navigat/i.test(String(e))) throw e;
      }
      if (!m) await new Promise((r) => setTimeout(r, 20));
    }
    const shift = m.firstOrigin > 0 ? m.origin - m.firstOrigin : 0;
    out = { name, ms: m.frame + shift, drawAt: m.draw + shift, documents: m.documents, backend: m.backend };
  } catch (e) {
    out.error = String(e).split('\n')[0];
  } finally {
    if (ctx) await ctx.close().catch(() => {});
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(JSON.stringify(out));
})();
