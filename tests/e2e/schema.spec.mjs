// The design file's JSON Schema (`linklab schema`, docs/design-file.md) checked with an
// independent validator (Ajv, JSON Schema draft 2020-12): every preset, every preset in the
// general link form, and the design `linklab urdf import` makes of every URDF of the corpus
// (public robots, with their visuals) validate; a misspelt field, a wrong type and a way-point
// with two goals do not, as the design file's reader refuses them.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import Ajv2020 from 'ajv/dist/2020.js';

const ROOT = new URL('../..', import.meta.url).pathname;
// Built once, then run directly (some forty runs).
execFileSync('cargo', ['build', '--quiet', '-p', 'linklab-cli'], { cwd: ROOT, stdio: 'inherit' });
const BIN = join(process.env.CARGO_TARGET_DIR || join(ROOT, 'target'), 'debug', 'linklab');
const linklab = (...args) => execFileSync(BIN, args, { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20, stdio: ['ignore', 'pipe', 'pipe'] });

const schema = JSON.parse(linklab('schema'));
// strictRequired off: the way-point's goal rules name fields in their own branches.
const validate = new Ajv2020({ strict: true, strictRequired: false, allErrors: true }).compile(schema);
const problems = () => JSON.stringify(validate.errors?.slice(0, 5));

const dir = mkdtempSync(join(tmpdir(), 'linklab-schema-'));
const presets = readdirSync(join(ROOT, 'crates/kin/presets')).filter((f) => f.endsWith('.json'));
const corpus = join(ROOT, 'tests/fixtures/urdf-corpus');
// Each arm of the corpus with the link its chain ends at (corpus.json).
const arms = JSON.parse(readFileSync(join(corpus, 'corpus.json'), 'utf8')).arms;

test('the schema is a draft 2020-12 schema that Ajv compiles strictly', () => {
  assert.equal(schema.$schema, 'https://json-schema.org/draft/2020-12/schema');
  assert.equal(typeof validate, 'function');
});

test('every preset validates, as it is and in the general link form', () => {
  assert.ok(presets.length >= 9, `${presets.length} presets`);
  for (const file of presets) {
    const design = JSON.parse(readFileSync(join(ROOT, 'crates/kin/presets', file), 'utf8'));
    assert.ok(validate(design), `${file}: ${problems()}`);
    const general = JSON.parse(linklab('convert', 'general', '--robot', `preset:${file.replace('.json', '')}`));
    assert.ok(validate(general), `${file} (general): ${problems()}`);
  }
});

test('the design imported from every URDF of the corpus validates, visuals and all', () => {
  assert.ok(arms.length >= 15, `${arms.length} URDFs`);
  let visuals = 0;
  for (const arm of arms) {
    const design = JSON.parse(linklab('urdf', 'import', join(corpus, arm.urdf), '--tip', arm.tip));
    visuals += design.visuals?.length ?? 0;
    assert.ok(validate(design), `${arm.urdf}: ${problems()}`);
  }
  assert.ok(visuals > 100, `${visuals} visuals checked`);
});

test('what the reader refuses, the schema refuses', () => {
  const puma = JSON.parse(readFileSync(join(ROOT, 'crates/kin/presets/puma560.json'), 'utf8'));
  const bad = [
    ['a misspelt link field', (d) => { d.links[1].alhpa = 0.1; }],
    ['an unknown top-level field', (d) => { d.colour = '#ffffff'; }],
    ['a string for a number', (d) => { d.links[0].a = '0.1'; }],
    ['two joint limits too many', (d) => { d.links[0].qlim = [-1, 0, 1, 2]; }],
    ['a way-point with joint values and a pose', (d) => { d.trajectory = { waypoints: [{ t: 0, q: [0, 0, 0, 0, 0, 0], xyz: [0, 0, 0], rpy: [0, 0, 0] }] }; }],
    ['a way-point without a goal', (d) => { d.trajectory = { waypoints: [{ t: 0 }] }; }],
    ['an object of no known shape', (d) => { d.objects = [{ shape: 'cone', radius: 0.1 }]; }],
    ['a box with a radius', (d) => { d.objects = [{ shape: 'box', radius: 0.1 }]; }],
    ['another format', (d) => { d.format = 'urdf'; }],
    ['no links', (d) => { delete d.links; }],
  ];
  for (const [what, spoil] of bad) {
    const d = structuredClone(puma);
    spoil(d);
    assert.equal(validate(d), false, `${what} is refused`);
    // And LinkLab's own reader refuses it too.
    const file = join(dir, 'bad.json');
    writeFileSync(file, JSON.stringify(d));
    assert.throws(() => linklab('convert', 'general', '--robot', file), (e) => e.status === 1, `${what}: linklab refuses it`);
  }
});
