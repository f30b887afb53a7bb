// The compute worker's script (a module Web Worker). The app posts
// { urls: { js, wasm }, job (JSON: linklab_kin::api::job::Job), files: [Uint8Array] }; this runs
// it with the linklab-worker wasm (loaded once), posting { progress } as it goes and then
// { reply (JSON: JobReply), f64: [Float64Array], f32: [Float32Array] } (the arrays transferred,
// not copied), or { error } when the wasm itself could not load or run.
let worker;

onmessage = async ({ data: { urls, job, files } }) => {
  try {
    worker ??= import(urls.js).then(async (m) => {
      await m.default({ module_or_path: urls.wasm });
      return m;
    });
    const m = await worker;
    const result = m.run(job, files ?? [], (progress) => postMessage({ progress }));
    const transfer = [...result.f64, ...result.f32].map((v) => v.buffer);
    postMessage(result, transfer);
  } catch (e) {
    postMessage({ error: String(e?.message ?? e) });
  }
};
