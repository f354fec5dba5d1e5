// Builds the viewer's bundle into dist/: index.html, viewer.js (three.js, uPlot and the viewer,
// one IIFE file that runs from file://) and viewer.css. `pourplan view` copies these three.
import { build } from 'esbuild';
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';

const here = new URL('.', import.meta.url).pathname;
mkdirSync(`${here}dist`, { recursive: true });
await build({
  entryPoints: [`${here}src/main.js`],
  bundle: true,
  format: 'iife',
  minify: true,
  target: ['chrome110', 'firefox110', 'safari16'],
  outfile: `${here}dist/viewer.js`,
  legalComments: 'eof',
  logLevel: 'warning',
});
copyFileSync(`${here}src/index.html`, `${here}dist/index.html`);
const css = readFileSync(`${here}node_modules/uplot/dist/uPlot.min.css`, 'utf8') + '\n' +
            readFileSync(`${here}src/style.css`, 'utf8');
writeFileSync(`${here}dist/viewer.css`, css);
console.log('viewer: wrote dist/index.html, dist/viewer.js, dist/viewer.css');
