// Energy by mode, predicted (the planner's cost model) against measured (the simulator), as
// plain HTML bars: three pairs do not need a chart library, and they print well.

import { modeColor } from './colors.js';
import { MODES, el, fmtEnergy, isNum, sumModes } from './data.js';

export function createEnergyBars(container, run) {
  const box = el('div', { class: 'energy' }, el('h3', {}, 'Energy by mode'));
  container.append(box);
  const pred = run.energy?.predicted ?? null;
  const meas = run.energy?.measured ?? null;
  if (!pred && !meas) {
    box.append(el('p', { class: 'empty' }, 'no energy data'));
    return;
  }
  const values = MODES.flatMap((m) => [pred?.[m], meas?.[m]]).filter(isNum);
  const max = Math.max(...values, 1e-9);

  const bar = (v, m, kind) =>
    el(
      'div',
      { class: `bar-row ${kind}` },
      el('span', { class: 'bar-kind' }, kind),
      el(
        'span',
        { class: 'bar-track' },
        el('span', {
          class: 'bar',
          style: { width: `${isNum(v) ? Math.max((100 * Math.max(v, 0)) / max, 0) : 0}%`, background: modeColor(m) },
          title: `${m} ${kind}: ${fmtEnergy(v)}`,
        }),
      ),
      el('span', { class: 'bar-value' }, fmtEnergy(v)),
    );

  for (const m of MODES) {
    box.append(el('div', { class: 'bar-group' }, el('div', { class: 'bar-mode' }, m), bar(pred?.[m], m, 'predicted'), bar(meas?.[m], m, 'measured')));
  }
  box.append(
    el('div', { class: 'bar-total' }, `total: predicted ${fmtEnergy(sumModes(pred))}, measured ${fmtEnergy(sumModes(meas))}`),
  );
}
