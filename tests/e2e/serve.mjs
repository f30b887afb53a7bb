#!/usr/bin/env node
// Tiny dependency-free static file server for the built site (dist/).
//
//   node tests/e2e/serve.mjs [--dir dist] [--port 8080] [--host 127.0.0.1]
//
// --port 0 picks a free port. Once listening it prints one line
//   LISTENING http://127.0.0.1:PORT/
// on stdout (scripts/test.sh waits for it). It binds to loopback only, sends
// `application/wasm` for .wasm files (needed for WebAssembly.instantiateStreaming)
// and `Cache-Control: no-store` so a rebuilt site is never served stale.
// It can also be imported: `const { server, url } = await serve({ dir, port })`.

import { createServer } from 'node:http';
import { createReadStream } from 'node:fs';
import { stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

export const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.webmanifest': 'application/manifest+json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.gif': 'image/gif',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
  '.webp': 'image/webp',
  '.txt': 'text/plain; charset=utf-8',
  '.urdf': 'application/xml; charset=utf-8',
  '.xml': 'application/xml; charset=utf-8',
  '.woff2': 'font/woff2',
};

const LOOPBACK = new Set(['127.0.0.1', '::1', 'localhost']);

async function resolveFile(root, urlPath) {
  let rel;
  try {
    rel = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  if (rel.includes('\0')) return null;
  const full = normalize(join(root, rel));
  if (full !== root && !full.startsWith(root + sep)) return null; // path traversal
  try {
    const st = await stat(full);
    if (st.isDirectory()) {
      const index = join(full, 'index.html');
      const ist = await stat(index);
      return ist.isFile() ? { path: index, size: ist.size } : null;
    }
    return st.isFile() ? { path: full, size: st.size } : null;
  } catch {
    return null;
  }
}

export async function serve({ dir = 'dist', port = 8080, host = '127.0.0.1', quiet = false } = {}) {
  if (!LOOPBACK.has(host)) throw new Error(`refusing to serve on ${host}: loopback only`);
  const root = resolve(dir);
  const rootStat = await stat(root).catch(() => null);
  if (!rootStat || !rootStat.isDirectory()) throw new Error(`no such directory: ${root}`);

  const server = createServer(async (req, res) => {
    const send = (code, body) => {
      res.writeHead(code, { 'Content-Type': 'text/plain; charset=utf-8', 'Cache-Control': 'no-store' });
      res.end(req.method === 'HEAD' ? undefined : body);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed\n');
    const urlPath = new URL(req.url ?? '/', 'http://localhost').pathname;
    let file = await resolveFile(root, urlPath);
    // Single-page app: an extension-less path that is not a file gets index.html.
    if (!file && extname(urlPath) === '') file = await resolveFile(root, '/index.html');
    if (!file && urlPath === '/favicon.ico') {
      // No icon in the site: answer 204 so the browser logs no 404 console error.
      res.writeHead(204, { 'Cache-Control': 'no-store' });
      return res.end();
    }
    if (!file) {
      if (!quiet) console.error(`404 ${req.method} ${urlPath}`);
      return send(404, 'not found\n');
    }
    res.writeHead(200, {
      'Content-Type': MIME[extname(file.path).toLowerCase()] ?? 'application/octet-stream',
      'Content-Length': file.size,
      'Cache-Control': 'no-store',
      'X-Content-Type-Options': 'nosniff',
    });
    if (req.method === 'HEAD') return res.end();
    const stream = createReadStream(file.path);
    stream.on('error', () => res.destroy());
    stream.pipe(res);
  });

  await new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, ok);
  });
  const addr = server.address();
  const shownHost = addr.family === 'IPv6' ? `[${addr.address}]` : addr.address;
  return { server, url: `http://${shownHost}:${addr.port}/` };
}

function parseArgs(argv) {
  const opts = {};
  for (let i = 0; i < argv.length; i++) {
    const [flag, inline] = argv[i].split('=', 2);
    const value = () => (inline !== undefined ? inline : argv[++i]);
    switch (flag) {
      case '--dir': opts.dir = value(); break;
      case '--port': opts.port = Number(value()); break;
      case '--host': opts.host = value(); break;
      case '--quiet': opts.quiet = true; break;
      case '-h':
      case '--help':
        console.log('usage: node serve.mjs [--dir dist] [--port 8080] [--host 127.0.0.1] [--quiet]');
        process.exit(0);
        break;
      default:
        console.error(`serve.mjs: unknown argument ${argv[i]}`);
        process.exit(2);
    }
  }
  if (opts.port !== undefined && !(Number.isInteger(opts.port) && opts.port >= 0 && opts.port < 65536)) {
    console.error('serve.mjs: --port must be an integer 0..65535');
    process.exit(2);
  }
  return opts;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const opts = parseArgs(process.argv.slice(2));
  try {
    const { server, url } = await serve(opts);
    console.log(`LISTENING ${url}`);
    const stop = () => {
      server.close(() => process.exit(0));
      server.closeAllConnections();
      setTimeout(() => process.exit(0), 2000).unref();
    };
    process.on('SIGINT', stop);
    process.on('SIGTERM', stop);
  } catch (err) {
    console.error(`serve.mjs: ${err.message}`);
    process.exit(1);
  }
}
