// Normalisation of window.MORPHNAV_REPORT (see ../DATA_FORMAT.md).
// The C++ side writes `null` for anything absent and a run that aborted at once may have
// empty arrays everywhere, so every view works on the normalised shape built here and never
// has to guard against missing fields itself.

export const MODES = ['ground', 'air', 'transition'];

export const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
export const num = (v) => (isNum(v) ? v : null);
export const arr = (v) => (Array.isArray(v) ? v : []);
export const str = (v) => (typeof v === 'string' ? v : null);
export const obj = (v) => (v !== null && typeof v === 'object' && !Array.isArray(v) ? v : null);

/** [x, y, z] of finite numbers, or null. */
export function vec3(v) {
  if (!Array.isArray(v) || v.length < 3) return null;
  const [x, y, z] = v;
  return isNum(x) && isNum(y) && isNum(z) ? [x, y, z] : null;
}

/** A column of exactly n entries; missing or invalid entries become null. */
function column(src, name, n, conv) {
  const c = arr(src?.[name]);
  const out = new Array(n);
  for (let i = 0; i < n; i++) out[i] = i < c.length ? conv(c[i]) : null;
  return out;
}

/** Columnar time series: `t` sets the length n; other columns are padded/cut to n. */
function series(src, numCols, strCols = []) {
  const s = obj(src);
  if (!s) return null;
  const t = arr(s.t).map(num);
  const n = t.length;
  const out = { n, t };
  for (const c of numCols) out[c] = column(s, c, n, num);
  for (const c of strCols) out[c] = column(s, c, n, str);
  return out;
}

const POSE = ['x', 'y', 'z', 'yaw'];
const EMPTY_TRAJ = series({ t: [] }, [...POSE, 'ref_x', 'ref_y', 'ref_z', 'energy_j', 'power_w'], ['mode', 'state']);

function energyBy(v) {
  const e = obj(v);
  if (!e) return null;
  return Object.fromEntries(MODES.map((m) => [m, num(e[m])]));
}

export function normaliseRun(raw) {
  const r = obj(raw) ?? {};
  const world = obj(r.world);
  const bounds = obj(world?.bounds);
  const bmin = vec3(bounds?.min);
  const bmax = vec3(bounds?.max);
  const tol = obj(r.tolerance);
  const energy = obj(r.energy);
  const roadmap = obj(r.roadmap);
  const occupancy = obj(r.occupancy);

  return {
    policy: str(r.policy),
    scenario: str(r.scenario),
    outcome: str(r.outcome),
    perception: str(r.perception),
    map: str(r.map),
    simTime: num(r.sim_time_s),
    collisions: num(r.collisions),
    world: {
      bounds: bmin && bmax ? { min: bmin, max: bmax } : null,
      solids: arr(world?.solids)
        .map((s) => ({
          name: str(s?.name) ?? '',
          center: vec3(s?.center),
          size: vec3(s?.size),
          yaw: num(s?.yaw) ?? 0,
        }))
        .filter((s) => s.center && s.size),
    },
    goals: arr(r.goals)
      .map((g) => ({ name: str(g?.name) ?? 'goal', position: vec3(g?.position), reached: g?.reached === true }))
      .filter((g) => g.position),
    tolerance: tol ? { xy: num(tol.xy), z: num(tol.z) } : null,
    traj: series(r.trajectory, [...POSE, 'ref_x', 'ref_y', 'ref_z', 'energy_j', 'power_w'], ['mode', 'state']) ?? EMPTY_TRAJ,
    est: series(r.estimate, POSE),
    plans: arr(r.plans).map((p) => ({
      t: num(p?.t),
      goal: num(p?.goal),
      reason: str(p?.reason) ?? '',
      segments: arr(p?.segments).map((s) => ({
        mode: str(s?.mode) ?? 'ground',
        points: arr(s?.points).map(vec3).filter(Boolean),
      })),
    })),
    roadmap: roadmap
      ? {
          nodes: arr(roadmap.nodes).map((nd) => {
            const p = vec3(nd);
            return p ? [...p, num(nd[3]) ?? 0] : null;
          }),
          edges: arr(roadmap.edges).filter((e) => Array.isArray(e) && Number.isInteger(e[0]) && Number.isInteger(e[1])),
        }
      : null,
    occupancy: occupancy
      ? { resolution: num(occupancy.resolution), points: arr(occupancy.points).map(vec3).filter(Boolean) }
      : null,
    energy: energy ? { predicted: energyBy(energy.predicted), measured: energyBy(energy.measured) } : null,
    timeline: arr(r.timeline).map((e) => ({
      t: num(e?.t),
      from: str(e?.from) ?? '',
      to: str(e?.to) ?? '',
      reason: str(e?.reason) ?? '',
    })),
  };
}

export function normaliseReport(raw) {
  const d = obj(raw) ?? {};
  return {
    title: str(d.title) ?? 'morphnav report',
    generatedBy: str(d.generated_by),
    runs: arr(d.runs).map(normaliseRun),
  };
}

/** Interpolate angle-aware (shortest way round) when `angle` is set. */
function lerp(a, b, f, angle) {
  if (!angle) return a + (b - a) * f;
  let d = b - a;
  d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
  let v = a + d * f;
  v -= 2 * Math.PI * Math.round(v / (2 * Math.PI)); // back into [-pi, pi]
  return v;
}

/**
 * Resample column `ys` sampled at `ts` onto the times `tq` (both ascending), linearly;
 * null outside the sampled range or next to a null sample. Plots share one x axis (uPlot's
 * aligned data), so the estimate is put onto trajectory.t: every plot then has exactly
 * trajectory.t.length points.
 */
export function resample(ts, ys, tq, angle = false) {
  const out = new Array(tq.length).fill(null);
  if (ts.length === 0) return out;
  let j = 0;
  for (let i = 0; i < tq.length; i++) {
    const t = tq[i];
    if (t === null || ts[0] === null || t < ts[0] || t > ts[ts.length - 1]) continue;
    while (j < ts.length - 2 && ts[j + 1] !== null && ts[j + 1] < t) j++;
    const t0 = ts[j];
    const t1 = ts[Math.min(j + 1, ts.length - 1)];
    const y0 = ys[j];
    const y1 = ys[Math.min(j + 1, ts.length - 1)];
    if (t === t0) out[i] = y0;
    else if (t === t1) out[i] = y1;
    else if (y0 !== null && y1 !== null && t1 !== null && t1 > t0) out[i] = lerp(y0, y1, (t - t0) / (t1 - t0), angle);
  }
  return out;
}

/** Run-length encode a per-sample label column: [{value, i0, i1}] with i1 exclusive. */
export function runsOf(values) {
  const out = [];
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    const last = out[out.length - 1];
    if (last && last.value === v) last.i1 = i + 1;
    else out.push({ value: v, i0: i, i1: i + 1 });
  }
  return out;
}

// ---- formatting ----------------------------------------------------------------------------

export const DASH = '—';

export function fmt(v, digits = 1, unit = '') {
  if (!isNum(v)) return DASH;
  return `${v.toFixed(digits)}${unit ? ` ${unit}` : ''}`;
}

export function fmtEnergy(j) {
  if (!isNum(j)) return DASH;
  return Math.abs(j) >= 10000 ? `${(j / 1000).toFixed(1)} kJ` : `${j.toFixed(0)} J`;
}

export function sumModes(e) {
  if (!e) return null;
  const vals = MODES.map((m) => e[m]).filter(isNum);
  return vals.length ? vals.reduce((a, b) => a + b, 0) : null;
}

/** Small DOM helper: el('div', {class: 'x', title: 'y'}, child, 'text', ...). */
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === 'style' && typeof v === 'object') Object.assign(e.style, v);
    else if (k === 'class') e.className = v;
    else e.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return e;
}
