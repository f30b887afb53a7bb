#!/usr/bin/env python3
"""Trunk post-build hook: adds a Content-Security-Policy to the built index.html.

Trunk loads the app with an inline module script whose text changes with every build (it names
the hashed .js/.wasm files), so the policy allows exactly that script by its SHA-256 and nothing
else inline. The policy allows what the app needs and no more: its own scripts and wasm
('wasm-unsafe-eval' for WebAssembly compilation), its own styles, fetching its own files, and
blob: downloads for "Export JSON".
"""
import base64
import hashlib
import os
import re
import sys

staging = os.environ.get("TRUNK_STAGING_DIR") or (sys.argv[1] if len(sys.argv) > 1 else "dist")
path = os.path.join(staging, "index.html")
html = open(path, encoding="utf-8").read()
scripts = re.findall(r"<script(?: [^>]*)?>(.*?)</script>", html, flags=re.S)
hashes = " ".join(
    "'sha256-%s'" % base64.b64encode(hashlib.sha256(s.encode("utf-8")).digest()).decode("ascii")
    for s in scripts
)
policy = (
    "default-src 'none'; "
    f"script-src 'self' 'wasm-unsafe-eval' {hashes}; "
    "style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; object-src 'none'"
)
meta = f'<meta http-equiv="Content-Security-Policy" content="{policy}" />'
html = re.sub(r'<meta http-equiv="Content-Security-Policy"[^>]*>\s*', "", html)
html = html.replace("<meta charset=\"utf-8\" />", "<meta charset=\"utf-8\" />\n  " + meta, 1)
if meta not in html:
    sys.exit("csp.py: could not place the Content-Security-Policy meta tag in index.html")
open(path, "w", encoding="utf-8").write(html)
print(f"csp.py: policy added ({len(scripts)} inline script(s) allowed by hash)")
