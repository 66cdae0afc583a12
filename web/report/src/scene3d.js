// The 3D view of one run: world, map, roadmap, plans, trajectory, estimate, goals.
//
// Paths are drawn as an overlay (no depth test, drawn after the world in a fixed order) so that
// they stay readable through the semi-transparent walls and the map points, and so that their
// pixels are exactly the contract colours (unlit, opacity 1, no tone mapping) — the browser
// test checks for those pixels. Line2 gives lines a width in screen pixels, which plain
// THREE.Line (always 1 px) cannot.

import {
  BoxGeometry,
  BufferGeometry,
  Color,
  ConeGeometry,
  EdgesGeometry,
  Float32BufferAttribute,
  GridHelper,
  Group,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  NoToneMapping,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
  SphereGeometry,
  SRGBColorSpace,
  TorusGeometry,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';

import { ESTIMATE_COLOR, GOAL_COLOR, MODE_COLORS, TRAJECTORY_COLOR, modeColor } from './colors.js';
import { el } from './data.js';

const HEIGHT = 520; // css px of the canvas
const BACKGROUND = '#fafafa';

// Draw order of the overlay (later = on top). The thin trajectory lies on top of the wide plan
// line, so where the robot follows its plan both stay visible (orange core, mode-coloured rim).
// Goals go below the plan: a ring around the end of a path must not hide the path's colour.
const ORDER = { goals: 5, earlierPlans: 10, plan: 20, estimate: 40, trajectory: 50 };
const WIDTH_PX = { earlierPlans: 2, plan: 9, estimate: 2, trajectory: 3 };
const MIN_MARKER_PX = 6;

/** Make a material part of the overlay: sorted by renderOrder after the world, no depth. */
function overlay(material, opacity = 1) {
  material.transparent = true; // transparent objects are drawn after opaque ones, by renderOrder
  material.opacity = opacity;
  material.depthTest = false;
  material.depthWrite = false;
  return material;
}

function polyline(points, color, widthPx, order, opacity = 1) {
  const geom = new LineGeometry();
  geom.setPositions(points.flat());
  const mat = overlay(new LineMaterial({ color: new Color(color), linewidth: widthPx, worldUnits: false }), opacity);
  const line = new Line2(geom, mat);
  line.renderOrder = order;
  return line;
}

function sphere(p, radius, color, order) {
  const m = new Mesh(new SphereGeometry(radius, 20, 14), overlay(new MeshBasicMaterial({ color: new Color(color) })));
  m.position.set(...p);
  m.renderOrder = order;
  return minScreenSize(m, radius, MIN_MARKER_PX);
}

/**
 * Markers are sized in metres, but never drawn smaller than `minPx` pixels in radius: a morph
 * point must stay visible in a large world (keepMarkerSizes rescales them before each render).
 */
function minScreenSize(obj, radius, minPx) {
  obj.userData.minSize = { radius, minPx };
  return obj;
}

const _markerPos = new Vector3();
function keepMarkerSizes(scene, camera, heightPx) {
  const k = (2 * Math.tan((camera.fov * Math.PI) / 360)) / heightPx; // metres per pixel at distance 1
  scene.updateMatrixWorld(); // world positions are valid before the first render too
  scene.traverse((o) => {
    const ms = o.userData.minSize;
    if (!ms) return;
    const metresPerPx = k * camera.position.distanceTo(o.getWorldPosition(_markerPos));
    o.scale.setScalar(Math.max(1, (ms.minPx * metresPerPx) / ms.radius));
  });
}

/** Polylines of a column-wise pose series, split where a sample is missing. */
function seriesPolylines(s) {
  const lines = [];
  let cur = [];
  for (let i = 0; i < s.n; i++) {
    if (s.x[i] === null || s.y[i] === null || s.z[i] === null) {
      if (cur.length) lines.push(cur);
      cur = [];
    } else cur.push([s.x[i], s.y[i], s.z[i]]);
  }
  if (cur.length) lines.push(cur);
  return lines;
}

/** Extent of a list of points, or null (loops: spreading 100k points into Math.min overflows). */
function extent(pts) {
  if (!pts.length) return null;
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (const p of pts)
    for (let k = 0; k < 3; k++) {
      min[k] = Math.min(min[k], p[k]);
      max[k] = Math.max(max[k], p[k]);
    }
  return { min, max };
}

/**
 * Bounds to frame: the world bounds, but only up to the top of what is in them (an empty
 * ceiling would waste half the view); without world bounds, whatever there is to show.
 */
function frameBounds(run) {
  const content = extent([
    ...run.world.solids.flatMap((s) => [s.center, [s.center[0], s.center[1], s.center[2] + s.size[2] / 2]]),
    ...run.goals.map((g) => g.position),
    ...run.plans.flatMap((p) => p.segments.flatMap((s) => s.points)),
    ...seriesPolylines(run.traj).flat(),
  ]);
  const wb = run.world.bounds;
  if (wb) {
    const top = content ? Math.min(Math.max(content.max[2] + 0.3, wb.min[2] + 1), wb.max[2]) : wb.max[2];
    return { min: wb.min, max: [wb.max[0], wb.max[1], Math.max(top, wb.min[2] + 0.1)] };
  }
  if (!content) return { min: [-5, -5, 0], max: [5, 5, 3] };
  return { min: content.min.map((v) => v - 1), max: content.max.map((v) => v + 1) };
}

function buildWorld(run) {
  const g = new Group();
  const face = new MeshBasicMaterial({ color: 0x9aa0a6, transparent: true, opacity: 0.28, depthWrite: false });
  const edge = new LineBasicMaterial({ color: 0x5f6368 });
  for (const s of run.world.solids) {
    const box = new BoxGeometry(...s.size);
    const mesh = new Mesh(box, face);
    const lines = new LineSegments(new EdgesGeometry(box), edge);
    for (const o of [mesh, lines]) {
      o.position.set(...s.center);
      o.rotation.z = s.yaw;
      g.add(o);
    }
  }
  return g;
}

function buildGrid(b) {
  const span = Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1], 1);
  const step = span > 60 ? 10 : span > 12 ? 2 : 1; // keep about 6–30 cells
  const size = Math.ceil(span / step) * step;
  const grid = new GridHelper(size, size / step, 0xb0b0b0, 0xdddddd);
  grid.rotation.x = Math.PI / 2; // GridHelper lies in XZ; the map frame is z-up
  grid.position.set((b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, b.min[2]);
  grid.material.depthWrite = false; // ground paths lie exactly on it
  grid.renderOrder = -1;
  return grid;
}

function buildOccupancy(occ) {
  const geom = new BufferGeometry();
  geom.setAttribute('position', new Float32BufferAttribute(occ.points.flat(), 3));
  // Fixed 2 px points: a subsampled voxel map reads as a light shading, not as blobs.
  return new Points(geom, new PointsMaterial({ color: 0x8a8a8a, size: 2, sizeAttenuation: false }));
}

function buildRoadmap(rm) {
  const pos = [];
  const col = [];
  const layerColor = [new Color('#9bb7d4'), new Color('#e3a5a5'), new Color('#a8d5a8')]; // ground, air, between
  for (const [i, j] of rm.edges) {
    const a = rm.nodes[i];
    const b = rm.nodes[j];
    if (!a || !b) continue;
    const c = a[3] !== b[3] ? layerColor[2] : layerColor[a[3] === 1 ? 1 : 0];
    pos.push(a[0], a[1], a[2], b[0], b[1], b[2]);
    col.push(c.r, c.g, c.b, c.r, c.g, c.b);
  }
  const geom = new BufferGeometry();
  geom.setAttribute('position', new Float32BufferAttribute(pos, 3));
  geom.setAttribute('color', new Float32BufferAttribute(col, 3));
  return new LineSegments(geom, new LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.7 }));
}

/**
 * One plan: a Line2 per segment of 2+ points. Transition segments (morphs) also get a sphere
 * at each end: they are usually a single point or very short, and they matter most.
 */
function buildPlan(plan, { widthPx, order, opacity, pointRadius }) {
  const g = new Group();
  for (const s of plan.segments) {
    const color = modeColor(s.mode);
    if (s.points.length >= 2) g.add(polyline(s.points, color, widthPx, order, opacity));
    const ends = s.mode === 'transition' || s.points.length === 1 ? [s.points[0], s.points[s.points.length - 1]] : [];
    for (const p of new Set(ends)) {
      if (!p) continue;
      const m = sphere(p, pointRadius, color, order + 5);
      m.material.opacity = opacity;
      g.add(m);
    }
  }
  return g;
}

function buildGoals(goals, r) {
  const g = new Group();
  for (const goal of goals) {
    const mat = overlay(new MeshBasicMaterial({ color: new Color(GOAL_COLOR) }));
    const marker = new Group(); // scaled as one, about the goal position
    marker.position.set(...goal.position);
    marker.add(new Mesh(new TorusGeometry(r * 1.6, r * 0.2, 8, 32), mat));
    // A cone above the goal, tip down, like a map pin; wireframe when the goal was not reached.
    const coneMat = goal.reached ? mat : overlay(new MeshBasicMaterial({ color: new Color(GOAL_COLOR), wireframe: true }));
    const cone = new Mesh(new ConeGeometry(r * 0.6, r * 2, 16), coneMat);
    cone.rotation.x = -Math.PI / 2; // the cone's axis is +y; turn it to point down -z
    cone.position.z = r * 2.5;
    marker.add(cone);
    marker.traverse((o) => (o.renderOrder = ORDER.goals));
    g.add(minScreenSize(marker, r * 1.6, MIN_MARKER_PX * 1.5));
  }
  return g;
}

/**
 * Place the camera on the line center + k * viewDir at the smallest distance k at which all
 * eight corners of the bounds box are inside the view (tighter than a bounding sphere).
 */
function fitCamera(camera, b, center, viewDir, margin = 1.04) {
  const tanV = Math.tan((camera.fov * Math.PI) / 360);
  const tanH = tanV * camera.aspect;
  // Camera axes for looking along -viewDir with z up.
  const back = viewDir.clone();
  const right = new Vector3().crossVectors(camera.up, back).normalize();
  const up = new Vector3().crossVectors(back, right);
  let dist = 0;
  for (const cx of [b.min[0], b.max[0]])
    for (const cy of [b.min[1], b.max[1]])
      for (const cz of [b.min[2], b.max[2]]) {
        const d = new Vector3(cx, cy, cz).sub(center);
        const along = d.dot(back); // towards the camera
        dist = Math.max(dist, along + Math.abs(d.dot(right)) / tanH, along + Math.abs(d.dot(up)) / tanV);
      }
  camera.position.copy(center).addScaledVector(viewDir, dist * margin);
  camera.lookAt(center);
}

function toggle(label, checked, disabled, onChange) {
  const input = el('input', { type: 'checkbox', checked: checked && !disabled, disabled });
  input.addEventListener('change', () => onChange(input.checked));
  return el('label', { class: disabled ? 'disabled' : null }, input, ` ${label}`);
}

function legend() {
  const item = (color, text) => el('span', { class: 'legend-item' }, el('i', { style: { background: color } }), text);
  return el(
    'div',
    { class: 'legend' },
    item(MODE_COLORS.ground, 'plan: ground'),
    item(MODE_COLORS.air, 'plan: air'),
    item(MODE_COLORS.transition, 'plan: transition'),
    item(TRAJECTORY_COLOR, 'trajectory'),
    item(ESTIMATE_COLOR, 'estimate'),
    item(GOAL_COLOR, 'goal'),
  );
}

/**
 * Build the 3D view into `container` and render it once, synchronously.
 * Returns { canvasId } or throws when WebGL is not available.
 */
export function createScene(container, run, index) {
  const canvasId = `scene-${index}`;
  const wrap = el('div', { class: 'scene' });
  const controlsBar = el('div', { class: 'scene-toggles' });
  container.append(wrap, legend());

  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  // Unlit materials + sRGB output + no tone mapping: a pixel shows a material's colour exactly.
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.toneMapping = NoToneMapping;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(new Color(BACKGROUND), 1);
  renderer.domElement.id = canvasId;
  wrap.append(renderer.domElement, controlsBar);

  const b = frameBounds(run);
  const center = new Vector3(...b.min).add(new Vector3(...b.max)).multiplyScalar(0.5);
  const diag = Math.max(new Vector3(...b.max).sub(new Vector3(...b.min)).length(), 1);
  // Marker sizes follow the world size, so on screen they are about the same for any world.
  const pointRadius = diag * 0.012; // spheres at morph points
  const goalSize = diag * 0.015;

  const scene = new Scene();
  scene.add(buildGrid(b), buildWorld(run));

  const occupancy = run.occupancy?.points.length ? buildOccupancy(run.occupancy) : null;
  if (occupancy) scene.add(occupancy);

  const roadmap = run.roadmap?.edges.length ? buildRoadmap(run.roadmap) : null;
  if (roadmap) {
    roadmap.visible = false; // dense; off by default
    scene.add(roadmap);
  }

  const plans = run.plans.filter((p) => p.segments.some((s) => s.points.length));
  // Bold: the plan each goal was finished with (what the robot executed); faint: plans that a
  // re-plan replaced. Plans without a goal index count as one goal.
  const executed = executedPlans(plans);
  const earlier = new Group();
  for (const p of plans.filter((p) => !executed.includes(p))) {
    earlier.add(buildPlan(p, { widthPx: WIDTH_PX.earlierPlans, order: ORDER.earlierPlans, opacity: 0.3, pointRadius: pointRadius * 0.6 }));
  }
  scene.add(earlier);
  for (const p of executed) {
    scene.add(buildPlan(p, { widthPx: WIDTH_PX.plan, order: ORDER.plan, opacity: 1, pointRadius }));
  }

  const estimate = new Group();
  if (run.est) {
    for (const pl of seriesPolylines(run.est)) {
      if (pl.length >= 2) estimate.add(polyline(pl, ESTIMATE_COLOR, WIDTH_PX.estimate, ORDER.estimate));
    }
  }
  scene.add(estimate);

  for (const pl of seriesPolylines(run.traj)) {
    if (pl.length >= 2) scene.add(polyline(pl, TRAJECTORY_COLOR, WIDTH_PX.trajectory, ORDER.trajectory));
  }
  scene.add(buildGoals(run.goals, goalSize));

  const camera = new PerspectiveCamera(45, 1, diag / 200, diag * 20);
  camera.up.set(0, 0, 1); // before OrbitControls, which orbits about camera.up
  // Looking from the south-west, well above: shows the ground paths and the flight altitude.
  const viewDir = new Vector3(-0.35, -1.0, 1.2).normalize();
  const frame = () => fitCamera(camera, b, center, viewDir);
  frame();

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();

  // Render on demand only (no animation loop): idle reports cost no CPU.
  const render = () => {
    keepMarkerSizes(scene, camera, HEIGHT);
    renderer.render(scene, camera);
  };
  controls.addEventListener('change', render);

  // Refit the camera on resize until the user has moved it; after that keep their view.
  let userMoved = false;
  controls.addEventListener('start', () => (userMoved = true));
  const resize = () => {
    const w = Math.max(wrap.clientWidth, 200);
    renderer.setSize(w, HEIGHT);
    camera.aspect = w / HEIGHT;
    camera.updateProjectionMatrix();
    if (!userMoved) {
      frame();
      controls.update();
    }
    render();
  };
  new ResizeObserver(resize).observe(wrap);

  const set = (o) => (v) => {
    o.visible = v;
    render();
  };
  controlsBar.append(
    toggle('roadmap', false, !roadmap, roadmap ? set(roadmap) : () => {}),
    toggle('earlier plans', true, earlier.children.length === 0, set(earlier)),
    toggle('estimate', true, estimate.children.length === 0, set(estimate)),
    toggle('map points', true, !occupancy, occupancy ? set(occupancy) : () => {}),
  );
  const reset = el('button', { type: 'button', title: 'reset the camera' }, 'reset view');
  reset.addEventListener('click', () => {
    userMoved = false;
    resize();
  });
  controlsBar.append(reset);

  const nothing = !run.world.solids.length && !occupancy && !plans.length && run.traj.n < 2 && !run.goals.length;
  if (nothing) wrap.append(el('div', { class: 'scene-note' }, 'nothing to show: no world, map, plan or trajectory'));

  resize(); // sizes the canvas and renders once, synchronously
  return { canvasId };
}

/** The last plan of each goal, in goal order (DATA_FORMAT.md: plans[].goal). */
export function executedPlans(plans) {
  const lastByGoal = new Map();
  for (const p of plans) lastByGoal.set(p.goal ?? -1, p);
  return [...lastByGoal.values()];
}
