// One API, three front ends (issue 27): the same requests, good and bad, for every operation of
// linklab_kin::api, sent to the command line (`linklab OP`, JSON lines; plan, program,
// simulate, convert and the exports as their subcommands write them), to the JavaScript module
// in Chromium (`robot.request(op, …)`, camelCase) and to the app's compute worker (a `call`
// job), and their answers compared field by field: the same fields (snake_case, or the same
// words in camelCase), the same status keys, the same `{path, message}` issues, the same
// numbers (to 1e-9: native and wasm builds may round the last bits differently).

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { serve } from './serve.mjs';
import { launch, appUrl, watchErrors } from './browser.mjs';
import { WAIT_MS, waitForTable } from './helpers.mjs';

const ROOT = new URL('../../', import.meta.url).pathname;
const TARGET = process.env.CARGO_TARGET_DIR || join(ROOT, 'target');
const LINKLAB = join(TARGET, 'debug', 'linklab');

/** The Puma 560 preset with a short trajectory and a program, so that every operation runs. */
function design() {
  const d = JSON.parse(readFileSync(new URL('../../crates/kin/presets/puma560.json', import.meta.url), 'utf8'));
  const home = [0.2, 0.5, -0.8, 0.3, 0.6, 0.1];
  d.links.forEach((l, i) => (l.home = home[i]));
  d.trajectory = { rate_hz: 20, waypoints: [{ t: 0, q: home }, { t: 1, q: home.map((x, i) => x + (i % 2 ? -0.2 : 0.3)) }] };
  d.program = 'MoveJ 0.3 0.4 -0.7 0.2 0.5 0.2\nWait 0.2\n';
  return d;
}

const Q = [0.1, -0.4, 0.3, 0.4, 0.5, 0.6];
const QD = [0.1, 0.2, 0.3, 0.1, 0.2, 0.3];

/** Every operation, asked well and badly. `cli`: how the command line takes it. */
function cases(t) {
  const rigidNot = [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
  return [
    { op: 'fk', request: { q: Q } },
    { op: 'fk', request: { q: [0, 1] } },
    { op: 'fk', request: { q: Q, qd: QD } },
    { op: 'jacobian', request: { q: Q } },
    { op: 'jacobian', request: { q: [0, 0, 0, 0, 0, 'x'] } },
    { op: 'ik', request: { T: t, q0: Q.map((x) => x + 0.05) } },
    { op: 'ik', request: { T: t, mask: [1, 1, 1, 0, 0, 0] } },
    { op: 'ik', request: { T: rigidNot } },
    { op: 'ik', request: { T: t, mask: [1, 1, 1, 0, 0, 2] } },
    { op: 'ik_all', request: { T: t, q0: Q, starts: 16 } },
    { op: 'ik_all', request: { T: t, starts: 'many' } },
    { op: 'rne', request: { q: Q, qd: QD, qdd: QD } },
    { op: 'rne', request: { q: Q, qd: QD, qdd: QD, gravity: [0, 0, 0] } },
    { op: 'rne', request: { q: Q, qd: QD } },
    { op: 'inertia', request: { q: Q } },
    { op: 'gravload', request: { q: Q } },
    { op: 'coriolis', request: { q: Q, qd: QD } },
    { op: 'fdyn', request: { q: Q, qd: QD, tau: [1, 2, 3, 0.1, 0.2, 0.3] } },
    { op: 'fdyn', request: { q: Q, qd: QD, tau: [1] } },
    { op: 'jtraj', request: { q0: Q, qf: QD, t: [0, 0.5, 1] } },
    { op: 'jtraj', request: { q0: Q, qf: QD, t: [1, 0] } },
    { op: 'ctraj', request: { T0: t, Tf: t, t: [0, 0.5, 1], q0: Q } },
    { op: 'ctraj', request: { Tf: t, t: [0, 1] } },
    { op: 'plan', request: {}, cli: 'plan' },
    { op: 'plan', request: { seed: Q } },
    { op: 'program', request: {}, cli: 'program' },
    { op: 'program', request: { program: 'Fly home' } },
    { op: 'simulate', request: { duration: 0.05, controller: { kind: 'pd', gravity_compensation: true } }, cli: 'simulate' },
    { op: 'simulate', request: { controller: { kp: 'high' } } },
    { op: 'convert', request: { to: 'general' }, cli: 'convert general' },
    { op: 'convert', request: { to: 'mdh' } },
    { op: 'urdf_export', request: {}, cli: 'urdf export' },
    { op: 'export_rtb', request: {}, cli: 'export rtb' },
    { op: 'export_rtb', request: { python: 3 } },
  ];
}

const BATCH = ['fk', 'jacobian', 'ik', 'ik_all', 'rne', 'inertia', 'gravload', 'coriolis', 'fdyn', 'jtraj', 'ctraj'];

const camel = (s) => s.replace(/_([a-z0-9])/g, (_, c) => c.toUpperCase());
const snake = (s) => s.replace(/([a-z0-9])([A-Z])/g, (_, a, b) => `${a}_${b.toLowerCase()}`);
/** `value` with its keys renamed (a design file inside keeps its own). */
function renamed(value, rename) {
  if (Array.isArray(value)) return value.map((v) => renamed(v, rename));
  if (value && typeof value === 'object') {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [rename(k), k === 'design' ? v : renamed(v, rename)]));
  }
  return value;
}

/** Asserts that `a` and `b` agree field by field (numbers to 1e-9, relative), naming the path. */
function agree(a, b, path) {
  if (typeof a === 'number' && typeof b === 'number') {
    assert.ok(Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a), Math.abs(b)), `${path}: ${a} vs ${b}`);
  } else if (Array.isArray(a) && Array.isArray(b)) {
    assert.equal(a.length, b.length, `${path}: ${a.length} vs ${b.length} items`);
    a.forEach((x, i) => agree(x, b[i], `${path}[${i}]`));
  } else if (a && b && typeof a === 'object' && typeof b === 'object') {
    assert.deepEqual(Object.keys(a).sort(), Object.keys(b).sort(), `${path}: the same fields`);
    for (const k of Object.keys(a)) agree(a[k], b[k], path ? `${path}.${k}` : k);
  } else {
    assert.deepEqual(a, b, path);
  }
}

/** Runs `linklab ARGS` with `stdin`. */
function linklab(args, stdin = '') {
  const r = spawnSync(LINKLAB, args, { input: stdin, encoding: 'utf8' });
  return {
    status: r.status,
    stdout: r.stdout,
    stderr: r.stderr,
    /** stdout's JSON lines. */
    get lines() {
      return r.stdout.split('\n').filter(Boolean).map((l) => JSON.parse(l));
    },
  };
}

/** What the command line answers to a case, in the API's reply shape (or its issues). */
function cliAnswer(c, file) {
  if (BATCH.includes(c.op)) {
    const args = c.op === 'ik_all' ? ['ik', '--all'] : [c.op];
    const r = linklab([...args, '--robot', file], `${JSON.stringify(c.request)}\n`);
    assert.equal(r.status, 0, r.stderr);
    assert.equal(r.lines.length, 1);
    return r.lines[0];
  }
  const words = c.cli.split(' ');
  if (c.op === 'convert') {
    const r = linklab(['convert', words[1], '--robot', file]);
    return { design: JSON.parse(r.stdout) };
  }
  if (c.op === 'urdf_export' || c.op === 'export_rtb') {
    const r = spawnSync(LINKLAB, [...words, '--robot', file], { encoding: 'utf8' });
    const omitted = r.stderr.split('\n').filter((l) => l.startsWith('linklab: not carried: ')).map((l) => l.slice('linklab: not carried: '.length));
    return { text: r.stdout, omitted };
  }
  const r = c.op === 'simulate' ? linklab(['simulate', '--robot', file], JSON.stringify(c.request)) : linklab([c.op, '--robot', file]);
  assert.equal(r.status, 0, r.stderr);
  if (c.op === 'simulate') {
    const stop = r.lines.find((l) => l.stopped);
    return { samples: r.lines.filter((l) => !l.stopped), stopped: stop ? stop.stopped : null };
  }
  return { samples: r.lines.filter((l) => 't' in l), waypoints: r.lines.filter((l) => 'waypoint' in l) };
}

describe('one API: the command line, the JavaScript module and the compute worker agree', { timeout: 10 * WAIT_MS }, () => {
  let site;
  let browser;
  let jsPage;
  let appPage;
  let file;
  let text;
  let all;
  const errors = [];

  before(async () => {
    assert.ok(existsSync(new URL('../../pkg/linklab.js', import.meta.url)), 'pkg/ is built (bash scripts/build-js.sh)');
    const built = spawnSync('cargo', ['build', '--quiet', '-p', 'linklab-cli'], { cwd: ROOT, encoding: 'utf8' });
    assert.equal(built.status, 0, built.stderr);
    text = JSON.stringify(design());
    file = join(mkdtempSync(join(tmpdir(), 'linklab-contract-')), 'puma.json');
    writeFileSync(file, text);
    const t = linklab(['fk', '--robot', file], `${JSON.stringify({ q: Q })}\n`).lines[0].T;
    all = cases(t);
    site = await serve({ dir: ROOT, port: 0, quiet: true });
    browser = await launch('webgl2');
    jsPage = await browser.newPage();
    errors.push(watchErrors(jsPage));
    await jsPage.goto(`${site.url}www/api-example.html`, { waitUntil: 'load', timeout: WAIT_MS });
    appPage = await browser.newPage();
    errors.push(watchErrors(appPage));
    await appPage.goto(appUrl('webgl2'), { waitUntil: 'load', timeout: WAIT_MS });
    await waitForTable(appPage);
  });
  after(async () => {
    await browser?.close();
    site?.server.close();
  });

  /** The JavaScript module's answers, in snake_case. */
  async function jsAnswers() {
    const requests = all.map((c) => ({ op: c.op, request: renamed(c.request, camel) }));
    const answers = await jsPage.evaluate(async ([design, requests]) => {
      const { default: init, Robot } = await import('/pkg/linklab.js');
      await init();
      const robot = Robot.fromJson(design);
      const out = requests.map(({ op, request }) => {
        try {
          return robot.request(op, request);
        } catch (e) {
          return { issues: e.issues, isError: e instanceof Error };
        }
      });
      robot.free();
      return out;
    }, [text, requests]);
    return answers.map((a) => {
      if (a.issues) {
        assert.equal(a.isError, true, 'thrown as an Error');
        return { issues: a.issues.map((i) => ({ path: snake(i.path), message: i.message })) };
      }
      return renamed(a, snake);
    });
  }

  /** The compute worker's answers to `call` jobs. */
  async function workerAnswers() {
    return appPage.evaluate(async ([design, requests]) => {
      const urls = window.LINKLAB_WORKER;
      const worker = new Worker(urls.script, { type: 'module' });
      const ask = (job) => new Promise((resolve, reject) => {
        worker.onmessage = ({ data }) => {
          if (data.progress !== undefined) return;
          if (data.error) reject(new Error(data.error));
          else resolve(data.reply);
        };
        worker.postMessage({ urls, job: JSON.stringify(job), files: [] });
      });
      const out = [];
      for (const { op, request } of requests) {
        out.push(await ask({ call: { design, name: op, request } }));
      }
      worker.terminate();
      return out;
    }, [text, all.map(({ op, request }) => ({ op, request }))]).then((replies) => replies.map((json) => {
      // A JobReply: {"answer": reply} or {"issues": [{path, message}]}.
      const reply = JSON.parse(json);
      return 'answer' in reply ? reply.answer : { issues: reply.issues };
    }));
  }

  test('every operation, good and bad, answers alike in JavaScript and in the worker, and as the command line', async () => {
    const [js, worker] = [await jsAnswers(), await workerAnswers()];
    const ops = new Set();
    all.forEach((c, k) => {
      const label = `${c.op} ${JSON.stringify(c.request).slice(0, 60)}`;
      ops.add(c.op);
      agree(js[k], worker[k], `${label}: js vs worker`);
      const bad = 'issues' in worker[k];
      if (bad) {
        assert.ok(worker[k].issues.length >= 1 && worker[k].issues.every((i) => typeof i.path === 'string' && i.message), label);
      }
      // The command line takes a request where a batch operation reads its line; the others'
      // requests are their subcommands' options.
      if (BATCH.includes(c.op) || (!bad && c.cli)) {
        const cli = cliAnswer(c, file);
        const expected = { ...worker[k] };
        if (!BATCH.includes(c.op) && 'problems' in expected) delete expected.problems;
        agree(cli, expected, `${label}: cli vs worker`);
      }
    });
    for (const op of ['fk', 'jacobian', 'ik', 'ik_all', 'rne', 'inertia', 'gravload', 'coriolis', 'fdyn', 'jtraj', 'ctraj', 'plan', 'program', 'simulate', 'convert', 'urdf_export', 'export_rtb']) {
      assert.ok(ops.has(op), `a case for ${op}`);
    }
    // Bad ones are refused with the field named, the same everywhere.
    const issue = (k) => worker[k].issues[0];
    assert.deepEqual(issue(1), { path: 'q', message: 'has 2 values; the robot has 6 joints' });
    assert.deepEqual(issue(2).path, 'qd');
    assert.deepEqual(issue(10).path, 'starts');
    assert.deepEqual(issue(24).path, 'seed');
    assert.deepEqual(issue(28).path, 'controller.kp');
    for (const e of errors) assert.deepEqual(e.pageErrors, []);
  });

  test('in JavaScript, a NaN is named as a field that is not a finite number', async () => {
    const r = await jsPage.evaluate(async (design) => {
      const { default: init, Robot } = await import('/pkg/linklab.js');
      await init();
      const robot = Robot.fromJson(design);
      const thrown = (f) => {
        try {
          f();
          return null;
        } catch (e) {
          return e.issues;
        }
      };
      const out = {
        request: thrown(() => robot.request('fk', { q: [0, NaN, 0, 0, 0, 0] })),
        camel: thrown(() => robot.request('simulate', { coulombSmoothing: 'x' })),
        op: thrown(() => robot.request('fkk', {})),
      };
      robot.free();
      return out;
    }, text);
    assert.deepEqual(r.request, [{ path: 'q[1]', message: 'not a finite number' }]);
    assert.equal(r.camel[0].path, 'coulombSmoothing');
    assert.deepEqual(r.op, [{ path: 'op', message: 'unknown operation "fkk"' }]);
  });
});
