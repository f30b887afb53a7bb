// End-to-end: offline and installable. After one visit (the service worker has cached the app),
// the server is stopped and a reload still opens the app with the user's last design, in both
// builds; a new deployment is taken up cleanly (its own cache, the old one gone, still offline);
// the manifest makes the app installable.
//
// Each story serves its own copy of dist/ (the update story edits it) on a port of its own.

import { describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { cpSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { serve } from './serve.mjs';
import { modeConfig, watchErrors } from './browser.mjs';
import { WAIT_MS, AUTOSAVE_WAIT_MS, openBrowser, waitForTable, readTable, waitFramesAbove, metric, story } from './helpers.mjs';

const DIST = process.env.LINKLAB_DIST || 'dist';

/** A copy of dist/ served on `port` (0: any); returns { dir, url, stop(), start() }. */
async function servedCopy(port = 0) {
  const dir = mkdtempSync(join(tmpdir(), 'linklab-offline-'));
  cpSync(DIST, dir, { recursive: true });
  let running = await serve({ dir, port, quiet: true });
  const chosen = new URL(running.url).port;
  return {
    dir,
    url: running.url,
    async stop() {
      running.server.closeAllConnections();
      await new Promise((ok) => running.server.close(ok));
    },
    async start() {
      running = await serve({ dir, port: Number(chosen), quiet: true });
    },
  };
}

/** Waits until the loader says the service worker has cached the app (data-offline). */
async function waitOfflineReady(page) {
  await page.waitForFunction(() => document.documentElement.dataset.offline, null, { timeout: WAIT_MS });
  const state = await page.evaluate(() => document.documentElement.dataset.offline);
  assert.equal(state, 'ready', `the app did not become ready for offline use (data-offline=${state})`);
}

/** Evaluates `fn(arg)` (async allowed) in the page until it returns a truthy value. */
async function until(page, fn, arg, what) {
  const deadline = Date.now() + WAIT_MS;
  for (;;) {
    const value = await page.evaluate(fn, arg);
    if (value) return value;
    if (Date.now() > deadline) throw new Error(`timed out waiting until ${what}`);
    await page.waitForTimeout(200);
  }
}

/** The link names the table shows. */
async function linkNames(page) {
  return (await readTable(page)).map((row) => row.name);
}

/** The service worker caches of the page's origin: { name: [path, …] }. */
async function cacheContents(page) {
  return page.evaluate(async () => {
    const out = {};
    for (const name of await caches.keys()) {
      out[name] = (await (await caches.open(name)).keys()).map((r) => new URL(r.url).pathname).sort();
    }
    return out;
  });
}

for (const mode of ['webgpu', 'webgl2']) {
  describe(`offline (${mode})`, { timeout: 10 * WAIT_MS }, () => {
    let site;
    let browser;
    let context;
    let page;
    let errors;
    let ur5Names;
    const appUrl = () => site.url + modeConfig(mode).query;

    before(async () => {
      site = await servedCopy();
      ({ browser, context } = await openBrowser(mode));
      page = await context.newPage();
      errors = watchErrors(page);
    });
    after(async () => {
      await browser?.close();
      await site?.stop().catch(() => {});
      if (site) rmSync(site.dir, { recursive: true, force: true });
    });

    const step = story(`offline (${mode}): after one visit the app opens with the server gone`);

    step('first visit: the design is changed and the app is cached for offline use', async () => {
      await page.goto(appUrl(), { waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(page);
      await page.getByRole('combobox', { name: 'Preset' }).selectOption('ur5');
      await page.waitForFunction(() => document.querySelectorAll('table[aria-label="Links"] tbody tr').length === 6, null, { timeout: WAIT_MS });
      ur5Names = await linkNames(page);
      await page.waitForTimeout(AUTOSAVE_WAIT_MS);
      const t0 = Date.now();
      await waitOfflineReady(page);
      metric('offline_ready', { mode, ms_after_edit: Date.now() - t0 });
      const caches = await cacheContents(page);
      const names = Object.keys(caches);
      assert.equal(names.length, 1, `one cache for the build, got ${names.join(', ')}`);
      const files = caches[names[0]];
      const build = mode === 'webgpu' ? /^\/linklab-web-[0-9a-f]{8,16}(\.js|_bg\.wasm)$/ : /^\/linklab-web-gl-[0-9a-f]{8,16}(\.js|_bg\.wasm)$/;
      assert.equal(files.filter((f) => build.test(f)).length, 2, `the ${mode} build's JS and wasm are cached: ${files.join(' ')}`);
      for (const f of ['/', '/worker.js', '/manifest.webmanifest', '/favicon.svg']) assert.ok(files.includes(f), `${f} is cached`);
      assert.ok(files.some((f) => /^\/linklab-worker-[0-9a-f]{8,16}_bg\.wasm$/.test(f)), 'the compute worker is cached');
    });

    step('the server is stopped: a reload opens the app, its last design and a drawn view', async () => {
      await site.stop();
      const probe = await page.evaluate((u) => fetch(u + 'no-such-file', { cache: 'no-store' }).then(() => 'reached', () => 'unreachable'), site.url);
      assert.equal(probe, 'unreachable', 'the server is really gone');
      const t0 = Date.now();
      await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(page);
      await waitFramesAbove(page, 0);
      metric('offline_reload', { mode, ms_to_table_and_frame: Date.now() - t0 });
      assert.deepEqual(await linkNames(page), ur5Names, 'the last design (the UR5) is open');
      // The compute worker's files are there too (the app loads them on first use).
      const worker = await page.evaluate(async () => (await fetch(window.LINKLAB_WORKER.wasm)).ok);
      assert.ok(worker, 'the compute worker loads offline');
      assert.deepEqual(errors.pageErrors, []);
    });

    step('a new tab opens offline too', async () => {
      const tab = await context.newPage();
      const tabErrors = watchErrors(tab);
      await tab.goto(appUrl(), { waitUntil: 'load', timeout: WAIT_MS });
      await waitForTable(tab);
      await waitFramesAbove(tab, 0);
      assert.deepEqual(await linkNames(tab), ur5Names);
      assert.deepEqual(tabErrors.pageErrors, []);
      await tab.close();
    });

    if (mode === 'webgpu') {
      step('installable: the manifest parses and Chromium finds no installability error', async () => {
        await site.start();
        await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
        await waitForTable(page);
        const cdp = await context.newCDPSession(page);
        const manifest = await cdp.send('Page.getAppManifest');
        assert.deepEqual(manifest.errors, [], `manifest errors: ${JSON.stringify(manifest.errors)}`);
        const parsed = JSON.parse(manifest.data);
        assert.equal(parsed.short_name, 'LinkLab');
        // Playwright's contexts are incognito ones, where Chromium installs nothing: every other
        // reason (manifest fields, icons, service worker, start URL) must be absent.
        const { installabilityErrors } = await cdp.send('Page.getInstallabilityErrors');
        const reasons = installabilityErrors.map((e) => e.errorId).filter((id) => id !== 'in-incognito');
        assert.deepEqual(reasons, [], `installability errors: ${JSON.stringify(installabilityErrors)}`);
        for (const icon of parsed.icons) {
          const res = await page.evaluate(async (src) => {
            const r = await fetch(src);
            const b = await createImageBitmap(await r.blob());
            return { type: r.headers.get('content-type'), size: `${b.width}x${b.height}` };
          }, new URL(icon.src, manifest.url).href);
          assert.equal(res.type, 'image/png');
          assert.equal(res.size, icon.sizes, `${icon.src} is ${icon.sizes}`);
        }
        await cdp.detach();
      });

      step('a new deployment: the new page online, then its own cache only, and offline again', async () => {
        // "Deploy" a new build: a changed page and service worker (the same app files).
        const swPath = join(site.dir, 'sw.js');
        const sw = readFileSync(swPath, 'utf8');
        const oldBuild = sw.match(/const BUILD = '([0-9a-f]{16})'/)[1];
        const newBuild = oldBuild.split('').reverse().join('');
        writeFileSync(swPath, sw.replace(`const BUILD = '${oldBuild}'`, `const BUILD = '${newBuild}'`));
        const indexPath = join(site.dir, 'index.html');
        writeFileSync(indexPath, readFileSync(indexPath, 'utf8').replace('<title>', '<meta name="linklab-deployment" content="2" />\n  <title>'));
        // Online, a reload gets the new page at once (the page comes from the network first).
        await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
        await waitForTable(page);
        assert.equal(await page.locator('meta[name=linklab-deployment]').count(), 1, 'the reload shows the new deployment');
        // The new worker installs (the browser checks for one on navigation; the test asks at
        // once rather than wait for that), and takes over once no tab runs the old build.
        await page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).update());
        await until(page, async () => Boolean((await navigator.serviceWorker.getRegistration())?.waiting), null, 'the new worker waits');
        assert.equal(await page.locator('meta[name=linklab-deployment]').count(), 1, 'the open tab keeps its page');
        await page.close();
        page = await context.newPage();
        errors = watchErrors(page);
        await page.goto(appUrl(), { waitUntil: 'load', timeout: WAIT_MS });
        await waitForTable(page);
        await until(page, async (id) => {
          const keys = await caches.keys();
          return keys.length === 1 && keys[0] === `linklab-${id}`;
        }, newBuild, 'only the new cache is left');
        const cachedPage = await page.evaluate(async () => (await (await caches.match('/')).text()).includes('linklab-deployment'));
        assert.ok(cachedPage, 'the new cache holds the new page');
        const files = Object.values(await cacheContents(page))[0];
        assert.equal(files.filter((f) => /^\/linklab-web-[0-9a-f]{8,16}(\.js|_bg\.wasm)$/.test(f)).length, 2, 'the new cache holds the build this browser uses');
        await site.stop();
        await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
        await waitForTable(page);
        await waitFramesAbove(page, 0);
        assert.equal(await page.locator('meta[name=linklab-deployment]').count(), 1, 'offline, the new deployment opens');
        assert.deepEqual(await linkNames(page), ur5Names);
        assert.deepEqual(errors.pageErrors, []);
      });
    }
  });
}
