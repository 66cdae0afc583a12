// Loads a report.html in headless Chromium (software WebGL) and checks what it shows against
// the data it carries (window.MORPHNAV_REPORT). One line per check; exit 1 if any failed.
//
//   node test/browser_test.mjs REPORT.html [--screenshot OUT.png]
//   CHROMIUM=/path/to/chromium overrides /usr/bin/chromium.
import path from 'node:path';
import { pathToFileURL } from 'node:url';

import { chromium } from 'playwright-core';

const COLORS = {
  ground: '#1f77b4',
  air: '#d62728',
  transition: '#2ca02c',
  trajectory: '#ff7f0e',
};
const TOLERANCE = 3; // per channel
const MIN_PIXELS = 50;

function parseArgs(argv) {
  const args = { report: null, screenshot: null };
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === '--screenshot') args.screenshot = argv[++i];
    else if (!args.report) args.report = argv[i];
    else args.report = null;
  }
  if (!args.report || args.screenshot === undefined) {
    console.error('usage: node test/browser_test.mjs REPORT.html [--screenshot OUT.png]');
    process.exit(2);
  }
  return args;
}

const results = [];
function check(name, ok, detail = '') {
  results.push({ name, ok });
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? ` — ${detail}` : ''}`);
}

const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
const len = (v) => (Array.isArray(v) ? v.length : 0);

/** What the page must show for a run, derived from the raw data (DATA_FORMAT.md). */
function expected(run) {
  const n = len(run?.trajectory?.t);
  const hasEst = len(run?.estimate?.t) > 0;
  const est = hasEst ? ['estimate'] : [];
  const pose = ['t', 'truth', ...est, 'ref', 'ref+tol', 'ref-tol'];
  const plots = [
    { name: 'x', series: pose },
    { name: 'y', series: pose },
    { name: 'z', series: pose },
    { name: 'yaw', series: ['t', 'truth', ...est] },
    { name: 'energy', series: ['t', 'energy_j'] },
    { name: 'power', series: ['t', 'power_w'] },
  ].map((p) => ({ ...p, points: n }));

  // Colours in the 3D view: the modes of the plans drawn bold — the last plan of each goal
  // (DATA_FORMAT.md) — and the trajectory once it is a line.
  const plans = (Array.isArray(run?.plans) ? run.plans : []).filter((p) => (p?.segments ?? []).some((s) => len(s?.points) > 0));
  const lastByGoal = new Map();
  for (const p of plans) lastByGoal.set(typeof p?.goal === 'number' ? p.goal : -1, p);
  const modes = new Set([...lastByGoal.values()].flatMap((p) => (p?.segments ?? []).filter((s) => len(s?.points) > 0).map((s) => s.mode)));
  const colors = Object.keys(COLORS).filter((k) => (k === 'trajectory' ? n >= 2 : modes.has(k)));
  return { plots, colors, timeline: len(run?.timeline) };
}

/** In the page: decode the canvas via toDataURL and count pixels near each colour. */
async function canvasPixels(page, canvasId, colors, tol) {
  return page.evaluate(
    async ({ canvasId, colors, tol }) => {
      const canvas = document.getElementById(canvasId);
      if (!canvas) return { error: `no element #${canvasId}` };
      const img = new Image();
      img.src = canvas.toDataURL('image/png');
      await img.decode();
      const c2 = document.createElement('canvas');
      c2.width = img.width;
      c2.height = img.height;
      const ctx = c2.getContext('2d', { willReadFrequently: true });
      ctx.drawImage(img, 0, 0);
      const { data } = ctx.getImageData(0, 0, c2.width, c2.height);
      const targets = Object.entries(colors).map(([k, hex]) => [k, [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16))]);
      const counts = Object.fromEntries(targets.map(([k]) => [k, 0]));
      const distinct = new Set();
      for (let i = 0; i < data.length; i += 4) {
        const r = data[i];
        const g = data[i + 1];
        const b = data[i + 2];
        if (distinct.size < 1000) distinct.add((r << 16) | (g << 8) | b);
        for (const [k, [tr, tg, tb]] of targets) {
          if (Math.abs(r - tr) <= tol && Math.abs(g - tg) <= tol && Math.abs(b - tb) <= tol) counts[k]++;
        }
      }
      return { width: c2.width, height: c2.height, distinct: distinct.size, counts };
    },
    { canvasId, colors, tol },
  );
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const launchArgs = [
    '--use-angle=swiftshader', // software WebGL: no GPU on CI machines
    '--enable-unsafe-swiftshader', // newer Chromium refuses SwiftShader WebGL without it
    '--ignore-gpu-blocklist',
    '--enable-webgl',
  ];
  if (typeof process.getuid === 'function' && process.getuid() === 0) launchArgs.push('--no-sandbox'); // Chromium's sandbox refuses root
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: launchArgs,
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1600, height: 1000 }, deviceScaleFactor: 1 });
    const consoleErrors = [];
    const pageErrors = [];
    const requests = [];
    page.on('console', (m) => {
      if (m.type() === 'error') consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => pageErrors.push(String(e?.stack ?? e)));
    page.on('request', (r) => {
      const u = r.url();
      if (!u.startsWith('file:') && !u.startsWith('data:') && !u.startsWith('blob:')) requests.push(u);
    });

    const url = pathToFileURL(path.resolve(args.report)).href;
    await page.goto(url, { waitUntil: 'load' });
    try {
      await page.waitForFunction(() => window.__morphnavReport?.ready === true, null, { timeout: 30000 });
      check('page ready', true);
    } catch {
      check('page ready', false, 'window.__morphnavReport.ready not set within 30 s');
    }
    // Let ResizeObserver callbacks and any late errors happen before judging.
    await page.waitForTimeout(300);

    const { data, exposed, dom } = await page.evaluate(() => ({
      data: window.MORPHNAV_REPORT ?? null,
      exposed: window.__morphnavReport ?? null,
      dom: [...document.querySelectorAll('article.run')].map((a) => ({
        id: a.id,
        rows: a.querySelectorAll('details.transitions tbody tr').length,
        ticks: a.querySelectorAll('.tl-tick').length,
      })),
    }));
    const runs = Array.isArray(data?.runs) ? data.runs : [];
    check('data present', runs.length > 0, `${runs.length} run(s) in window.MORPHNAV_REPORT`);
    check('one exposed entry per run', len(exposed?.runs) === runs.length, `${len(exposed?.runs)} exposed, ${runs.length} in data`);
    check('one column per run', dom.length === runs.length, `${dom.length} article.run elements`);

    for (let i = 0; i < runs.length; i++) {
      const label = `run ${i} (${runs[i]?.policy ?? '?'})`;
      const exp = expected(runs[i]);
      const got = exposed?.runs?.[i] ?? {};

      // 3D view
      const canvasId = got.canvas;
      if (!canvasId) check(`${label}: 3D canvas`, false, 'no canvas id exposed');
      else {
        const px = await canvasPixels(page, canvasId, COLORS, TOLERANCE);
        if (px.error) check(`${label}: 3D canvas`, false, px.error);
        else {
          check(`${label}: 3D canvas #${canvasId} not blank`, px.distinct > 1, `${px.width}x${px.height}, ${px.distinct >= 1000 ? '1000+' : px.distinct} distinct colours`);
          for (const k of exp.colors) {
            check(`${label}: ${k} ${COLORS[k]} in 3D view`, px.counts[k] >= MIN_PIXELS, `${px.counts[k]} pixels within ±${TOLERANCE} (need ${MIN_PIXELS})`);
          }
          const absent = Object.keys(COLORS).filter((k) => !exp.colors.includes(k));
          if (absent.length) console.log(`     (not expected in this run, not checked: ${absent.join(', ')})`);
        }
      }

      // plots
      const plots = Array.isArray(got.plots) ? got.plots : [];
      check(`${label}: plots`, same(plots.map((p) => p.name), exp.plots.map((p) => p.name)), `[${plots.map((p) => p.name).join(', ')}]`);
      for (const ep of exp.plots) {
        const gp = plots.find((p) => p.name === ep.name);
        if (!gp) continue; // reported by the check above
        const ok = same(gp.series, ep.series) && gp.points === ep.points;
        const detail = `series [${(gp.series ?? []).join(', ')}], ${gp.points} points` + (ok ? '' : `; expected [${ep.series.join(', ')}], ${ep.points} points`);
        check(`${label}: plot ${ep.name}`, ok, detail);
      }

      // timeline
      const d = dom[i] ?? { rows: -1, ticks: -1 };
      check(
        `${label}: timeline entries`,
        d.rows === exp.timeline && d.ticks === exp.timeline && got.timelineEntries === exp.timeline,
        `${d.rows} table rows, ${d.ticks} ticks, expected ${exp.timeline}`,
      );
    }

    if (args.screenshot) {
      await page.screenshot({ path: args.screenshot, fullPage: true });
      console.log(`     screenshot: ${args.screenshot}`);
    }
    // Judged last, so errors from everything above count.
    check('no console errors', consoleErrors.length === 0, consoleErrors.slice(0, 5).join(' | '));
    check('no page errors', pageErrors.length === 0, pageErrors.slice(0, 3).join(' | '));
    check('nothing fetched from the network', requests.length === 0, requests.slice(0, 5).join(' '));
  } finally {
    await browser.close();
  }

  const failed = results.filter((r) => !r.ok);
  console.log(`${results.length - failed.length} passed, ${failed.length} failed`);
  if (failed.length) {
    console.error(`browser_test: FAILED: ${failed.map((f) => f.name).join('; ')}`);
    process.exit(1);
  }
}

main().catch((err) => {
  console.error(`browser_test: error: ${err?.stack ?? err}`);
  process.exit(1);
});
