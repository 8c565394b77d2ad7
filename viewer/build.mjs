// Builds the page template: src/main.js and its imports (three.js, urdf-loader) bundled and
// minified by esbuild, inlined with src/style.css into src/index.html. `rsc view` replaces
// the data slot. Usage: node build.mjs OUT.html
import * as esbuild from 'esbuild';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT.html');
  process.exit(2);
}
const result = await esbuild.build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  write: false,
  legalComments: 'none',
  logLevel: 'warning',
});
const js = result.outputFiles[0].text;
if (/<\/script/i.test(js)) {
  console.error('build.mjs: the bundle contains </script and cannot be inlined');
  process.exit(1);
}
const css = readFileSync(join(here, 'src', 'style.css'), 'utf8');
let html = readFileSync(join(here, 'src', 'index.html'), 'utf8');
const put = (slot, text) => {
  if (!html.includes(slot)) throw new Error(`index.html has no ${slot}`);
  html = html.replace(slot, () => text);
};
put('/*RSC_STYLE*/', css);
put('/*RSC_SCRIPT*/', js);
writeFileSync(out, html);
