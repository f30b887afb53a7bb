// Launch Debian's headless Chromium through playwright-core, in a way that works
// as root on a machine with no outside network and no GPU.
//
//   import { launch, MODES, appUrl } from './browser.mjs';
//   const browser = await launch('webgpu');            // or 'webgl2'
//   const page = await browser.newPage();
//   await page.goto(appUrl('webgl2'));                 // adds ?backend=gl for webgl2
//
// Modes:
//   webgpu  WebGPU on SwiftShader (Vulkan). Must NOT have --disable-gpu: with it the
//           adapter exists but the canvas stays blank.
//   webgl2  --disable-gpu, and the page is opened with ?backend=gl so the app takes
//           wgpu's WebGL2 path.
//   plain   no GPU flags: navigator.gpu without an adapter, so the loader switches to the
//           WebGL2 build (under ?backend=gl).
//
// Playwright itself creates (and removes) a fresh temporary --user-data-dir for every
// `chromium.launch()` and refuses one in `args`, so none is passed here. It also adds
// --no-sandbox (needed as root), --headless and --enable-unsafe-swiftshader.

import { chromium } from 'playwright-core';
import { existsSync } from 'node:fs';

export const CHROMIUM = process.env.LINKLAB_CHROMIUM || '/usr/bin/chromium';

// Root-safe base flags (see /work/shared/TOOLCHAIN.md): without the background
// networking ones Chromium keeps trying to reach Google, which this network refuses.
export const BASE_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-dev-shm-usage',
];

// Playwright passes its own --enable-features=...; Chromium keeps only the last
// occurrence of a switch, so ours repeats Playwright's features next to Vulkan.
const PLAYWRIGHT_FEATURES = ['CDPScreenshotNewSurface', 'SkipListAccountsWithoutGaiaCookies'];

export const MODES = {
  webgpu: {
    backend: 'webgpu',
    query: '',
    args: [
      '--enable-unsafe-webgpu',
      `--enable-features=${['Vulkan', ...PLAYWRIGHT_FEATURES].join(',')}`,
      '--use-vulkan=swiftshader',
      '--use-angle=swiftshader',
    ],
  },
  webgl2: {
    backend: 'webgl2',
    query: '?backend=gl',
    args: ['--disable-gpu'],
  },
  // The root-safe flags only: Chromium then has navigator.gpu but no adapter, and the page
  // hands over to the WebGL2 build by itself.
  plain: {
    backend: 'webgl2',
    query: '',
    args: [],
  },
};

export function modeConfig(mode) {
  const cfg = MODES[mode];
  if (!cfg) throw new Error(`unknown browser mode ${mode}; expected one of ${Object.keys(MODES).join(', ')}`);
  return cfg;
}

/** Chromium command-line flags for a mode (without the ones Playwright adds itself). */
export function argsFor(mode) {
  return [...BASE_ARGS, ...modeConfig(mode).args];
}

/** Launch headless Chromium for `mode` ('webgpu' | 'webgl2'). */
export async function launch(mode, options = {}) {
  if (!existsSync(CHROMIUM)) {
    throw new Error(`${CHROMIUM} not found: run scripts/setup.sh (apt-get install chromium)`);
  }
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: [...argsFor(mode), ...(options.extraArgs ?? [])],
    timeout: options.timeout ?? 60_000,
  });
  return failingOnPageErrors(browser);
}

/**
 * Makes `browser.close()` throw when an uncaught error (a JS exception, a wasm trap, a panic)
 * reached any of its pages, so that every spec fails on a page error, whether it asserts on
 * them or not.
 */
function failingOnPageErrors(browser) {
  const errors = [];
  const watched = new WeakSet();
  const watch = (page) => {
    if (watched.has(page)) return;
    watched.add(page);
    page.on('pageerror', (err) => errors.push(`${page.url()}: ${String(err?.stack || err)}`));
  };
  const newContext = browser.newContext.bind(browser);
  browser.newContext = async (...args) => {
    const context = await newContext(...args);
    context.on('page', watch);
    return context;
  };
  const newPage = browser.newPage.bind(browser);
  browser.newPage = async (...args) => {
    const page = await newPage(...args);
    watch(page);
    return page;
  };
  const close = browser.close.bind(browser);
  browser.close = async (...args) => {
    await close(...args);
    if (errors.length > 0) {
      throw new Error(`uncaught errors reached the page:\n${errors.join('\n')}`);
    }
  };
  return browser;
}

/** Base URL of the served site (scripts/test.sh sets LINKLAB_URL). */
export function baseUrl() {
  return process.env.LINKLAB_URL || 'http://127.0.0.1:8080/';
}

/** The app URL for a mode: adds ?backend=gl for webgl2. `extra` is more query, e.g. 'robot=puma'. */
export function appUrl(mode, extra = '') {
  const url = new URL(baseUrl());
  const q = modeConfig(mode).query;
  if (q) for (const [k, v] of new URLSearchParams(q)) url.searchParams.set(k, v);
  if (extra) for (const [k, v] of new URLSearchParams(extra)) url.searchParams.set(k, v);
  return url.toString();
}

/**
 * Record console errors and uncaught page errors of a page.
 * Returns { consoleErrors, pageErrors } arrays that fill as the page runs.
 */
export function watchErrors(page) {
  const consoleErrors = [];
  const pageErrors = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') consoleErrors.push(msg.text());
  });
  page.on('pageerror', (err) => pageErrors.push(String(err?.stack || err)));
  return { consoleErrors, pageErrors };
}
