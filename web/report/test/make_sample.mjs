// Writes test/sample_data.json: a hand-made, deterministic two-run report (DATA_FORMAT.md) in
// the CAST-arena world — ground_first and energy_optimal, each driving to a waypoint outside
// the enclosure and then driving, morphing, flying over the 1 m wall and landing inside.
//
//   node test/make_sample.mjs [OUT.json]
import { writeFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] ?? path.join(here, 'sample_data.json');

// Deterministic PRNG (mulberry32) so the sample is reproducible byte for byte.
function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const r3 = (v) => Math.round(v * 1000) / 1000;
const DT = 0.1;

// ---- world (cast_arena, boxes only) ---------------------------------------------------------
const solids = [
  { name: 'arena_south', center: [0, -4.95, 1.5], size: [10, 0.1, 3], yaw: 0 },
  { name: 'arena_north', center: [0, 4.95, 1.5], size: [10, 0.1, 3], yaw: 0 },
  { name: 'arena_west', center: [-4.95, 0, 1.5], size: [0.1, 9.8, 3], yaw: 0 },
  { name: 'arena_east', center: [4.95, 0, 1.5], size: [0.1, 9.8, 3], yaw: 0 },
  { name: 'enclosure_west', center: [0.45, 0, 0.5], size: [0.1, 3.7, 1], yaw: 0 },
  { name: 'enclosure_east', center: [4.05, 0, 0.5], size: [0.1, 3.7, 1], yaw: 0 },
  { name: 'enclosure_south', center: [2.25, -1.8, 0.5], size: [3.5, 0.1, 1], yaw: 0 },
  { name: 'enclosure_north', center: [2.25, 1.8, 0.5], size: [3.5, 0.1, 1], yaw: 0 },
  { name: 'crate', center: [-2, -1, 0.25], size: [0.6, 0.6, 0.5], yaw: 0.3 },
  { name: 'pillar', center: [-1, 3.2, 1.5], size: [0.3, 0.3, 3], yaw: 0 },
];
const world = { bounds: { min: [-5, -5, 0], max: [5, 5, 4] }, solids };
const goalsAt = [
  { name: 'wp1_outside', position: [-2.5, 2.0, 0.0] },
  { name: 'wp2_inside', position: [1.5, 1.0, 0.0] },
];

/** Voxel centres on the faces of the solids (0.1 m), every `stride`-th one per face row. */
function occupancy(res = 0.1, stride = 4) {
  const pts = [];
  for (const s of solids) {
    const [cx, cy, cz] = s.center;
    const [sx, sy, sz] = s.size;
    const c = Math.cos(s.yaw);
    const sn = Math.sin(s.yaw);
    const nx = Math.max(1, Math.round(sx / res));
    const ny = Math.max(1, Math.round(sy / res));
    const nz = Math.max(1, Math.round(sz / res));
    for (let i = 0; i < nx; i++)
      for (let j = 0; j < ny; j++)
        for (let k = 0; k < nz; k++) {
          const surface = i === 0 || j === 0 || k === 0 || i === nx - 1 || j === ny - 1 || k === nz - 1;
          if (!surface || (i + j + k) % stride) continue;
          const lx = -sx / 2 + (i + 0.5) * (sx / nx);
          const ly = -sy / 2 + (j + 0.5) * (sy / ny);
          const lz = -sz / 2 + (k + 0.5) * (sz / nz);
          pts.push([r3(cx + c * lx - sn * ly), r3(cy + sn * lx + c * ly), r3(cz + lz)]);
        }
  }
  return { resolution: res, points: pts };
}

/** Is (x, y, z) inside a solid, inflated by `margin`? */
function blocked([x, y, z], margin) {
  return solids.some((s) => {
    const dx = x - s.center[0];
    const dy = y - s.center[1];
    const c = Math.cos(-s.yaw);
    const sn = Math.sin(-s.yaw);
    const lx = c * dx - sn * dy;
    const ly = sn * dx + c * dy;
    return Math.abs(lx) <= s.size[0] / 2 + margin && Math.abs(ly) <= s.size[1] / 2 + margin && Math.abs(z - s.center[2]) <= s.size[2] / 2 + margin;
  });
}

/** A two-layer MM-PRM-like roadmap: ground grid (layer 0), air grid (layer 1), links between. */
function roadmap() {
  const nodes = [];
  const index = new Map();
  const add = (x, y, z, layer) => {
    if (blocked([x, y, z], 0.25)) return;
    index.set(`${layer}:${x}:${y}`, nodes.length);
    nodes.push([x, y, z, layer]);
  };
  for (let x = -4.5; x <= 4.5; x += 0.75) for (let y = -4.5; y <= 4.5; y += 0.75) add(r3(x), r3(y), 0, 0);
  for (let x = -4.5; x <= 4.5; x += 1.5) for (let y = -4.5; y <= 4.5; y += 1.5) add(r3(x), r3(y), 1.5, 1);
  const edges = [];
  const free = (a, b) => {
    for (let f = 0; f <= 1; f += 0.05) if (blocked(a.slice(0, 3).map((v, k) => v + (b[k] - v) * f), 0.15)) return false;
    return true;
  };
  for (let i = 0; i < nodes.length; i++)
    for (let j = i + 1; j < nodes.length; j++) {
      const a = nodes[i];
      const b = nodes[j];
      const d = Math.hypot(a[0] - b[0], a[1] - b[1]);
      const near = a[3] === b[3] ? d <= (a[3] === 0 ? 0.76 : 1.51) * Math.SQRT2 : d < 0.01; // same layer: neighbours; across: vertical
      if (near && free(a, b)) edges.push([i, j]);
    }
  return { nodes, edges };
}

// ---- a tiny executive simulation ------------------------------------------------------------
const POWER = { planning: 8, driving: 14, morphing_to_uas: 40, morphing_to_ugv: 38, arming: 20, taking_off: 210, flying: 180, landing: 150, disarming: 15, done: 5 };

function simulate({ seed, plans: planDefs, slamDrift }) {
  const rand = rng(seed);
  const noise = (a) => (rand() - 0.5) * 2 * a;
  const tr = { t: [], x: [], y: [], z: [], yaw: [], mode: [], state: [], ref_x: [], ref_y: [], ref_z: [], energy_j: [], power_w: [] };
  const timeline = [];
  const plans = [];
  const measured = { ground: 0, air: 0, transition: 0 };
  let t = 0;
  let pos = planDefs[0].segments[0].points[0].slice();
  let yaw = 0.785;
  let mode = 'ground';
  let state = 'idle';
  let energy = 0;
  let wob = [0, 0, 0];

  const go = (to, reason) => {
    timeline.push({ t: r3(t), from: state, to, reason });
    state = to;
  };
  const sample = (ref) => {
    // Tracking error: a slowly varying offset, larger in the air.
    const amp = mode === 'air' ? 0.04 : 0.015;
    wob = wob.map((w) => 0.92 * w + noise(amp * 0.4));
    const p = [pos[0] + wob[0], pos[1] + wob[1], Math.max(0, pos[2] + (mode === 'air' && pos[2] > 0.05 ? wob[2] : 0))];
    const base = state === 'planning' && mode === 'air' ? POWER.flying : POWER[state] ?? 10; // replanning while hovering
    const pw = base * (1 + noise(0.08));
    energy += pw * DT;
    measured[mode] += pw * DT;
    tr.t.push(r3(t));
    tr.x.push(r3(p[0]));
    tr.y.push(r3(p[1]));
    tr.z.push(r3(p[2]));
    tr.yaw.push(r3(Math.atan2(Math.sin(yaw + noise(0.01)), Math.cos(yaw + noise(0.01)))));
    tr.mode.push(mode);
    tr.state.push(state);
    tr.ref_x.push(ref ? r3(ref[0]) : null);
    tr.ref_y.push(ref ? r3(ref[1]) : null);
    tr.ref_z.push(ref ? r3(ref[2]) : null);
    tr.energy_j.push(r3(energy));
    tr.power_w.push(r3(pw));
    t += DT;
  };
  const hold = (seconds, ref = null) => {
    for (let k = 0; k < Math.round(seconds / DT); k++) sample(ref);
  };
  /** Move along a polyline at `speed`; ref is a carrot 0.5 s ahead on the path. */
  const follow = (pts, speed, stateOf) => {
    for (let i = 1; i < pts.length; i++) {
      const a = pts[i - 1];
      const b = pts[i];
      const len = Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
      const horizontal = Math.hypot(b[0] - a[0], b[1] - a[1]) > 0.05;
      if (horizontal) yaw = Math.atan2(b[1] - a[1], b[0] - a[0]);
      const s = stateOf(i, pts.length - 1, horizontal);
      if (s !== state) go(s, s === 'driving' ? 'plan: drive' : `segment: ${s}`);
      const v = horizontal ? speed : speed * 0.6;
      const n = Math.max(1, Math.ceil(len / (v * DT)));
      for (let k = 1; k <= n; k++) {
        const f = k / n;
        pos = a.map((av, j) => av + (b[j] - av) * f);
        const fr = Math.min(1, f + (0.5 * v) / Math.max(len, 1e-6));
        sample(a.map((av, j) => av + (b[j] - av) * fr));
      }
    }
  };

  go('planning', 'start');
  for (const def of planDefs) {
    if (state !== 'planning') go('planning', def.reason);
    hold(0.6);
    plans.push({ t: r3(t), reason: def.reason, segments: def.segments });
    const exec = def.execute ?? def.segments;
    for (const seg of exec) {
      if (seg.mode === 'ground') {
        mode = 'ground';
        follow(seg.points, 0.25, () => 'driving');
      } else if (seg.mode === 'transition') {
        mode = 'transition';
        const toAir = seg.toAir;
        go(toAir ? 'morphing_to_uas' : 'morphing_to_ugv', toAir ? 'morph: ground -> air' : 'morph: air -> ground');
        if (seg.points.length > 1) follow(seg.points, 0.1, () => state);
        else hold(5.0, seg.points[0]);
        mode = toAir ? 'air' : 'ground';
      } else if (seg.mode === 'air') {
        mode = 'air';
        if (seg.points[0][2] < 0.05) {
          go('arming', 'morph done');
          hold(1.0);
        }
        follow(seg.points, 0.6, (i, n, horizontal) => (horizontal ? 'flying' : i === 1 && seg.points[0][2] < 0.05 ? 'taking_off' : i === n ? 'landing' : 'flying'));
        if (seg.points[seg.points.length - 1][2] < 0.05) {
          go('disarming', 'landed');
          hold(1.0);
        }
      }
    }
  }
  mode = 'ground';
  go('done', 'all goals reached');
  hold(1.0);

  // The estimate: truth plus a slow SLAM drift, at camera frames 50 ms after the truth samples.
  const est = { t: [], x: [], y: [], z: [], yaw: [] };
  let drift = [0, 0, 0, 0];
  for (let i = 0; i < tr.t.length - 1; i++) {
    drift = drift.map((d, k) => 0.995 * d + noise(k === 3 ? 0.004 : slamDrift));
    est.t.push(r3(tr.t[i] + 0.05));
    est.x.push(r3((tr.x[i] + tr.x[i + 1]) / 2 + drift[0]));
    est.y.push(r3((tr.y[i] + tr.y[i + 1]) / 2 + drift[1]));
    est.z.push(r3(Math.max(0, (tr.z[i] + tr.z[i + 1]) / 2 + drift[2] * 0.5)));
    est.yaw.push(r3(tr.yaw[i] + drift[3]));
  }
  const predicted = { ground: r3(measured.ground * 0.93), air: r3(measured.air * 1.06), transition: r3(measured.transition * 1.0 + 6) };
  for (const k of Object.keys(measured)) measured[k] = r3(measured[k]);
  return { trajectory: tr, estimate: est, plans, timeline, energy: { predicted, measured }, simTime: r3(t) };
}

// ---- the two runs ---------------------------------------------------------------------------
const start = [-3.5, -3.5, 0];
const toWp1 = { mode: 'ground', points: [start, [-3.2, -1.8, 0], [-2.9, -0.2, 0], [-2.6, 1.2, 0], [-2.5, 2.0, 0]] };

function run(policy, seed, planDefs, slamDrift) {
  const sim = simulate({ seed, plans: planDefs, slamDrift });
  return {
    policy,
    scenario: 'cast_arena',
    outcome: 'success',
    perception: 'slam',
    map: 'online',
    sim_time_s: sim.simTime,
    collisions: 0,
    world,
    goals: goalsAt.map((g) => ({ ...g, reached: true })),
    tolerance: { xy: 0.15, z: 0.1 },
    trajectory: sim.trajectory,
    estimate: sim.estimate,
    plans: sim.plans.map((p) => ({ ...p, segments: p.segments.map(({ mode, points }) => ({ mode, points })) })),
    roadmap: roadmap(),
    occupancy: occupancy(),
    energy: sim.energy,
    timeline: sim.timeline,
  };
}

// ground_first: drives as far as it can (to the enclosure wall), then morphs, hops over the
// wall and lands just behind it, and drives the rest: drive–morph–fly–land–drive.
const groundFirst = run(
  'ground_first',
  1,
  [
    { reason: 'planning: wp1_outside', segments: [toWp1] },
    {
      reason: 'planning: wp2_inside',
      segments: [
        { mode: 'ground', points: [[-2.5, 2.0, 0], [-1.4, 1.6, 0], [-0.4, 1.2, 0], [0.1, 1.0, 0]] },
        { mode: 'transition', points: [[0.1, 1.0, 0]], toAir: true },
        { mode: 'air', points: [[0.1, 1.0, 0], [0.1, 1.0, 1.5], [0.85, 1.0, 1.5], [0.85, 1.0, 0]] },
        { mode: 'transition', points: [[0.85, 1.0, 0]], toAir: false },
        { mode: 'ground', points: [[0.85, 1.0, 0], [1.2, 1.0, 0], [1.5, 1.0, 0]] },
      ],
    },
  ],
  0.003,
);

// energy_optimal: morphs right at wp1 and flies the whole way; a map update mid-flight makes
// it replan from the air (the last plan: air, a two-point landing transition — touch-down and
// morph — and a drive from the landing spot to the waypoint).
const eoLeg2 = [
  { mode: 'ground', points: [[-2.5, 2.0, 0], [-2.2, 1.9, 0]] },
  { mode: 'transition', points: [[-2.2, 1.9, 0]], toAir: true },
  { mode: 'air', points: [[-2.2, 1.9, 0], [-2.2, 1.9, 1.2], [-0.6, 1.5, 1.4]] },
];
const eoLeg3 = [
  { mode: 'air', points: [[-0.6, 1.5, 1.4], [0.6, 1.0, 1.6], [2.3, 0.0, 1.4], [2.3, 0.0, 0.3]] },
  { mode: 'transition', points: [[2.3, 0.0, 0.3], [2.3, 0.0, 0.0]], toAir: false },
  { mode: 'ground', points: [[2.3, 0.0, 0], [1.9, 0.6, 0], [1.5, 1.0, 0]] },
];
const energyOptimal = run(
  'energy_optimal',
  2,
  [
    { reason: 'planning: wp1_outside', segments: [toWp1] },
    {
      reason: 'planning: wp2_inside',
      segments: [...eoLeg2, { mode: 'air', points: [[-0.6, 1.5, 1.4], [1.5, 1.0, 1.4], [1.5, 1.0, 0]] }, { mode: 'transition', points: [[1.5, 1.0, 0]] }],
      execute: eoLeg2,
    },
    { reason: 'replan: map update (enclosure_north)', segments: eoLeg3 },
  ],
  0.004,
);

const data = {
  format: 1,
  title: 'morphnav demo — cast_arena',
  generated_by: 'morphnav 0.1 (hand-made sample)',
  runs: [groundFirst, energyOptimal],
};
await writeFile(out, `${JSON.stringify(data)}\n`);
const n = data.runs.map((r) => r.trajectory.t.length).join(', ');
console.log(`wrote ${out}: ${data.runs.length} runs, ${n} trajectory samples`);
