// End-to-end: build a planar 3R arm by hand in the link table, move a joint, check the
// end-effector readout against forward kinematics computed here, reload (autosave), and
// undo / redo an edit with the buttons and the keyboard.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import {
  WAIT_MS, AUTOSAVE_WAIT_MS, openBrowser, openApp, waitForTable, readTable, readEe, slider, setSlider, setCell,
  alertText, waitForAlert, planarFk,
  story,
  openTab,
} from './helpers.mjs';

const A = [0.5, 0.4, 0.3];
const TOL = 1e-4;

function assertClose(actual, expected, what) {
  for (let k = 0; k < expected.length; k++) {
    assert.ok(
      Math.abs(actual[k] - expected[k]) <= TOL,
      `${what}: component ${'xyz'[k]} is ${actual[k]}, expected ${expected[k]} (±${TOL}); got [${actual}] vs [${expected}]`,
    );
  }
}

describe('designing an arm by hand', { timeout: 6 * WAIT_MS }, () => {
  let browser;
  let context;
  let page;
  let errors;
  let built; // the table once the arm is built and L1 moved
  let thetaDeg; // joint values (°) as the sliders hold them

  before(async () => {
    ({ browser, context } = await openBrowser('webgpu'));
    ({ page, errors } = await openApp(context));
  });

  after(async () => {
    await browser?.close();
  });

  const step = story('designing a planar 3R arm by hand: delete, build, move, reload, undo');

  step('deletes links down to one; the last one cannot be deleted', async () => {
    await openTab(page, 'Design');
    const rows = page.getByRole('table', { name: 'Links' }).locator('tbody tr');
    const start = await rows.count();
    assert.ok(start > 1, `the default arm should have several links, has ${start}`);
    await openTab(page, 'Design');
    const del = page.getByRole('button', { name: 'Delete link', exact: true });
    for (let n = start; n > 1; n--) {
      await del.click();
      await page.waitForFunction((k) => document.querySelectorAll('table[aria-label="Links"] tbody tr').length === k, n - 1, {
        timeout: 5_000,
      });
    }
    assert.equal(await rows.count(), 1);
    assert.equal(await alertText(page), null, 'no error while deleting down to one link');
    await del.click();
    const msg = await waitForAlert(page);
    assert.match(msg, /at least one link/i, `deleting the last link should say why it cannot: ${msg}`);
    assert.equal(await rows.count(), 1, 'the last link is still there');
  });

  step('builds a planar 3R arm with Add link and cell edits', async () => {
    // The link left is whichever was last; name it L1 so the arm reads L1, L2, L3.
    const [first] = await readTable(page);
    if (first.name !== 'L1') {
      await openTab(page, 'Design');
      const nameCell = page.getByLabel('Link 1 name', { exact: true });
      await nameCell.fill('L1');
      await nameCell.press('Enter');
      await slider(page, 'L1').waitFor({ state: 'attached', timeout: 5_000 });
    }
    const n1 = 'L1';
    await setCell(page, `${n1} a (m)`, A[0]);
    await setCell(page, `${n1} α (°)`, 0);
    await setCell(page, `${n1} d (m)`, 0);
    await setCell(page, `${n1} offset (°)`, 0);
    for (let i = 1; i < A.length; i++) {
      await openTab(page, 'Design');
      await page.getByRole('button', { name: 'Add link', exact: true }).click();
      await page.waitForFunction((k) => document.querySelectorAll('table[aria-label="Links"] tbody tr').length === k, i + 1, {
        timeout: 5_000,
      });
      const name = (await readTable(page))[i].name;
      await setCell(page, `${name} a (m)`, A[i]);
      await setCell(page, `${name} α (°)`, 0);
      await setCell(page, `${name} d (m)`, 0);
      await setCell(page, `${name} offset (°)`, 0);
    }
    assert.equal(await alertText(page), null, 'no error while building');
    const table = await readTable(page);
    assert.equal(table.length, 3);
    table.forEach((row, i) => {
      assert.equal(row.joint, 'revolute', `link ${i + 1} joint`);
      assert.equal(Number(row.cells['a (m)']), A[i], `link ${i + 1} a`);
      assert.equal(Number(row.cells['α (°)']), 0, `link ${i + 1} α`);
      assert.equal(Number(row.cells['d (m)']), 0, `link ${i + 1} d`);
      assert.equal(Number(row.cells['offset (°)']), 0, `link ${i + 1} offset`);
    });
    // At home (all θ = 0) the arm lies along x.
    assertClose(await readEe(page), [A[0] + A[1] + A[2], 0, 0], 'end effector at home');
  });

  step('moving the L1 slider to 30° puts the end effector where FK says', async (t) => {
    const names = (await readTable(page)).map((r) => r.name);
    assert.deepEqual(names, ['L1', 'L2', 'L3']);
    const kept = await setSlider(page, 'L1', 30);
    // The slider has step="any": it keeps exactly the value set (in degrees, as shown).
    const stepAttr = await slider(page, names[0]).getAttribute('step');
    t.diagnostic(`L1 slider asked 30°, holds ${kept}° (step ${stepAttr})`);
    assert.equal(stepAttr, 'any', 'joint sliders take any value within the limits');
    assert.ok(Math.abs(kept - 30) <= 1e-9, `slider holds ${kept}°, not 30°`);
    thetaDeg = [kept, 0, 0];
    for (let i = 1; i < names.length; i++) thetaDeg[i] = Number(await slider(page, names[i]).inputValue());
    const ee = await readEe(page);
    assertClose(ee, planarFk(A, thetaDeg), `end effector at θ = [${thetaDeg}]°`);
    // And a second pose with the elbow bent too.
    const kept2 = await setSlider(page, names[1], -45);
    const th2 = [kept, kept2, thetaDeg[2]];
    assertClose(await readEe(page), planarFk(A, th2), `end effector at θ = [${th2}]°`);
    await setSlider(page, names[1], 0);
    thetaDeg[1] = Number(await slider(page, names[1]).inputValue());
    assertClose(await readEe(page), planarFk(A, thetaDeg), `end effector back at θ = [${thetaDeg}]°`);
    built = await readTable(page);
  });

  step('a reload brings back the same arm and joint values (autosave)', async () => {
    assert.ok(built, 'needs the arm of the previous test');
    const before = await readEe(page);
    await page.waitForTimeout(AUTOSAVE_WAIT_MS);
    await page.reload({ waitUntil: 'load', timeout: WAIT_MS });
    await waitForTable(page);
    assert.deepEqual(await readTable(page), built, 'the table after reload');
    const names = built.map((r) => r.name);
    const after = [];
    for (const n of names) after.push(Number(await slider(page, n).inputValue()));
    for (let i = 0; i < names.length; i++) {
      assert.ok(Math.abs(after[i] - thetaDeg[i]) < 1e-6, `joint ${names[i]} after reload is ${after[i]}°, was ${thetaDeg[i]}°`);
    }
    assertClose(await readEe(page), before, 'end effector after reload');
    assertClose(await readEe(page), planarFk(A, after), 'end effector after reload vs FK');
  });

  // Polls the readout until it matches (the DOM updates right after the event, but never wait on luck).
  async function expectEe(expected, what) {
    let last;
    for (let i = 0; i < 30; i++) {
      last = await readEe(page);
      if (last.every((v, k) => Math.abs(v - expected[k]) <= TOL)) return;
      await page.waitForTimeout(100);
    }
    assertClose(last, expected, what);
  }

  /** Waits until the cell labelled `label` shows `v`, else fails saying what it shows. */
  async function cellShows(label, v, step) {
    try {
      await page.waitForFunction(
        ([l, x]) => {
          const el = [...document.querySelectorAll('table[aria-label="Links"] input')].find((i) => i.getAttribute('aria-label') === l);
          return el && Number(el.value) === x;
        },
        [label, v],
        { timeout: 3_000 },
      );
    } catch {
      const shown = await page.getByLabel(label, { exact: true }).inputValue();
      assert.fail(`after ${step}, the cell "${label}" shows ${shown} instead of ${v} (end effector readout: ${await readEe(page)})`);
    }
  }

  step('Undo / Redo buttons and Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y revert and reapply an edit (model)', async () => {
    const name = (await readTable(page))[2].name;
    const label = `${name} a (m)`;
    const undo = page.getByRole('button', { name: 'Undo', exact: true });
    const redo = page.getByRole('button', { name: 'Redo', exact: true });
    const original = planarFk(A, thetaDeg);
    const edited = planarFk([A[0], A[1], 0.25], thetaDeg);

    await expectEe(original, 'end effector before the edit');
    await setCell(page, label, 0.25);
    await expectEe(edited, 'end effector after setting a3 = 0.25');
    assert.ok(await undo.isEnabled(), 'Undo is enabled after an edit');
    assert.ok(await redo.isDisabled(), 'Redo is disabled after a new edit');

    await undo.click();
    await expectEe(original, 'end effector after Undo');
    assert.ok(await redo.isEnabled(), 'Redo is enabled after an undo');
    await redo.click();
    await expectEe(edited, 'end effector after Redo');

    // Keyboard: focus is on a button or the page (not a text field, where the browser's own
    // text undo applies instead).
    const focus = await page.evaluate(() => document.activeElement?.tagName);
    assert.ok(!['INPUT', 'TEXTAREA', 'SELECT'].includes(focus), `focus is in a ${focus}`);
    await page.keyboard.press('Control+z');
    await expectEe(original, 'end effector after Ctrl+Z');
    await page.keyboard.press('Control+Shift+z');
    await expectEe(edited, 'end effector after Ctrl+Shift+Z');
    await page.keyboard.press('Control+z');
    await expectEe(original, 'end effector after the second Ctrl+Z');
    await page.keyboard.press('Control+y');
    await expectEe(edited, 'end effector after Ctrl+Y');
  });

  step('after Undo / Redo the link table shows the restored values', async () => {
    const name = (await readTable(page))[1].name;
    const label = `${name} a (m)`;
    const undo = page.getByRole('button', { name: 'Undo', exact: true });
    const redo = page.getByRole('button', { name: 'Redo', exact: true });
    const before = Number(await page.getByLabel(label, { exact: true }).inputValue());
    await setCell(page, label, 0.35);
    await undo.click();
    await expectEe(planarFk([A[0], before, 0.25], thetaDeg), 'end effector after Undo');
    await cellShows(label, before, 'Undo');
    await redo.click();
    await cellShows(label, 0.35, 'Redo');
    await page.keyboard.press('Control+z');
    await cellShows(label, before, 'Ctrl+Z');
  });

  test('raised no page error', () => {
    assert.deepEqual(errors.pageErrors, []);
  });
});
