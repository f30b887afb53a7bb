// The page's loader (Trunk inlines it; see Trunk.toml `pattern_script`). It picks one of two
// builds of the same app: the lean WebGPU-only build where the browser has WebGPU, else the
// build that adds wgpu's WebGL2 backend (also when the page is opened with ?backend=gl).
// Where navigator.gpu gives no adapter, it switches to the WebGL2 build, in place when it learns
// this before the WebGPU build has started, else by reopening the page with ?backend=gl.
// index.html's first script has already asked for the adapter and started the WebGPU build's
// download (LINKLAB_EARLY), and checked for WebAssembly SIMD (LINKLAB_SIMD).
// Once the app runs, the service worker (LINKLAB_SW, www/sw.js) is asked to keep it for offline use.
// LINKLAB_WEBGPU and LINKLAB_GL ({ js, wasm } URLs) are defined just before this text.

/** Milliseconds after start-up before the service worker is registered: its downloads wait
 * until the first frame and the panels are built. */
const OFFLINE_AFTER_MS = 3000;

/** Compiles the wasm at `url` while it downloads (`response`, if its download has started);
 * from the whole file when the server does not say application/wasm (which streaming
 * compilation requires). `signal` stops the download. */
function compile(url, signal, response = fetch(url, { signal })) {
  return WebAssembly.compileStreaming(response).catch(async (error) => {
    if (signal?.aborted) throw error;
    const response = await fetch(url, { signal });
    if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
    return WebAssembly.compile(await response.arrayBuffer());
  });
}

/** Runs `build` from its compiled wasm and its JS glue (both started now unless given), then
 * has it kept for offline use. */
async function start(build, compiled = compile(build.wasm), bindings = import(build.js)) {
  const { default: init } = await bindings;
  await init({ module_or_path: compiled });
  setTimeout(() => keepOffline(build === LINKLAB_GL ? 'gl' : 'webgpu'), OFFLINE_AFTER_MS);
}

/** Registers the service worker and has it cache the app build `name` ('webgpu' or 'gl').
 * The page's `data-offline` says how it went: `ready` once the app can open offline, else
 * `unavailable` (no service worker here, e.g. a private window) with a console warning. */
async function keepOffline(name) {
  const root = document.documentElement;
  try {
    if (!('serviceWorker' in navigator)) throw new Error('this browser has no service workers');
    await navigator.serviceWorker.register(LINKLAB_SW);
    const { active } = await navigator.serviceWorker.ready;
    const reply = new MessageChannel();
    const answered = new Promise((resolve) => { reply.port1.onmessage = (event) => resolve(event.data); });
    active.postMessage({ keep: name }, [reply.port2]);
    const { ok, error } = await answered;
    if (!ok) throw new Error(error);
    root.dataset.offline = 'ready';
  } catch (error) {
    root.dataset.offline = 'unavailable';
    console.warn(`LinkLab will not open offline: ${error?.message ?? error}`);
  }
}

/** This page's address with ?backend=gl added (the fragment, a shared design, is kept). */
function webgl2Url() {
  const url = new URL(location.href);
  url.searchParams.set('backend', 'gl');
  return url;
}

/** Says on the page, not only in the console, that the app could not start, why, and what to
 * do (`advice`). */
function showFailure(error, advice = 'Reload the page to try again.') {
  const message = document.createElement('p');
  message.setAttribute('role', 'alert');
  message.className = 'error';
  message.textContent = `LinkLab could not start: ${error?.message ?? error}. ${advice}`;
  document.body.prepend(message);
}

/** Makes `adapter` (a promise of the GPUAdapter index.html's first script asked for, with the
 * options the app asks with) the answer to the app's first navigator.gpu.requestAdapter():
 * a second request waits on the GPU process again (30 to 280 ms with SwiftShader). Later
 * requests (after a lost device) ask anew. */
function handOverAdapter(adapter) {
  const request = navigator.gpu.requestAdapter;
  let first = adapter;
  navigator.gpu.requestAdapter = function (options) {
    const answer = first && !options?.forceFallbackAdapter && !options?.featureLevel ? first : request.call(this, options);
    first = null;
    return answer;
  };
}

/** Starts the build this browser runs (see the top of this file). */
async function run() {
  if (new URLSearchParams(location.search).get('backend') === 'gl' || !navigator.gpu) {
    await start(LINKLAB_GL);
  } else {
    // A browser can have navigator.gpu and still no adapter (a blocklisted GPU, headless
    // Chromium). index.html's first script has asked and started the WebGPU build's download
    // (LINKLAB_EARLY). Where the answer is in, take it; else wait for it while the build
    // downloads. (The app's own request later finds the adapter ready.)
    const early = window.LINKLAB_EARLY;
    // Nothing has started yet: stop the download and run the WebGL2 build in this document,
    // with ?backend=gl in the address so a reload keeps it.
    const webgl2InPlace = () => {
      early.abort.abort();
      history.replaceState(history.state, '', webgl2Url());
      return start(LINKLAB_GL);
    };
    if (early.hasAdapter === false) {
      await webgl2InPlace();
      return;
    }
    const hasAdapter = early.adapter;
    const compiled = compile(LINKLAB_WEBGPU.wasm, early.abort.signal, early.wasm);
    const bindings = import(LINKLAB_WEBGPU.js);
    const ready = Promise.all([compiled, bindings]).then(() => true, () => true);
    const noAdapterFirst = await Promise.race([hasAdapter.then((has) => !has), ready.then(() => false)]);
    if (noAdapterFirst) {
      compiled.catch(() => {});
      await webgl2InPlace();
    } else {
      hasAdapter.then((has) => has || location.replace(webgl2Url()));
      handOverAdapter(early.gpuAdapter);
      await start(LINKLAB_WEBGPU, compiled, bindings);
    }
  }
}

// index.html's first script has checked for WebAssembly SIMD, which both builds need (a
// browser without it would refuse them with a bare CompileError).
if (window.LINKLAB_SIMD) {
  await run().catch((error) => showFailure(error));
} else {
  showFailure(
    "this browser's WebAssembly has no SIMD",
    'Chrome or Edge 91, Firefox 89, Safari 16.4 or a later version runs it.',
  );
}
