// The compute worker's script (a module Web Worker). The app posts
// { urls: { js, wasm }, op, args }; this runs `op` of the linklab-worker wasm (loaded once) with
// `args` and a progress callback, posting { progress } as it goes and then { result } (its
// typed arrays transferred, not copied) or { error }.
let worker;

onmessage = async ({ data: { urls, op, args } }) => {
  try {
    worker ??= import(urls.js).then(async (m) => {
      await m.default({ module_or_path: urls.wasm });
      return m;
    });
    const m = await worker;
    const result = m[op](...args, (progress) => postMessage({ progress }));
    const transfer = Object.values(result).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer);
    postMessage({ result }, transfer);
  } catch (e) {
    postMessage({ error: String(e?.message ?? e) });
  }
};
