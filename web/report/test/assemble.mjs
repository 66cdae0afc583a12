// Builds report.html from a DATA json file and the bundle exactly as the C++ side
// (src/stack/run_report.cpp) does:
//   <!doctype html>…<title>TITLE</title><style>CSS</style>…<div id="app"></div>
//   <script>window.MORPHNAV_REPORT = DATA;</script><script>JS</script></body></html>
// with `</` escaped as `<\/` in the DATA text so it cannot close the <script> element.
//
//   node test/assemble.mjs DATA.json OUT.html [--dist DIR]   (DIR default: ../dist)
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
let dist = path.join(here, '..', 'dist');
const distAt = args.indexOf('--dist');
if (distAt >= 0) {
  dist = path.resolve(args[distAt + 1] ?? '');
  args.splice(distAt, 2);
}
if (args.length !== 2) {
  console.error('usage: node test/assemble.mjs DATA.json OUT.html [--dist DIR]');
  process.exit(2);
}
const [dataPath, outPath] = args;

const dataText = (await readFile(dataPath, 'utf8')).trim();
const data = JSON.parse(dataText); // fail early on invalid JSON; the text itself is inlined
const css = await readFile(path.join(dist, 'report.css'), 'utf8');
const js = await readFile(path.join(dist, 'report.js'), 'utf8');

const escapeHtml = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
const title = escapeHtml(typeof data?.title === 'string' ? data.title : 'morphnav report');
const dataJs = dataText.replaceAll('</', '<\\/');

const html =
  `<!doctype html><html><head><meta charset="utf-8"><title>${title}</title><style>${css}</style></head>` +
  `<body><div id="app"></div><script>window.MORPHNAV_REPORT = ${dataJs};</script><script>${js}</script></body></html>`;

await mkdir(path.dirname(path.resolve(outPath)), { recursive: true });
await writeFile(outPath, html);
console.log(`wrote ${outPath} (${(html.length / 1024).toFixed(1)} KiB)`);
