// Bundles the report page: src/main.js -> OUTDIR/report.js (IIFE, minified) and
// OUTDIR/report.css (uPlot's CSS + ours). The C++ build inlines both into report.html.
//
//   node build.mjs [--outdir DIR]      (DIR relative to the current directory; default: dist
//                                       next to this file)
import { mkdir, readFile, stat } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import * as esbuild from 'esbuild';

const here = path.dirname(fileURLToPath(import.meta.url));

function parseArgs(argv) {
  let outdir = path.join(here, 'dist');
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--outdir' && i + 1 < argv.length) outdir = path.resolve(argv[++i]);
    else if (a.startsWith('--outdir=')) outdir = path.resolve(a.slice('--outdir='.length));
    else {
      console.error(`usage: node build.mjs [--outdir DIR]   (unknown argument: ${a})`);
      process.exit(2);
    }
  }
  return { outdir };
}

const { outdir } = parseArgs(process.argv.slice(2));
await mkdir(outdir, { recursive: true });

await esbuild.build({
  absWorkingDir: here, // resolve src/ and node_modules/ from here, whatever the cwd
  entryPoints: { report: 'src/main.js' },
  outdir,
  bundle: true,
  format: 'iife',
  minify: true,
  target: ['es2020'],
  legalComments: 'eof', // keep the three.js / uPlot licence notices
  logLevel: 'warning',
});

const js = path.join(outdir, 'report.js');
const css = path.join(outdir, 'report.css');

// Both files are inlined into <script>/<style> elements: a closing tag inside would end the
// element early and break the page.
const checks = [
  [js, /<\/script/i, '</script'],
  [js, /<!--/, '<!--'],
  [css, /<\/style/i, '</style'],
];
for (const [file, re, what] of checks) {
  const text = await readFile(file, 'utf8');
  if (re.test(text)) {
    console.error(`build.mjs: ${path.basename(file)} contains "${what}", which would break the inlined report`);
    process.exit(1);
  }
}

for (const f of [js, css]) {
  const { size } = await stat(f);
  console.log(`${path.relative(process.cwd(), f) || f}  ${(size / 1024).toFixed(1)} KiB (${size} bytes)`);
}
