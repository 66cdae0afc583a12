// The timeline of one run: a strip of the locomotion mode per sample, a strip of executive
// states, one tick per executive transition, and the transitions as a collapsible table.

import { modeColor, stateColorMap } from './colors.js';
import { DASH, el, fmt, isNum, runsOf } from './data.js';

/** Time span shown: everything there is (samples, transitions, sim time). */
function span(run) {
  const ts = [...run.traj.t, ...run.timeline.map((e) => e.t)].filter(isNum);
  if (!ts.length) return null;
  const t0 = Math.min(...ts);
  let t1 = Math.max(...ts, isNum(run.simTime) ? run.simTime : -Infinity);
  if (t1 <= t0) t1 = t0 + 1;
  return { t0, t1 };
}

/**
 * Spans of a label over time: from the per-sample column when there are samples (each span
 * runs to the next span's first sample), else from the transitions (state = `to`).
 */
function labelSpans(times, labels, tEnd) {
  return runsOf(labels)
    .map((r) => ({ value: r.value, t0: times[r.i0], t1: r.i1 < times.length ? times[r.i1] : tEnd }))
    .filter((s) => isNum(s.t0) && isNum(s.t1));
}

function strip(name, spans, sp, colorOf) {
  const bar = el('div', { class: 'strip-bar' });
  const pct = (t) => `${(100 * (t - sp.t0)) / (sp.t1 - sp.t0)}%`;
  for (const s of spans) {
    const label = s.value ?? DASH;
    const seg = el(
      'div',
      {
        class: 'strip-seg',
        title: `${label}: ${fmt(s.t0, 1)}–${fmt(s.t1, 1)} s`,
        style: { left: pct(s.t0), width: `calc(${pct(s.t1)} - ${pct(s.t0)})`, background: colorOf(s.value) },
      },
      el('span', {}, label),
    );
    bar.append(seg);
  }
  return el('div', { class: `strip strip-${name}` }, el('div', { class: 'strip-name' }, name), bar);
}

function axis(sp) {
  const ticks = el('div', { class: 'strip-bar axis' });
  const n = 5;
  for (let i = 0; i <= n; i++) {
    const t = sp.t0 + ((sp.t1 - sp.t0) * i) / n;
    ticks.append(el('span', { style: { left: `${(100 * i) / n}%` } }, `${t.toFixed(0)} s`));
  }
  return el('div', { class: 'strip' }, el('div', { class: 'strip-name' }), ticks);
}

export function createTimeline(container, run) {
  const box = el('div', { class: 'timeline' }, el('h3', {}, 'Timeline'));
  container.append(box);
  const sp = span(run);
  const { traj, timeline } = run;

  if (sp) {
    const tEnd = sp.t1;
    const modes = labelSpans(traj.t, traj.mode, tEnd);
    const states = traj.n
      ? labelSpans(traj.t, traj.state, tEnd)
      : labelSpans(timeline.map((e) => e.t), timeline.map((e) => e.to), tEnd);
    const stateColors = stateColorMap([...states.map((s) => s.value), ...timeline.flatMap((e) => [e.from, e.to])]);
    const colorOfState = (v) => stateColors.get(v) ?? '#eeeeee';

    const ticks = el('div', { class: 'strip-bar ticks' });
    for (const e of timeline) {
      const left = isNum(e.t) ? (100 * (e.t - sp.t0)) / (sp.t1 - sp.t0) : 0;
      ticks.append(el('span', { class: 'tl-tick', style: { left: `${left}%` }, title: `${fmt(e.t, 2)} s: ${e.from} → ${e.to}${e.reason ? ` (${e.reason})` : ''}` }));
    }

    box.append(
      strip('mode', modes, sp, modeColor),
      strip('state', states, sp, colorOfState),
      el('div', { class: 'strip' }, el('div', { class: 'strip-name' }, 'transitions'), ticks),
      axis(sp),
      el(
        'div',
        { class: 'state-legend' },
        [...stateColors].map(([name, c]) => el('span', { class: 'legend-item' }, el('i', { style: { background: c } }), name)),
      ),
    );
  } else {
    box.append(el('p', { class: 'empty' }, 'no samples and no transitions'));
  }

  const rows = timeline.map((e) =>
    el('tr', { class: 'tl-row' }, el('td', { class: 'num' }, fmt(e.t, 2)), el('td', {}, `${e.from} → ${e.to}`), el('td', {}, e.reason)),
  );
  box.append(
    el(
      'details',
      { class: 'transitions' },
      el('summary', {}, `Transitions (${timeline.length})`),
      el('table', {}, el('thead', {}, el('tr', {}, el('th', {}, 't [s]'), el('th', {}, 'from → to'), el('th', {}, 'reason'))), el('tbody', {}, rows)),
    ),
  );
  return timeline.length;
}
