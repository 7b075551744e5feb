// The HTML plan page in a real browser: Debian's Chromium (headless, WebGL through SwiftShader)
// driven by playwright-core from web/node_modules (web/package-lock.json pins it).
//
//   node plan_page_browser_test.mjs --cli build/client/setup-planner --source . --out DIR
//          [--chromium /usr/bin/chromium] [--screenshot FILE]
//
// Plans a bundled part with `plan --html --json`, opens the page from file:// and checks: no page
// error and no request leaving the file; the face count in the page equals the plan's, group by
// group; looking down each setup's tool axis, that setup's colour dominates the canvas and the
// camera's axes are the rows of the JSON's rotation; the view changes with the buttons, a drag and
// the wheel; a setup's toggle removes its colour; hovering a face of a setup names that face and
// setup with an angle within the setup's maximum. Exits non-zero with a message on the first failure.
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';

function arg(name, fallback) {
  const i = process.argv.indexOf('--' + name);
  if (i < 0) {
    if (fallback === undefined) throw new Error('missing --' + name);
    return fallback;
  }
  return process.argv[i + 1];
}
const cli = path.resolve(arg('cli'));
const source = path.resolve(arg('source'));
const out = path.resolve(arg('out'));
const chromiumPath = arg('chromium', '/usr/bin/chromium');
const screenshotFile = arg('screenshot', '');
const { chromium } = createRequire(path.join(source, 'web', 'package.json'))('playwright-core');

let failures = 0;
function check(condition, message) {
  if (condition) {
    console.log('ok   ' + message);
  } else {
    console.log('FAIL ' + message);
    failures += 1;
  }
}

// ---- a minimal PNG reader (8-bit RGB/RGBA, not interlaced: what Chromium's screenshots are) ----
function readPng(buffer) {
  let offset = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('latin1', offset + 4, offset + 8);
    const body = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error('PNG: only 8-bit, non-interlaced');
      channels = { 2: 3, 6: 4 }[body[9]];
      if (!channels) throw new Error('PNG: colour type ' + body[9]);
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    offset += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const rgb = new Uint8Array(width * height * 3);
  let prev = new Uint8Array(stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = new Uint8Array(stride);
    for (let i = 0; i < stride; ++i) {
      const a = i >= channels ? cur[i - channels] : 0, b = prev[i], c = i >= channels ? prev[i - channels] : 0;
      let p = 0;
      if (filter === 1) p = a;
      else if (filter === 2) p = b;
      else if (filter === 3) p = (a + b) >> 1;
      else if (filter === 4) {
        const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[i] = (line[i] + p) & 255;
    }
    for (let x = 0; x < width; ++x) {
      for (let k = 0; k < 3; ++k) rgb[3 * (y * width + x) + k] = cur[x * channels + k];
    }
    prev = cur;
  }
  return { width, height, rgb };
}

// Each pixel's class: the palette colour whose chromaticity it has (Lambert shading scales a
// colour, it does not turn it), or -1 (background, edges, arrows' dark ink).
function classify(image, palette) {
  const unit = c => { const n = Math.hypot(c[0], c[1], c[2]); return [c[0] / n, c[1] / n, c[2] / n, n]; };
  const refs = palette.map(unit);
  const classes = new Int16Array(image.width * image.height).fill(-1);
  const counts = new Array(palette.length).fill(0);
  for (let i = 0; i < classes.length; ++i) {
    const r = image.rgb[3 * i], g = image.rgb[3 * i + 1], b = image.rgb[3 * i + 2];
    if (Math.abs(r - 246) + Math.abs(g - 246) + Math.abs(b - 242) < 12) continue;  // background
    const p = unit([r, g, b]);
    let best = -1, bestDot = 0.995;
    refs.forEach((q, k) => {
      const dot = p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
      const ratio = p[3] / q[3];
      if (dot > bestDot && ratio > 0.3 && ratio < 1.08) { best = k; bestDot = dot; }
    });
    classes[i] = best;
    if (best >= 0) counts[best] += 1;
  }
  return { classes, counts };
}

function differingFraction(a, b) {
  let n = 0;
  for (let i = 0; i < a.rgb.length; i += 3) {
    if (Math.abs(a.rgb[i] - b.rgb[i]) + Math.abs(a.rgb[i + 1] - b.rgb[i + 1]) + Math.abs(a.rgb[i + 2] - b.rgb[i + 2]) > 30) n += 1;
  }
  return n / (a.rgb.length / 3);
}

// A pixel deep inside class k (its 7 x 7 neighbourhood all k), or null.
function interiorPixel(image, classes, k) {
  let best = null, bestDistance = Infinity;
  const cx = image.width / 2, cy = image.height / 2;
  for (let y = 3; y < image.height - 3; y += 2) {
    for (let x = 3; x < image.width - 3; x += 2) {
      if (classes[y * image.width + x] !== k) continue;
      let all = true;
      for (let dy = -3; dy <= 3 && all; ++dy) {
        for (let dx = -3; dx <= 3 && all; ++dx) all = classes[(y + dy) * image.width + x + dx] === k;
      }
      const d = Math.hypot(x - cx, y - cy);
      if (all && d < bestDistance) { best = { x, y }; bestDistance = d; }
    }
  }
  return best;
}

// ---- the plan ----------------------------------------------------------------------------------
mkdirSync(out, { recursive: true });
const html = path.join(out, 'plan.html');
const jsonFile = path.join(out, 'plan.json');
execFileSync(cli, ['plan', path.join('examples', 'bracket_idler_riser.stl'), '--weld-tolerance', '1e-6',
  '--tool-radius', '0.03', '--alternatives', '3', '--json', jsonFile, '--html', html],
  { cwd: source, stdio: ['ignore', 'ignore', 'inherit'] });
const plan = JSON.parse(readFileSync(jsonFile, 'utf8'));
const faces = plan.face_setup.length;
const K = plan.setups.length;
console.log(`plan: ${faces} faces, ${K} setups, page ${readFileSync(html).length} bytes`);

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run'],
});
try {
  const context = await browser.newContext({ viewport: { width: 960, height: 600 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const errors = [], requests = [], leaving = [];
  page.on('pageerror', e => errors.push('pageerror: ' + e.message));
  page.on('console', m => { if (m.type() === 'error') errors.push('console: ' + m.text()); });
  page.on('request', r => requests.push(r.url()));
  await context.route('**/*', route => {
    const url = route.request().url();
    if (url.startsWith('file:')) return route.continue();
    leaving.push(url);
    return route.abort();
  });
  const url = pathToFileURL(html).href;
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });

  const canvas = page.locator('#view canvas');
  const shot = async () => readPng(await canvas.screenshot());
  const palette = plan.setups.map((s, k) => null);
  const colors = await page.evaluate(() => JSON.parse(document.getElementById('plan-data').textContent).colors);
  colors.setups.slice(0, K).forEach((c, k) => { palette[k] = c; });
  palette.push(colors.unassigned, colors.unreachable, colors.invalid);

  // Counts: the page's against the plan's.
  const count = v => plan.face_setup.filter(s => s === v).length;
  check(await page.locator('#face-count').textContent() === String(faces), `#face-count shows the plan's ${faces} faces`);
  check(await page.evaluate(() => planPage.faceCount) === faces, 'the page decoded as many faces as the plan has');
  check(await page.evaluate(() => planPage.drawnFaces()) === faces, 'every face is drawn, once');
  const groups = await page.evaluate(() => planPage.groupFaces());
  for (let k = 0; k < K; ++k) {
    check(groups['setup' + k] === count(k) && count(k) === plan.setups[k].face_count,
      `setup ${k + 1}: ${groups['setup' + k]} faces drawn, plan ${plan.setups[k].face_count}`);
    const cell = await page.locator(`#setups tr[data-setup="${k}"] td.faces`).textContent();
    check(cell === String(plan.setups[k].face_count), `setup ${k + 1}: table shows ${cell} faces`);
  }
  check(groups.unreachable === plan.unreachable_faces.length, `unreachable: ${groups.unreachable} drawn, plan ${plan.unreachable_faces.length}`);
  check(groups.unassigned + groups.unreachable === count(-1), `unassigned + unreachable = plan's ${count(-1)} unassigned`);
  check(groups.invalid === count(-2), `invalid: ${groups.invalid} drawn, plan ${count(-2)}`);

  // Colours. Arrows off first: they are drawn in a darker shade of the setup colours.
  if (screenshotFile) await page.screenshot({ path: screenshotFile });
  const overviewWithArrows = await shot();
  await page.locator('#toggle-arrows').uncheck();
  await page.waitForTimeout(100);
  const overview = await shot();
  check(differingFraction(overviewWithArrows, overview) > 0.001, 'the arrows toggle changes the picture');
  const overviewClasses = classify(overview, palette);
  console.log('overview pixels per colour: ' + overviewClasses.counts.join(' '));
  check(overviewClasses.counts.slice(0, K).filter(n => n > 500).length >= 1, 'the overview shows setup colours');

  let previous = overview;
  for (let k = 0; k < K; ++k) {
    await page.locator('#view-setup-' + (k + 1)).click();
    await page.waitForTimeout(100);
    const image = await shot();
    const { classes, counts } = classify(image, palette);
    const part = counts.reduce((a, b) => a + b, 0);
    console.log(`setup ${k + 1} view pixels per colour: ${counts.join(' ')}`);
    check(differingFraction(previous, image) > 0.05, `setup ${k + 1}'s button changes the view`);
    const dominant = counts.slice(0, K).indexOf(Math.max(...counts.slice(0, K)));
    check(dominant === k && counts[k] > 0.3 * part, `down setup ${k + 1}'s axis its colour dominates (${counts[k]} of ${part} part pixels)`);
    // The camera's axes are the rows of R (R * direction = +Z): looking down -Z of the machine.
    const basis = await page.evaluate(() => planPage.cameraBasis());
    const R = plan.setups[k].rotation_to_z;
    const close = (v, w) => Math.hypot(v[0] - w[0], v[1] - w[1], v[2] - w[2]) < 1e-5;
    check(close(basis.right, R.slice(0, 3)) && close(basis.up, R.slice(3, 6)) && close(basis.back, plan.setups[k].direction),
      `setup ${k + 1}: camera right/up/back = rows of rotation_to_z`);

    // Hover a pixel well inside the setup's colour: the tip names a face of that setup.
    const p = interiorPixel(image, classes, k);
    check(p !== null, `setup ${k + 1}: an interior pixel of its colour`);
    if (p) {
      const box = await canvas.boundingBox();
      await page.mouse.move(box.x + p.x, box.y + p.y);
      await page.waitForSelector('#tip', { state: 'visible', timeout: 5000 });
      const text = await page.locator('#tip').textContent();
      const face = Number(/face (\d+)/.exec(text)?.[1]);
      const angle = Number(/angle to tool axis ([\d.]+)/.exec(text)?.[1]);
      check(plan.face_setup[face] === k && text.includes('setup ' + (k + 1)),
        `setup ${k + 1}: hovering shows face ${face} of setup ${k + 1} (plan: ${plan.face_setup[face]})`);
      check(angle <= plan.setups[k].max_angle_deg + 0.1, `setup ${k + 1}: hover angle ${angle}° within the setup's max ${plan.setups[k].max_angle_deg.toFixed(1)}°`);
      await page.mouse.move(box.x + 2, box.y + 2);
    }

    // The setup's toggle removes its colour, and brings it back.
    await page.locator('#toggle-setup' + k).uncheck();
    await page.waitForTimeout(100);
    const without = classify(await shot(), palette).counts[k];
    check(without < 0.01 * counts[k] + 20, `setup ${k + 1}'s toggle hides its faces (${counts[k]} -> ${without} pixels)`);
    await page.locator('#toggle-setup' + k).check();
    previous = image;
  }

  // Orbit (drag) and zoom (wheel) change the view.
  const box = await canvas.boundingBox();
  const before = await page.evaluate(() => planPage.cameraBasis().back);
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 40, { steps: 5 });
  await page.mouse.up();
  const after = await page.evaluate(() => planPage.cameraBasis().back);
  check(Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]) > 0.3, 'dragging turns the camera');
  const beforeZoom = await shot();
  await page.mouse.wheel(0, -400);
  await page.waitForTimeout(100);
  check(differingFraction(beforeZoom, await shot()) > 0.05, 'the wheel zooms');
  // Pan: shift + drag moves the picture and keeps the camera's orientation.
  const beforePan = await shot();
  const basisBeforePan = await page.evaluate(() => planPage.cameraBasis());
  await page.keyboard.down('Shift');
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 90, box.y + box.height / 2 - 60, { steps: 4 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  await page.waitForTimeout(100);
  const basisAfterPan = await page.evaluate(() => planPage.cameraBasis());
  check(differingFraction(beforePan, await shot()) > 0.05 &&
    ['right', 'up', 'back'].every(a => Math.hypot(...basisAfterPan[a].map((x, i) => x - basisBeforePan[a][i])) < 1e-9),
    'shift + drag pans without turning');

  // The alternatives (--alternatives 3): the one that is the plan shows the plan; another shows
  // its own axes and spindle views over the part without setup colours (no per-face setups).
  const alternatives = plan.alternatives || [];
  check(alternatives.length >= 2, `the plan has ${alternatives.length} alternatives`);
  check(await page.locator('#alternatives tr').count() === alternatives.length + 1, 'the alternatives table lists each');
  const same = (a, b) => a.length === b.length && a.every((d, i) => d.every((x, j) => x === b[i][j]));
  const other = alternatives.findIndex(a => !same(a.directions, plan.setups.map(s => s.direction)));
  const mine = alternatives.findIndex(a => same(a.directions, plan.setups.map(s => s.direction)));
  check(other >= 0 && mine >= 0, `alternative ${mine + 1} is the plan, ${other + 1} is not`);
  if (other >= 0 && mine >= 0) {
    await page.locator('#alternative-' + (other + 1)).click();
    await page.locator('#view-setup-1').click();
    await page.waitForTimeout(100);
    const altBasis = await page.evaluate(() => planPage.cameraBasis());
    const d = alternatives[other].directions[0];
    check(Math.hypot(altBasis.back[0] - d[0], altBasis.back[1] - d[1], altBasis.back[2] - d[2]) < 1e-6,
      `alternative ${other + 1}'s setup 1 view looks down its own first axis`);
    check(await page.evaluate(() => planPage.drawnFaces()) === faces, `alternative ${other + 1} draws every face`);
    const altCounts = classify(await shot(), palette).counts;
    check(altCounts.slice(0, K).every(n => n < 50), `alternative ${other + 1} shows no setup colour (${altCounts.join(' ')})`);
    const coverageText = (100 * alternatives[other].coverage).toFixed(2) + ' %';
    check((await page.locator('#summary').textContent()).includes(coverageText), `the summary shows its coverage ${coverageText}`);
    await page.locator('#alternative-' + (mine + 1)).click();
    await page.locator('#view-setup-1').click();
    await page.waitForTimeout(100);
    const planAgain = classify(await shot(), palette).counts;
    check(planAgain[0] > 0.3 * planAgain.reduce((a, b) => a + b, 0), `alternative ${mine + 1} (the plan) brings the setup colours back`);
  }

  check(errors.length === 0, 'no page error' + (errors.length ? ': ' + errors.join(' | ') : ''));
  check(leaving.length === 0, 'no request leaves the file' + (leaving.length ? ': ' + leaving.join(' ') : ''));
  check(requests.every(u => u === url), `only the file itself was requested (${requests.length} requests)`);
} finally {
  await browser.close();
}
if (failures > 0) {
  console.log(`${failures} check(s) failed`);
  process.exit(1);
}
console.log('all checks passed');
