// Renders a .glb written by `ekonte build` with three.js in headless Chromium
// at several times and from several views, one PNG each: the pictures to
// look at after a change to motion, cameras or the body (see README.md).
//
//   node benches/render/shot.mjs FILE.glb [--out DIR] [--times 0,1.5,3 | --count N]
//        [--views front,side,audience,feet,camera] [--size 640x360]
//
// three and playwright-core are read from $EKONTE_NODE_PREFIX/node_modules
// (default: target/node, where .ci/run installs its npm packages).
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');
const prefix = path.resolve(process.env.EKONTE_NODE_PREFIX || path.join(repo, 'target', 'node'));

function usage(message) {
  console.error(`error: ${message}\nusage: node benches/render/shot.mjs FILE.glb [--out DIR] [--times T,T… | --count N] [--views V,V…] [--size WxH]`);
  process.exit(2);
}

const args = process.argv.slice(2);
const options = { out: 'target/render', times: null, count: 5, views: ['front', 'side'], size: [640, 360] };
let file = null;
for (let i = 0; i < args.length; i++) {
  const a = args[i];
  const value = () => { if (i + 1 >= args.length) usage(`${a} needs a value`); return args[++i]; };
  if (a === '--out') options.out = value();
  else if (a === '--times') options.times = value().split(',').map(Number);
  else if (a === '--count') options.count = Number(value());
  else if (a === '--views') options.views = value().split(',');
  else if (a === '--size') options.size = value().split('x').map(Number);
  else if (a.startsWith('--')) usage(`unknown option ${a}`);
  else if (file === null) file = a;
  else usage(`one .glb at a time (got ${file} and ${a})`);
}
if (file === null) usage('give a .glb file');
if (!fs.existsSync(file)) usage(`cannot read ${file}`);
if (options.times && options.times.some(t => !Number.isFinite(t) || t < 0)) usage('--times takes seconds, 0 or more');
if (!(options.count >= 1)) usage('--count takes a number of at least 1');
if (options.size.length !== 2 || options.size.some(n => !(n >= 16 && n <= 4096))) usage('--size is WxH in pixels');
for (const dep of ['three', 'playwright-core']) {
  if (!fs.existsSync(path.join(prefix, 'node_modules', dep))) {
    usage(`${dep} not found under ${prefix}/node_modules: npm install --no-save --prefix ${prefix} three@0.170.0 playwright-core@1.66.0`);
  }
}
const { chromium } = createRequire(path.join(prefix, 'package.json'))('playwright-core');

// Serves the page, the npm modules and the model, nothing else.
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript' };
const modules = path.join(prefix, 'node_modules');
const server = http.createServer((request, response) => {
  const url = decodeURIComponent(request.url.split('?')[0]);
  let target = null;
  if (url === '/' || url === '/index.html') target = path.join(here, 'index.html');
  else if (url === '/model.glb') target = path.resolve(file);
  else if (url.startsWith('/node_modules/')) {
    const inside = path.join(prefix, url);
    if (inside.startsWith(modules + path.sep)) target = inside;
  }
  if (target === null) { response.writeHead(404); response.end(); return; }
  fs.readFile(target, (error, bytes) => {
    if (error) { response.writeHead(404); response.end(); return; }
    response.writeHead(200, { 'content-type': types[path.extname(target)] || 'application/octet-stream' });
    response.end(bytes);
  });
});
await new Promise(resolve => server.listen(0, '127.0.0.1', resolve));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: process.env.EKONTE_CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
});
let failed = false;
try {
  const [w, h] = options.size;
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  page.on('console', m => { if (m.type() === 'error') console.error('page:', m.text()); });
  const name = path.basename(file, path.extname(file));
  await page.goto(`http://127.0.0.1:${port}/index.html?f=/model.glb&w=${w}&h=${h}&name=${encodeURIComponent(name)}`);
  await page.waitForFunction(() => window.ekReady || window.ekError, null, { timeout: 60000 });
  const error = await page.evaluate(() => window.ekError);
  if (error) throw new Error(`three.js cannot load ${file}: ${error}`);
  const { duration } = await page.evaluate(() => window.ekReady);
  const times = options.times
    || Array.from({ length: options.count }, (_, i) => options.count === 1 ? 0 : duration * i / (options.count - 1));
  fs.mkdirSync(options.out, { recursive: true });
  for (const t of times) {
    for (const view of options.views) {
      const info = await page.evaluate(([t, v]) => window.ekRender(t, v), [Math.min(t, duration), view]);
      const png = path.join(options.out, `${name}_${t.toFixed(2)}s_${view}.png`);
      await page.screenshot({ path: png });
      const [min, max] = info.box;
      console.log(`${png}  bodies y ${min[1].toFixed(3)}..${max[1].toFixed(3)} m`);
    }
  }
} catch (e) {
  console.error(`error: ${e.message}`);
  failed = true;
} finally {
  await browser.close();
  server.close();
}
process.exit(failed ? 1 : 0);
