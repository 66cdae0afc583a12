// Entry of the report page: reads window.MORPHNAV_REPORT (DATA_FORMAT.md), renders one
// column per run and then sets window.__morphnavReport for the browser test.

// CSS goes to report.css: uPlot's first, ours after it so ours wins.
import 'uplot/dist/uPlot.min.css';
import './style.css';

import { createEnergyBars } from './energy.js';
import { DASH, el, fmt, fmtEnergy, normaliseReport, sumModes } from './data.js';
import { createPlots } from './plots.js';
import { createScene } from './scene3d.js';
import { createTimeline } from './timeline.js';

function header(run, index) {
  const ok = run.outcome === 'success';
  const field = (name, value, cls) => [el('dt', {}, name), el('dd', { class: cls }, value ?? DASH)];
  const goals = run.goals.length
    ? run.goals.map((g) => `${g.name} ${g.reached ? '✓' : '✗'} (${g.position.map((v) => v.toFixed(2)).join(', ')})`).join('; ')
    : DASH;
  return el(
    'header',
    { class: 'run-header' },
    el('h2', {}, run.policy ?? `run ${index + 1}`),
    el(
      'dl',
      {},
      field('scenario', run.scenario),
      field('outcome', run.outcome, ok ? 'ok' : 'bad'),
      field('perception / map', `${run.perception ?? DASH} / ${run.map ?? DASH}`),
      field('sim time', fmt(run.simTime, 1, 's')),
      field('collisions', run.collisions === null ? DASH : String(run.collisions), run.collisions ? 'bad' : null),
      field(
        'energy',
        `predicted ${fmtEnergy(sumModes(run.energy?.predicted))} / measured ${fmtEnergy(sumModes(run.energy?.measured))}`,
      ),
      field('goals', goals),
    ),
  );
}

/** A section that reports its own failure instead of taking the rest of the page with it. */
function section(parent, title, build) {
  const box = el('section', {}, title ? el('h3', {}, title) : null);
  parent.append(box);
  try {
    return build(box);
  } catch (err) {
    console.error(`morphnav report: ${title || 'section'} failed:`, err);
    box.append(el('p', { class: 'error' }, `could not render: ${err?.message ?? err}`));
    return null;
  }
}

function renderRun(parent, run, index) {
  const col = el('article', { class: 'run', id: `run-${index}` }, header(run, index));
  parent.append(col);
  const scene = section(col, '3D view', (box) => createScene(box, run, index));
  const plots = section(col, 'Pose, reference and energy over time', (box) => createPlots(box, run, index)) ?? [];
  section(col, null, (box) => createEnergyBars(box, run));
  const timelineEntries = section(col, null, (box) => createTimeline(box, run)) ?? 0;
  return { plots, canvas: scene?.canvasId ?? null, timelineEntries };
}

function main() {
  const data = normaliseReport(window.MORPHNAV_REPORT);
  const app = document.getElementById('app') ?? document.body.appendChild(el('div', { id: 'app' }));
  document.title = data.title;
  app.append(
    el(
      'header',
      { class: 'page-header' },
      el('h1', {}, data.title),
      el('p', {}, `${data.runs.length} run${data.runs.length === 1 ? '' : 's'}${data.generatedBy ? ` · ${data.generatedBy}` : ''}`),
    ),
  );
  const runs = el('main', { class: `runs runs-${Math.min(data.runs.length, 2)}` });
  app.append(runs);
  if (!data.runs.length) runs.append(el('p', { class: 'empty' }, 'This report has no runs.'));

  const exposed = data.runs.map((run, i) => renderRun(runs, run, i));
  // Everything above rendered synchronously (each 3D view once), so tests may look now.
  window.__morphnavReport = { ready: true, runs: exposed };
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', main);
else main();
