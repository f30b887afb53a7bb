// The example page's script (www/api-example.html): LinkLab's JavaScript API on a two-link
// planar arm. scripts/test.sh type-checks it against pkg/linklab.d.ts (tsc --noEmit --checkJs),
// and the e2e suite runs it in Chromium.
import init, { Robot } from '../pkg/linklab.js';

// A two-link planar arm with 1 m links and 2 kg at each tip, as a LinkLab design file
// (the JSON the app's "Export JSON" writes; fields left out take their defaults).
const design = {
  format: 'linklab.robot',
  version: 1,
  name: 'Planar 2R',
  convention: 'standard',
  links: [
    { name: 'shoulder', joint: 'revolute', a: 1, alpha: 0, d: 0, theta: 0, qlim: [-3, 3], mass: 2, com: [0, 0, 0] },
    { name: 'elbow', joint: 'revolute', a: 1, alpha: 0, d: 0, theta: 0, qlim: [-3, 3], mass: 2, com: [0, 0, 0] },
  ],
};

const out = /** @type {HTMLElement} */ (document.getElementById('out'));
/** A row-major matrix of `n` columns as text. @param {ArrayLike<number>} m @param {number} n */
const rows = (m, n) => Array.from({ length: m.length / n }, (_, r) => Array.from(m, (x) => x.toFixed(4)).slice(r * n, r * n + n).join('  ')).join('\n');
try {
  await init();
  const robot = Robot.fromJson(JSON.stringify(design));
  const q = [0.3, 0.6];
  const T = robot.fk(q); // Float64Array(16), row-major
  const J = robot.jacobian(q); // 6 × n, row-major
  const ik = robot.ik(T, [0.1, 0.1]); // { q, status, message, iterations, errPos (m), errRot (rad) }
  const tau = robot.rne(q, [0, 0], [0, 0]); // the torques holding the arm still (N·m)
  const M = robot.inertia(q); // n × n, row-major
  // Any operation of `linklab OP` by name, its fields in camelCase.
  const g = robot.request('gravload', { q });
  out.textContent = [
    `${design.name}: ${robot.dof} joints`,
    `fk(${q}) =\n${rows(T, 4)}`,
    `jacobian =\n${rows(J, robot.dof)}`,
    `ik: ${ik.status} after ${ik.iterations} iterations, q = ${Array.from(ik.q, (x) => x.toFixed(6))}, error ${ik.errPos.toExponential(1)} m`,
    `rne (holding still) = ${Array.from(tau, (x) => x.toFixed(4))} N·m`,
    `inertia =\n${rows(M, robot.dof)}`,
    `request('gravload') = ${g.tau.map((/** @type {number} */ x) => x.toFixed(4))} N·m`,
  ].join('\n\n');
  robot.free();
  out.dataset.done = 'ok';
} catch (error) {
  // Every error the module throws has `issues`: [{ path, message }].
  const issues = /** @type {{ issues?: { path: string, message: string }[] }} */ (error).issues ?? [];
  out.textContent = `Error: ${issues.map((i) => `${i.path}: ${i.message}`).join('\n') || String(error)}`;
  out.dataset.done = 'error';
}
