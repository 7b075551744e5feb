// A picture of a plan's HTML page as a browser shows it on opening: Debian's Chromium, headless
// (WebGL through SwiftShader), driven by playwright-core from web/node_modules. Makes the README's
// picture from the page scripts/demo.sh writes:
//
//   node scripts/page-screenshot.mjs build/demo/plan.html docs/images/plan_page.png \
//       [--width 960] [--height 600] [--chromium /usr/bin/chromium]
//
// Waits until the page says it has drawn (body[data-ready="1"]); fails on a page error or on a
// request that leaves the file (the page must fetch nothing).
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

function option(name, fallback) {
  const i = process.argv.indexOf('--' + name);
  return i < 0 ? fallback : process.argv[i + 1];
}
const [html, out] = process.argv.slice(2).filter((a, i, all) => !a.startsWith('--') && !(all[i - 1] || '').startsWith('--'));
if (!html || !out) {
  console.error('usage: node scripts/page-screenshot.mjs PAGE.html OUT.png [--width W] [--height H] [--chromium PATH]');
  process.exit(2);
}
const source = path.dirname(path.dirname(fileURLToPath(import.meta.url)));
const { chromium } = createRequire(path.join(source, 'web', 'package.json'))('playwright-core');

const browser = await chromium.launch({
  executablePath: option('chromium', '/usr/bin/chromium'),
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run'],
});
let failed = '';
try {
  const viewport = { width: Number(option('width', 960)), height: Number(option('height', 600)) };
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  await context.route('**/*', route => {
    const url = route.request().url();
    if (url.startsWith('file:')) return route.continue();
    failed = 'the page requested ' + url;
    return route.abort();
  });
  const page = await context.newPage();
  page.on('pageerror', e => { failed = 'page error: ' + e.message; });
  await page.goto(pathToFileURL(path.resolve(html)).href);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  await page.screenshot({ path: out });
} finally {
  await browser.close();
}
if (failed) {
  console.error('page-screenshot: ' + failed);
  process.exit(1);
}
console.log(`page-screenshot: wrote ${out}`);
