// The viewer in a real headless browser (Debian's chromium through playwright-core).
//   node test/viewer.test.mjs VIEW_DIR PLAN.json SCREENSHOT.png [PLAN_ONLY_DIR]
// VIEW_DIR is a folder `pourplan view PLAN REPORT` wrote from a validation with particle
// frames. Checks: the page loads from file:// without console errors; the canvas is not blank;
// the slider moves the frame and the θ shown; the plots hold the plan's numbers; a missing or
// broken frames file, and a missing view file, show a readable message instead of a blank page.
// PLAN_ONLY_DIR (optional) is `pourplan view PLAN` without a report: it loads cleanly too.
// Saves a screenshot. Exits 1 with one line per failed check.
import { chromium } from 'playwright-core';
import { cpSync, existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [viewDir, planFile, screenshot, planOnlyDir] = process.argv.slice(2);
if (!viewDir || !planFile || !screenshot) {
  console.error('usage: node test/viewer.test.mjs VIEW_DIR PLAN.json SCREENSHOT.png');
  process.exit(2);
}
const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';
if (!existsSync(executablePath)) {
  console.error(`viewer test: ${executablePath} is missing (scripts/install-deps.sh --browser installs chromium)`);
  process.exit(1);
}

const failures = [];
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}

const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--allow-file-access-from-files'],
});

async function open(dir) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(path.join(dir, 'index.html')).href);
  await page.waitForFunction(() => window.pourplanViewer && window.pourplanViewer.ready, null, { timeout: 30000 });
  return { page, errors };
}

// Share of canvas pixels that differ from the background colour.
async function nonBackgroundShare(page) {
  return page.evaluate(() => {
    const c = document.getElementById('canvas');
    const copy = document.createElement('canvas');
    copy.width = c.width;
    copy.height = c.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const px = ctx.getImageData(0, 0, copy.width, copy.height).data;
    const bg = [0xdf, 0xe6, 0xee];
    let differ = 0;
    for (let i = 0; i < px.length; i += 4)
      if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 30) ++differ;
    return differ / (px.length / 4);
  });
}

const plan = JSON.parse(readFileSync(planFile, 'utf8'));
try {
  // 1. The folder as written.
  {
    const { page, errors } = await open(viewDir);
    check(errors.length === 0, `loads from file:// with no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
    const api = await page.evaluate(() => ({ error: window.pourplanViewer.error, frameError: window.pourplanViewer.frameError,
                                             framesLoaded: !!window.pourplanViewer.framesLoaded, end: window.pourplanViewer.end }));
    check(api.error === null && api.frameError === null, `no viewer error (${api.error ?? api.frameError ?? 'none'})`);
    check(api.framesLoaded, 'the particle frames are loaded');
    const share = await nonBackgroundShare(page);
    check(share > 0.02, `the canvas is not blank (${(100 * share).toFixed(1)} % of its pixels differ from the background)`);

    // The slider: from the start to the middle of the motion.
    const at = async (fraction) => {
      await page.evaluate((v) => {
        const s = document.getElementById('slider');
        s.value = String(v);
        s.dispatchEvent(new Event('input'));
      }, Math.round(fraction * 1000));
      return page.evaluate(() => ({ state: window.pourplanViewer.state(), theta: document.getElementById('hud-theta').textContent }));
    };
    const first = await at(0);
    const pixelsFirst = await page.evaluate(() => document.getElementById('canvas').toDataURL());
    const mid = plan.duration_s / 2 / api.end;
    const second = await at(mid);
    const pixelsSecond = await page.evaluate(() => document.getElementById('canvas').toDataURL());
    check(second.state.frame > first.state.frame, `the slider changes the particle frame (${first.state.frame} -> ${second.state.frame})`);
    check(first.theta !== second.theta, `the slider changes the θ shown (${first.theta}° -> ${second.theta}°)`);
    check(pixelsFirst !== pixelsSecond, 'the slider changes the picture');
    // θ shown = the plan's θ at that time (within the HUD's rounding and the interpolation).
    const times = plan.times_s, theta = plan.predicted.theta_rad;
    const k = times.findIndex((x) => x >= second.state.t);
    const expect = (theta[Math.max(0, k - 1)] + (theta[k] - theta[Math.max(0, k - 1)]) *
                    (k > 0 ? (second.state.t - times[k - 1]) / (times[k] - times[k - 1]) : 0)) * 180 / Math.PI;
    check(Math.abs(Number(second.theta) - expect) < 0.2, `the θ shown is the plan's (${second.theta}° vs ${expect.toFixed(2)}°)`);

    // The plots hold the plan's numbers.
    const plots = await page.evaluate(() => Object.fromEntries(Object.entries(window.pourplanViewer.plots)
      .map(([id, p]) => [id, { parts: p.parts, rendered: !!document.querySelector(`[data-plot="${id}"] canvas`) }])));
    for (const id of ['theta', 'volume', 'v_out', 'cost']) check(plots[id] && plots[id].rendered, `the ${id} plot is drawn`);
    const near = (a, b, tol) => a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) <= tol);
    check(plots.theta && near(plots.theta.parts[0][1], theta.map((v) => v * 180 / Math.PI), 1e-6),
          'the θ plot holds the plan\'s θ at every waypoint');
    const vol = plan.predicted.volume_m3.concat(plan.predicted.after_motion.volume_m3).map((v) => v * 1e6);
    check(plots.volume && near(plots.volume.parts[0][1], vol, 1e-6), 'the volume plot holds the plan\'s predicted vol(t)');
    check(plots.v_out && near(plots.v_out.parts[0][1], plan.predicted.v_out_m_s, 1e-9), 'the v_out plot holds the plan\'s v_out');
    check(plots.cost && near(plots.cost.parts[0][1], plan.iterations.map((i) => i.merit), 1e-9),
          'the cost plot holds the SQP merit of every iteration');
    // The screenshot mid-pour: when the plan predicts half of what it pours to have left the cup.
    const v = plan.predicted.volume_m3;
    const half = (v[0] + v[v.length - 1]) / 2;
    const kHalf = Math.max(0, v.findIndex((x) => x <= half));
    await at(plan.times_s[kHalf] / api.end);
    await page.screenshot({ path: screenshot });
    check(existsSync(screenshot), `screenshot saved to ${screenshot}`);
    await page.close();
  }

  // 2. Broken copies: a missing frames file, a corrupt one, a missing view file.
  const scratch = mkdtempSync(path.join(tmpdir(), 'pourplan-viewer-'));
  const variant = (name, edit) => {
    const dir = path.join(scratch, name);
    cpSync(viewDir, dir, { recursive: true });
    edit(dir);
    return dir;
  };
  const cases = [
    ['missing frames', (d) => rmSync(path.join(d, 'data', 'frames.js')), /particles cannot be shown.*could not be loaded/],
    ['corrupt frames', (d) => writeFileSync(path.join(d, 'data', 'frames.js'), 'window.POURPLAN_FRAMES = "UFBGUkFNRVM=";\n'),
     /particles cannot be shown.*pourplan\.frames\/1/],
    ['cut-short frames', (d) => {
      const f = path.join(d, 'data', 'frames.js');
      const text = readFileSync(f, 'utf8');
      writeFileSync(f, text.slice(0, Math.floor(text.length / 8) * 4) + '";\n');
    }, /particles cannot be shown.*expected \d+ frames/],
    ['missing view', (d) => rmSync(path.join(d, 'data', 'view.js')), /cannot show this folder: data\/view\.js is missing/],
  ];
  for (const [name, edit, pattern] of cases) {
    const { page } = await open(variant(name, edit));
    const message = await page.evaluate(() => {
      const m = document.getElementById('message');
      return m.hidden ? '' : m.textContent;
    });
    check(pattern.test(message), `${name}: a readable message (${message || 'none'})`);
    if (name !== 'missing view') check((await nonBackgroundShare(page)) > 0.02, `${name}: the plan is still drawn`);
    await page.close();
  }
  rmSync(scratch, { recursive: true, force: true });

  // 3. A plan without a validation: no particles, the prediction alone.
  if (planOnlyDir) {
    const { page, errors } = await open(planOnlyDir);
    check(errors.length === 0, `plan only: no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
    check((await nonBackgroundShare(page)) > 0.02, 'plan only: the canvas is not blank');
    const shown = await page.evaluate(() => ({
      landed: document.getElementById('hud-landed').textContent,
      legend: document.getElementById('legend').textContent,
      plots: Object.keys(window.pourplanViewer.plots),
    }));
    check(/predicted at the end/.test(shown.landed), `plan only: the share shown is the prediction (${shown.landed})`);
    check(/no validation/.test(shown.legend), `plan only: the legend says there is no validation (${shown.legend})`);
    check(['theta', 'volume', 'v_out', 'cost'].every((id) => shown.plots.includes(id)),
          `plan only: the four plots (${shown.plots.join(', ')})`);
    await page.close();
  }
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`viewer test: ${failures.length} check(s) failed`);
  process.exit(1);
}
console.log('viewer test: all checks passed');
