#!/usr/bin/env python3
"""Trunk post-build hook for the staged site (TRUNK_STAGING_DIR, else argv[1], else dist/).

1. Content-hashes the file names of the WebGL2 build and of the compute worker. Trunk names a
   "worker"-type build after its binary (linklab-web-gl.js, linklab-web-gl_bg.wasm); the hash
   keeps a browser from pairing a cached old file with a new one, as Trunk's own hashed names do
   for the WebGPU build. The loader in index.html is rewritten to the new names.
2. Minifies the JS glue wasm-bindgen wrote for each build (terser, from tests/e2e's npm packages;
   Trunk minifies only the page and the CSS): about 3 KB gzip per build.
3. Adds a Content-Security-Policy. The inline loader script changes with every build (it names
   the hashed files), so the policy allows exactly that script by its SHA-256 and nothing else
   inline. It allows what the app needs and no more: its own scripts and wasm
   ('wasm-unsafe-eval' for WebAssembly compilation), its own styles, fetching its own files,
   and blob: downloads for "Export JSON".
   Before all that, the page's first script gets the WebGPU build's wasm name (see index.html).
4. Writes the service worker's facts into sw.js (see www/sw.js): the build's hash and its files,
   the shell (everything but the app builds) and each app build's JS and wasm.
"""
import base64
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys

staging = os.environ.get("TRUNK_STAGING_DIR") or (sys.argv[1] if len(sys.argv) > 1 else "dist")
path = os.path.join(staging, "index.html")
html = open(path, encoding="utf-8").read()


def fail(message):
    sys.exit(f"postbuild.py: {message}")


# 1. The WebGL2 build's names, and the compute worker's.
for name in ("linklab-web-gl", "linklab-worker"):
    js, wasm = f"{name}.js", f"{name}_bg.wasm"
    if os.path.exists(os.path.join(staging, wasm)):
        digest = hashlib.sha256(open(os.path.join(staging, wasm), "rb").read()).hexdigest()[:16]
        for old, new in ((js, f"{name}-{digest}.js"), (wasm, f"{name}-{digest}_bg.wasm")):
            if f"{old}'" not in html:
                fail(f"index.html does not load {old}")
            os.replace(os.path.join(staging, old), os.path.join(staging, new))
            html = html.replace(f"{old}'", f"{new}'")
    elif f"{wasm}'" in html:
        fail(f"index.html loads {wasm} but the build produced none")
if "{loader}" in html:
    fail("Trunk did not inline www/loader.js (pattern_params in Trunk.toml)")
# index.html's first script starts the WebGPU build's download: its wasm as the loader names it.
webgpu_wasm = re.search(r"const LINKLAB_WEBGPU = \{ js: '[^']*', wasm: '([^']*)' \}", html)
if webgpu_wasm is None or "__LINKLAB_WEBGPU_WASM__" not in html:
    fail("index.html lacks the loader's LINKLAB_WEBGPU or the first script's __LINKLAB_WEBGPU_WASM__")
html = html.replace("__LINKLAB_WEBGPU_WASM__", webgpu_wasm.group(1))

# 2. The JS glue, minified (names it exports and imports are kept: the wasm and the loader use them).
terser = shutil.which("terser")
if terser is None:
    fail("terser is not on PATH (scripts/setup.sh installs it with tests/e2e's npm packages)")
for name in sorted(os.listdir(staging)):
    if name.startswith("linklab-") and name.endswith(".js"):
        js = os.path.join(staging, name)
        subprocess.run([terser, js, "--module", "--compress", "--mangle", "-o", js], check=True)

# 3. The Content-Security-Policy.
scripts = re.findall(r"<script(?: [^>]*)?>(.*?)</script>", html, flags=re.S)
hashes = " ".join(
    "'sha256-%s'" % base64.b64encode(hashlib.sha256(s.encode("utf-8")).digest()).decode("ascii")
    for s in scripts
)
policy = (
    "default-src 'none'; "
    f"script-src 'self' 'wasm-unsafe-eval' {hashes}; "
    "style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; "
    "manifest-src 'self'; worker-src 'self'; "
    "base-uri 'none'; form-action 'none'; object-src 'none'"
)
meta = f'<meta http-equiv="Content-Security-Policy" content="{policy}" />'
html = re.sub(r'<meta http-equiv="Content-Security-Policy"[^>]*>\s*', "", html)
html = html.replace("<meta charset=\"utf-8\" />", "<meta charset=\"utf-8\" />\n  " + meta, 1)
if meta not in html:
    fail("could not place the Content-Security-Policy meta tag in index.html")
open(path, "w", encoding="utf-8").write(html)

# 4. The service worker's facts: every file of the site, the app builds apart.
sw_path = os.path.join(staging, "sw.js")
if not os.path.exists(sw_path):
    fail("the build has no sw.js (index.html copies www/sw.js)")
builds = {"webgpu": [], "gl": []}
shell = ["./"]
digest = hashlib.sha256()
for root, _dirs, files in os.walk(staging):
    for file in sorted(files):
        rel = os.path.relpath(os.path.join(root, file), staging).replace(os.sep, "/")
        if rel == "sw.js":
            continue
        digest.update(rel.encode("utf-8") + b"\0" + open(os.path.join(root, file), "rb").read())
        if re.fullmatch(r"linklab-web-gl-[0-9a-f]{8,16}(\.js|_bg\.wasm)", rel):
            builds["gl"].append(rel)
        elif re.fullmatch(r"linklab-web-[0-9a-f]{8,16}(\.js|_bg\.wasm)", rel):
            builds["webgpu"].append(rel)
        elif rel != "index.html":
            shell.append(rel)
for name, files in builds.items():
    if len(files) != 2:
        fail(f"the {name} build should have one .js and one _bg.wasm, found {files} among {sorted(os.listdir(staging))}")
sw = open(sw_path, encoding="utf-8").read()
facts = json.dumps({"shell": sorted(shell), "builds": {k: sorted(v) for k, v in builds.items()}})
for placeholder, value in (("__LINKLAB_BUILD__", digest.hexdigest()[:16]), ("/* __LINKLAB_FILES__ */ { shell: [], builds: {} }", facts)):
    if placeholder not in sw:
        fail(f"sw.js has no {placeholder} to fill")
    sw = sw.replace(placeholder, value)
open(sw_path, "w", encoding="utf-8").write(sw)
print(f"postbuild.py: build names hashed; policy added ({len(scripts)} inline script(s) allowed by hash); "
      f"sw.js: build {digest.hexdigest()[:16]}, {len(shell)} shell files")
