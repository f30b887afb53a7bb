// LinkLab's service worker: after one visit the app opens with the network gone.
//
// scripts/postbuild.py writes this build's facts over the two placeholders below: BUILD (a hash
// of the page and every file it names) and FILES (the shell and each app build's file URLs).
//
// - The cache is one per build, `linklab-<BUILD>`. Installing caches the shell (the page, its
//   style, icon, manifest, the compute worker) and the app builds the previous cache held; the
//   page asks for the build it runs (a `keep` message) after its first start. Activating deletes
//   the other builds' caches.
// - Content-hashed files (…-<hex>.js, _bg.wasm, .css) never change: cache first, and what the
//   network gives is kept. Everything else (the page, worker.js, the icons) comes from the
//   network first and from this build's cache only when the network fails, and is never
//   overwritten: a page from a newer deployment is not mixed into this build's cache, so an
//   offline start always pairs a page with the JS and wasm it names.
// - No skipWaiting: a new build's worker takes over once no tab runs the old build.

const BUILD = '__LINKLAB_BUILD__';
const FILES = /* __LINKLAB_FILES__ */ { shell: [], builds: {} };
const CACHE = `linklab-${BUILD}`;
// Trunk's and postbuild.py's content hashes: 8 to 16 hex digits before the extension.
const HASHED = /-[0-9a-f]{8,16}(?=(_bg\.wasm|\.js|\.css)$)/;

const absolute = (path) => new URL(path, self.registration.scope).href;
const SHELL = FILES.shell.map(absolute);
const BUILDS = Object.fromEntries(Object.entries(FILES.builds).map(([name, files]) => [name, files.map(absolute)]));
const PAGE = absolute('./');

/** The app builds (names in FILES.builds) whose files an earlier cache held: a user's browser
 * keeps using the build it used, so the new one is fetched ahead for offline use. */
async function buildsUsedBefore() {
  const used = new Set();
  for (const key of await caches.keys()) {
    if (!key.startsWith('linklab-') || key === CACHE) continue;
    const urls = (await (await caches.open(key)).keys()).map((r) => r.url.replace(HASHED, ''));
    for (const [name, files] of Object.entries(BUILDS)) {
      if (files.some((f) => urls.includes(f.replace(HASHED, '')))) used.add(name);
    }
  }
  return [...used];
}

self.addEventListener('install', (event) => {
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      const files = [...SHELL, ...(await buildsUsedBefore()).flatMap((name) => BUILDS[name])];
      await cache.addAll(files);
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const key of await caches.keys()) {
        if (key.startsWith('linklab-') && key !== CACHE) await caches.delete(key);
      }
      await self.clients.claim();
    })(),
  );
});

// { keep: 'webgpu' | 'gl' } from the page: cache that build's files; replies { ok, error }.
self.addEventListener('message', (event) => {
  const port = event.ports[0];
  const files = BUILDS[event.data?.keep];
  const done = files
    ? caches.open(CACHE).then((cache) => cache.addAll(files))
    : Promise.reject(new Error(`no app build named ${event.data?.keep}`));
  event.waitUntil(
    done.then(
      () => port?.postMessage({ ok: true }),
      (error) => port?.postMessage({ ok: false, error: String(error?.message ?? error) }),
    ),
  );
});

async function cacheFirst(request) {
  const cache = await caches.open(CACHE);
  const hit = await cache.match(request);
  if (hit) return hit;
  const response = await fetch(request);
  if (response.ok) await cache.put(request, response.clone());
  return response;
}

async function networkFirst(request, fallbackUrl) {
  try {
    return await fetch(request);
  } catch (error) {
    const hit = await (await caches.open(CACHE)).match(fallbackUrl ?? request, { ignoreSearch: true });
    if (hit) return hit;
    throw error;
  }
}

self.addEventListener('fetch', (event) => {
  const { request } = event;
  const url = new URL(request.url);
  if (request.method !== 'GET' || url.origin !== self.location.origin) return;
  if (request.mode === 'navigate') event.respondWith(networkFirst(request, PAGE));
  else if (HASHED.test(url.pathname)) event.respondWith(cacheFirst(request));
  else event.respondWith(networkFirst(request));
});
