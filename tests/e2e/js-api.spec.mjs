// The JavaScript API (pkg/, built by scripts/build-js.sh from crates/js) in headless Chromium:
// the Robotics Toolbox's reference cases (tests/fixtures/rtb-cases.json) through
// Robot.fromJson / fk / jacobian / ik / rne / inertia, the design's trajectory through plan(),
// every bad input thrown as an Error that names it, and the example page www/api-example.html.
//
// The repository's root is served (the example page imports ../pkg/linklab.js).

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { serve } from './serve.mjs';
import { launch, watchErrors } from './browser.mjs';
import { WAIT_MS, metric } from './helpers.mjs';

const ROOT = new URL('../../', import.meta.url).pathname;
const CASES = JSON.parse(readFileSync(new URL('../fixtures/rtb-cases.json', import.meta.url), 'utf8'));
const UR5 = readFileSync(new URL('../../crates/kin/presets/ur5.json', import.meta.url), 'utf8');

/** A reference robot of the fixture as a LinkLab design file (every field from the fixture). */
function designOf(rb) {
  const [lo, hi] = rb.qlim_effective;
  return JSON.stringify({
    format: 'linklab.robot',
    version: 1,
    name: rb.name,
    convention: rb.convention,
    gravity: rb.gravity,
    base: rb.base,
    tool: rb.tool,
    links: rb.links.map((l, i) => ({
      name: `L${i + 1}`,
      joint: l.type === 'R' ? 'revolute' : 'prismatic',
      a: l.a,
      alpha: l.alpha,
      d: l.d,
      theta: l.theta,
      offset: l.offset,
      qlim: [lo[i], hi[i]],
      home: Math.min(Math.max(0, lo[i]), hi[i]),
      mass: l.m,
      com: l.r,
      inertia: l.I,
      motor_inertia: l.Jm,
      gear_ratio: l.G,
      viscous: l.B,
      coulomb: l.Tc,
    })),
  });
}

describe('the JavaScript API (pkg/)', { timeout: 10 * WAIT_MS }, () => {
  let site;
  let browser;
  let page;
  let errors;

  before(async () => {
    assert.ok(existsSync(new URL('../../pkg/linklab.js', import.meta.url)), 'pkg/ is built (bash scripts/build-js.sh)');
    site = await serve({ dir: ROOT, port: 0, quiet: true });
    browser = await launch('webgl2');
    page = await browser.newPage();
    errors = watchErrors(page);
    await page.goto(`${site.url}www/api-example.html`, { waitUntil: 'load', timeout: WAIT_MS });
    await page.waitForFunction(() => document.querySelector('[data-testid=out]')?.dataset.done, null, { timeout: WAIT_MS });
  });
  after(async () => {
    await browser?.close();
    site?.server.close();
  });

  test('the example page runs and prints every result', async () => {
    const out = page.getByTestId('out');
    assert.equal(await out.getAttribute('data-done'), 'ok', await out.textContent());
    const text = await out.textContent();
    for (const part of ['Planar 2R: 2 joints', 'fk(0.3,0.6)', 'jacobian', 'ik: converged', 'rne', 'inertia']) {
      assert.ok(text.includes(part), `the page shows ${part}:\n${text}`);
    }
    // The planar arm's tip: x = cos 0.3 + cos 0.9, y = sin 0.3 + sin 0.9.
    const row0 = text.split('\n').find((l, i, all) => all[i - 1]?.startsWith('fk('));
    assert.equal(Number(row0.trim().split(/\s+/)[3]).toFixed(4), (Math.cos(0.3) + Math.cos(0.9)).toFixed(4));
    assert.deepEqual(errors.pageErrors, []);
  });

  test('the README\'s example runs as written', async () => {
    const readme = readFileSync(new URL('../../README.md', import.meta.url), 'utf8');
    const section = readme.slice(readme.indexOf('## A JavaScript API'));
    const code = section.match(/```js\n([\s\S]*?)```/)[1];
    // The README's page sits next to pkg/ and ur5.json; here they are at the server's root.
    const script = code.replace("'./pkg/linklab.js'", "'/pkg/linklab.js'").replace("fetch('ur5.json')", "fetch('/crates/kin/presets/ur5.json')");
    assert.notEqual(script, code, 'the example names the module and the design file');
    const tab = await browser.newPage();
    const tabErrors = watchErrors(tab);
    await tab.goto(`${site.url}www/api-example.html`, { waitUntil: 'load', timeout: WAIT_MS });
    // What the example computed, read just before it frees the robot.
    const report = 'window.readmeExample = { dof: robot.dof, T: Array.from(T), status: ik.status, tau: tau.length, M: M.length };\n';
    await tab.addScriptTag({ type: 'module', content: script.replace('robot.free();', `${report}robot.free();`) });
    const result = await tab.waitForFunction(() => window.readmeExample, null, { timeout: WAIT_MS }).then((h) => h.jsonValue());
    assert.deepEqual(tabErrors.pageErrors, []);
    assert.equal(result.dof, 6);
    assert.equal(result.T.length, 16);
    assert.equal(result.status, 'converged');
    assert.deepEqual([result.tau, result.M], [6, 36]);
    await tab.close();
  });

  test('fk, jacobian, rne, inertia and ik agree with the Robotics Toolbox on every reference robot', async () => {
    const designs = CASES.robots.map((rb) => ({ name: rb.name, text: designOf(rb), fk: rb.fk_cases, dyn: rb.dyn_cases, ik: rb.ik_cases }));
    const report = await page.evaluate(async (robots) => {
      const { default: init, Robot } = await import('/pkg/linklab.js');
      await init();
      const worst = (a, b) => Math.max(...Array.from(a, (x, i) => Math.abs(x - b[i]) / Math.max(1, Math.abs(b[i]))));
      const flat = (m) => m.flat();
      const out = [];
      for (const rb of robots) {
        const robot = Robot.fromJson(rb.text);
        const r = { name: rb.name, dof: robot.dof, fk: 0, jacobian: 0, rne: 0, inertia: 0, ik: [], ikRoundTrip: 0 };
        for (const c of rb.fk) {
          r.fk = Math.max(r.fk, worst(robot.fk(c.q), flat(c.T)));
          r.jacobian = Math.max(r.jacobian, worst(robot.jacobian(c.q), flat(c.jacob0)));
        }
        for (const c of rb.dyn) {
          r.rne = Math.max(r.rne, worst(robot.rne(c.q, c.qd, c.qdd), c.tau));
          r.inertia = Math.max(r.inertia, worst(robot.inertia(c.q), flat(c.M)));
        }
        for (const c of rb.ik) {
          const T = new Float64Array(flat(c.T));
          const s = robot.ik(T, c.q0);
          r.ik.push(s.status);
          if (s.status === 'converged' || s.status === 'near_singular') r.ikRoundTrip = Math.max(r.ikRoundTrip, worst(robot.fk(s.q), T));
        }
        robot.free();
        out.push(r);
      }
      return out;
    }, designs);
    for (const r of report) {
      const rb = CASES.robots.find((x) => x.name === r.name);
      assert.equal(r.dof, rb.n, `${r.name}: dof`);
      assert.ok(r.fk < 1e-9, `${r.name}: fk differs by ${r.fk}`);
      assert.ok(r.jacobian < 1e-9, `${r.name}: jacobian differs by ${r.jacobian}`);
      assert.ok(r.rne < 1e-9, `${r.name}: rne differs by ${r.rne}`);
      assert.ok(r.inertia < 1e-9, `${r.name}: inertia differs by ${r.inertia}`);
      const reached = r.ik.filter((s) => s === 'converged' || s === 'near_singular').length;
      assert.ok(reached >= 0.8 * r.ik.length, `${r.name}: ik reached ${reached} of ${r.ik.length} reachable targets (${r.ik.join(', ')})`);
      assert.ok(r.ikRoundTrip < 1e-6, `${r.name}: fk(ik(T)) differs from T by ${r.ikRoundTrip}`);
      metric('js_api_reference', { robot: r.name, fk: r.fk.toExponential(1), jacobian: r.jacobian.toExponential(1), rne: r.rne.toExponential(1), inertia: r.inertia.toExponential(1), ik_reached: `${reached}/${r.ik.length}` });
    }
  });

  test('plan() returns the design\'s trajectory: way-points kept, torques equal to rne', async () => {
    const design = JSON.parse(UR5);
    // A home away from the UR5's singularities (all zeros is one).
    const home = [0.2, -1.0, 1.2, -0.5, 0.8, 0.3];
    design.links.forEach((l, i) => (l.home = home[i]));
    const target = home.map((x, i) => x + (i % 2 ? -0.4 : 0.5));
    design.trajectory = { rate_hz: 50, waypoints: [{ t: 0, q: home }, { t: 2, q: target }, { t: 3, xyz: [0.4, 0.2, 0.5], rpy: [3.14159, 0, 0] }] };
    const r = await page.evaluate(async (text) => {
      const { default: init, Robot } = await import('/pkg/linklab.js');
      await init();
      const robot = Robot.fromJson(text);
      const p = robot.plan();
      const n = p.dof;
      const k = p.t.length;
      const row = (a, i) => Array.from(a.slice(i * n, i * n + n));
      let tauGap = 0;
      for (let i = 0; i < k; i += 7) {
        const tau = robot.rne(row(p.q, i), row(p.qd, i), row(p.qdd, i));
        tauGap = Math.max(tauGap, ...tau.map((x, j) => Math.abs(x - p.tau[i * n + j])));
      }
      const at2 = Array.from(p.t).findIndex((t) => Math.abs(t - 2) < 1e-9);
      const out = { n, k, lengths: [p.q.length, p.qd.length, p.qdd.length, p.tau.length], t0: p.t[0], tEnd: p.t[k - 1], qAt2: row(p.q, at2), tauGap, waypoints: p.waypoints };
      robot.free();
      return out;
    }, JSON.stringify(design));
    assert.equal(r.n, 6);
    assert.ok(r.k >= 3 * 50, `${r.k} samples at 50 Hz over 3 s`);
    assert.deepEqual(r.lengths, [r.k * 6, r.k * 6, r.k * 6, r.k * 6]);
    assert.equal(r.t0, 0);
    assert.ok(Math.abs(r.tEnd - 3) < 1e-9, `ends at ${r.tEnd} s`);
    r.qAt2.forEach((x, i) => assert.ok(Math.abs(x - target[i]) < 1e-9, `q at 2 s, joint ${i + 1}: ${x} vs ${target[i]}`));
    assert.ok(r.tauGap < 1e-9, `plan torques differ from rne by ${r.tauGap}`);
    assert.deepEqual(r.waypoints.map((w) => w.status), ['converged', 'converged', 'converged']);
  });

  test('bad input throws an Error that says what is wrong, and nothing panics', async () => {
    const bad = JSON.parse(UR5);
    bad.links[1].a = 'wide';
    bad.links[3].qlim = [2, 1];
    const r = await page.evaluate(async ([ur5, badText]) => {
      const { default: init, Robot, version } = await import('/pkg/linklab.js');
      await init();
      const thrown = (f) => {
        try {
          f();
          return null;
        } catch (e) {
          return { isError: e instanceof Error, message: e.message, issues: e.issues };
        }
      };
      const robot = Robot.fromJson(ur5);
      const out = {
        notJson: thrown(() => Robot.fromJson('{not json')),
        invalid: thrown(() => Robot.fromJson(badText)),
        short: thrown(() => robot.fk([0, 0, 0, 0, 0])),
        nan: thrown(() => robot.rne([0, 0, 0, 0, 0, 0], [0, NaN, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0])),
        notRigid: thrown(() => robot.ik([2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])),
        noPlan: thrown(() => robot.plan()),
        // Still usable after all that.
        after: Array.from(robot.fk([0, 0, 0, 0, 0, 0])).length,
        unreachable: (({ status, message }) => ({ status, message }))(robot.ik([1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])),
        version: version(),
      };
      robot.free();
      out.afterFree = thrown(() => robot.fk([0, 0, 0, 0, 0, 0]));
      return out;
    }, [UR5, JSON.stringify(bad)]);
    assert.ok(r.notJson?.isError && r.notJson.issues.length >= 1, JSON.stringify(r.notJson));
    assert.ok(r.invalid?.isError, 'an invalid design throws');
    // Every problem, as {path, message}: the path the design file's field path.
    const paths = r.invalid.issues.map((i) => i.path);
    assert.ok(paths.length >= 2, `every problem is listed: ${JSON.stringify(r.invalid.issues)}`);
    assert.ok(paths.includes('links[1].a'), JSON.stringify(paths));
    assert.ok(paths.some((p) => p.startsWith('links[3]')), JSON.stringify(paths));
    assert.deepEqual(r.short.issues, [{ path: 'q', message: 'has 5 values; the robot has 6 joints' }]);
    assert.equal(r.short.message, 'q: has 5 values; the robot has 6 joints');
    assert.deepEqual(r.nan.issues, [{ path: 'qd[1]', message: 'not a finite number' }]);
    assert.match(r.notRigid.message, /not a rigid transform/);
    assert.match(r.noPlan.message, /no "trajectory"/);
    assert.equal(r.after, 16);
    assert.equal(r.unreachable.status, 'unreachable');
    assert.equal(r.unreachable.message, 'the target is out of reach: the closest pose found');
    // The format version scripts test, as `linklab --version` says it.
    assert.deepEqual(r.version, { version: '0.1.0', outputFormat: 3 });
    assert.ok(r.afterFree?.isError, 'a freed robot throws instead of reading freed memory');
    assert.deepEqual(errors.pageErrors, []);
  });

  test('the example page\'s script type-checks against the declarations (tsc --noEmit --checkJs)', () => {
    const tsc = (file) => spawnSync(new URL('./node_modules/.bin/tsc', import.meta.url).pathname,
      ['--noEmit', '--allowJs', '--checkJs', '--strict', '--target', 'es2022', '--module', 'es2022',
        '--moduleResolution', 'bundler', '--lib', 'esnext,dom', file], { cwd: ROOT, encoding: 'utf8' });
    const page = tsc('www/api-example.js');
    assert.equal(page.status, 0, `tsc found type errors:\n${page.stdout}${page.stderr}`);
    // The check has teeth: a call against the declarations fails it.
    const bad = join(mkdtempSync(join(tmpdir(), 'linklab-tsc-')), 'bad.js');
    writeFileSync(bad, `import { Robot } from '${ROOT}pkg/linklab.js';\nconst r = Robot.fromJson('{}');\nconst s = r.ik([1], [0]).status;\n/** @type {'converged'} */\nconst c = s;\nr.fk('q');\nexport { c };\n`);
    const refused = tsc(bad);
    assert.notEqual(refused.status, 0, 'tsc refuses a wrong call');
    assert.match(refused.stdout, /Argument of type 'string' is not assignable/);
    assert.match(refused.stdout, /Type '"converged" \| "near_singular" \| "unreachable" \| "budget"' is not assignable to type '"converged"'/);
  });

  test('the module\'s size', () => {
    const file = (f) => readFileSync(new URL(`../../pkg/${f}`, import.meta.url));
    const wasm = file('linklab_bg.wasm');
    const js = file('linklab.js');
    const types = readFileSync(new URL('../../pkg/linklab.d.ts', import.meta.url), 'utf8');
    for (const name of ['fromJson', 'readonly dof', 'request(op: Op', 'fk(', 'jacobian(', 'ik(', 'rne(', 'inertia(', 'plan(', 'free(', 'urdfImport(', 'interface Issue', 'interface IkResult', 'interface Plan']) {
      assert.ok(types.includes(name), `linklab.d.ts declares ${name}`);
    }
    metric('js_api_size', { wasm_raw: wasm.length, wasm_gzip: gzipSync(wasm, { level: 9 }).length, js_raw: js.length, js_gzip: gzipSync(js, { level: 9 }).length });
  });
});
