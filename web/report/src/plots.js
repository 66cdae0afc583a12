// Time plots of one run with uPlot, like the paper's odometry figure: truth, estimate,
// reference and the arrival-tolerance band for x, y, z; truth and estimate for yaw; energy
// and power. All plots of a run share trajectory.t as x (uPlot's aligned data): the estimate
// is resampled onto it, so every plot has exactly trajectory.t.length points.

import uPlot from 'uplot';

import { ESTIMATE_COLOR, REF_COLOR, TRAJECTORY_COLOR } from './colors.js';
import { el, resample, runsOf } from './data.js';

const HEIGHT = 170;
const BAND_EDGE = 'rgba(90, 90, 90, 0.35)';
const BAND_FILL = 'rgba(90, 90, 90, 0.12)';

const truthSeries = { label: 'truth', stroke: TRAJECTORY_COLOR, width: 1.5 };
const estimateSeries = { label: 'estimate', stroke: ESTIMATE_COLOR, width: 1.2 };
const refSeries = { label: 'ref', stroke: REF_COLOR, width: 1, dash: [5, 4] };

const addTol = (ref, tol) => (s) => ref.map((r) => (r === null || tol === null ? null : r + s * tol));

/** The plot definitions of a run: name, y label, series configs and their data columns. */
function plotSpecs(run) {
  const { traj, est, tolerance } = run;
  const hasEst = !!est && est.n > 0;
  const estOnTraj = (c) => resample(est.t, est[c], traj.t, c === 'yaw');

  const pose = (name, tol) => {
    const ref = traj[`ref_${name}`];
    const band = addTol(ref, tol);
    const series = [truthSeries, ...(hasEst ? [estimateSeries] : []), refSeries, { label: 'ref+tol', stroke: BAND_EDGE, width: 0.5 }, { label: 'ref-tol', stroke: BAND_EDGE, width: 0.5 }];
    const cols = [traj[name], ...(hasEst ? [estOnTraj(name)] : []), ref, band(1), band(-1)];
    const hi = series.length - 1; // indices in uPlot's series (0 = x)
    return { name, ylabel: `${name} [m]`, series, cols, bands: [{ series: [hi, hi + 1], fill: BAND_FILL }] };
  };

  return [
    pose('x', tolerance?.xy ?? null),
    pose('y', tolerance?.xy ?? null),
    pose('z', tolerance?.z ?? null),
    {
      name: 'yaw',
      ylabel: 'yaw [rad]',
      series: [truthSeries, ...(hasEst ? [estimateSeries] : [])],
      cols: [traj.yaw, ...(hasEst ? [estOnTraj('yaw')] : [])],
    },
    { name: 'energy', ylabel: 'energy [J]', series: [{ label: 'energy_j', stroke: '#444', width: 1.5 }], cols: [traj.energy_j] },
    { name: 'power', ylabel: 'power [W]', series: [{ label: 'power_w', stroke: '#444', width: 1 }], cols: [traj.power_w] },
  ];
}

/** Shade the plot background where the robot flew or morphed, so plots read with the mode. */
function modeShading(traj) {
  const spans = runsOf(traj.mode).filter((r) => r.value === 'air' || r.value === 'transition');
  return (u) => {
    if (!spans.length) return;
    const { ctx } = u;
    const { top, height } = u.bbox;
    ctx.save();
    for (const s of spans) {
      const t0 = traj.t[s.i0];
      const t1 = traj.t[Math.min(s.i1, traj.n - 1)];
      if (t0 === null || t1 === null) continue;
      const x0 = u.valToPos(t0, 'x', true);
      const x1 = u.valToPos(t1, 'x', true);
      ctx.fillStyle = s.value === 'air' ? 'rgba(214, 39, 40, 0.06)' : 'rgba(44, 160, 44, 0.08)';
      ctx.fillRect(x0, top, Math.max(x1 - x0, 1), height);
    }
    ctx.restore();
  };
}

// With no samples uPlot has no x range; give it one so axes still draw.
const xRange = (u, min, max) => (min === null || max === null ? [0, 1] : min === max ? [min - 0.5, max + 0.5] : [min, max]);
const yRange = (u, min, max) => (min === null || max === null ? [0, 1] : uPlot.rangeNum(min, max, 0.1, true));

/**
 * Render all plots of `run` into `container`. Returns [{name, series, points}] as exposed to
 * tests: series are uPlot's labels (x first), points the length of uPlot's x data.
 */
export function createPlots(container, run, index) {
  const grid = el('div', { class: 'plots' });
  container.append(grid);
  const shade = modeShading(run.traj);
  const info = [];

  for (const spec of plotSpecs(run)) {
    const cell = el('div', { class: 'plot', 'data-plot': spec.name });
    grid.append(cell);
    const opts = {
      width: Math.max(cell.clientWidth, 200),
      height: HEIGHT,
      scales: { x: { time: false, range: xRange }, y: { range: yRange } },
      cursor: { sync: { key: `run-${index}` } }, // hover one plot, see the same t in all
      axes: [{ label: 't [s]', labelSize: 16, size: 34 }, { label: spec.ylabel, labelSize: 18, size: 52 }],
      series: [{ label: 't' }, ...spec.series.map((s) => ({ ...s, spanGaps: false }))],
      bands: spec.bands ?? [],
      hooks: { drawClear: [shade] },
    };
    const u = new uPlot(opts, [run.traj.t, ...spec.cols], cell);
    new ResizeObserver(() => {
      const w = Math.max(cell.clientWidth, 200);
      if (w !== u.width) u.setSize({ width: w, height: HEIGHT });
    }).observe(cell);
    info.push({ name: spec.name, series: u.series.map((s) => s.label), points: u.data[0].length });
  }
  return info;
}
