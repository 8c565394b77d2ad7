// viewer.browser: `rsc view` pages in a real browser (Debian's chromium, headless, driven by
// puppeteer-core). For arch, line and a 5-object 8-location scene it checks what the page
// means against the compiler's own outputs (NAME.strategy.json, NAME.abstraction.json,
// NAME.dfa.json):
//   * the page loads from file:// with no console errors and no network request;
//   * the 3D canvas is not blank (pixels differ from the background in many colours);
//   * clicking a human-move button changes the state text to the successor that
//     abstraction.json gives for that move, and the values shown are the table's;
//   * the nominal autoplay reaches an accepting DFA state, every robot step is the table's
//     row with its cost, and the total is the sum; the adversarial autoplay's total is E_p;
//   * recorded `rsc simulate` runs (NAME.runs.json) replay: for arch (random human) run 1
//     replays to the end with the recorded cost, objects where the human and the robot left
//     them; for hop (a scripted human moving b into the held block's way) the replay stops
//     at the recorded collision with the arm at the recorded configuration and the colliding
//     part drawn red, and a clean record loaded through the file input replays to the end.
//   * tick-mode records (`rsc simulate --tick-rate`, arch): the replay goes through the recorded
//     cycles, the status strip is drawn, scrubbing shows a sample's tick, status and joints; a
//     malformed `ticks` is named in the runs summary; the step-mode record still replays.
// Usage: node browser_test.mjs --rsc RSC --root SRC --work DIR [--screenshots DIR] [--only NAME]
// Exits 77 (skipped) only when chromium or puppeteer-core is absent.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['rsc', 'root', 'work']) {
  if (!args[k]) {
    console.error('usage: node browser_test.mjs --rsc RSC --root SRC --work DIR [--screenshots DIR] [--only NAME]');
    process.exit(2);
  }
}
const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => existsSync(p));
if (!chromium) {
  console.log('viewer.browser: SKIPPED: no chromium (/usr/bin/chromium); scripts/setup.sh installs it');
  process.exit(77);
}
let puppeteer;
try {
  puppeteer = (await import('puppeteer-core')).default;
} catch (e) {
  console.log(`viewer.browser: SKIPPED: puppeteer-core is not installed (viewer/install-deps.sh): ${e.message}`);
  process.exit(77);
}

const root = resolve(args.root);
const scenes = [
  // Its runs are also simulated in tick mode (--tick-rate 100): the tick replay.
  { name: 'arch', scene: join(root, 'examples/arch.rscene'), ticks: true },
  { name: 'line', scene: join(root, 'examples/line.rscene') },
  { name: 'five', scene: join(root, 'viewer/test/five.rscene') },
  // k = 0; the script moves b onto l3 while the robot carries a there: a real collision.
  { name: 'hop', scene: join(root, 'tests/e2e/scenes/hop.rscene'), script: join(root, 'viewer/test/hop-collide.script'), clean: true },
  // The planar arm of the simulation tests; its table is simulated in a world with a ball
  // put on the arm's first motion (a workcell changed after compiling): a link collides.
  { name: 'tiny', scene: join(root, 'tests/sim/tiny.rscene'), ball: true },
].filter((s) => !args.only || args.only.split(',').includes(s.name));

let failures = 0;
function check(cond, what) {
  if (cond) {
    console.log(`  ok: ${what}`);
  } else {
    console.log(`  FAIL: ${what}`);
    failures += 1;
  }
}
const close = (a, b) => a !== null && b !== null && Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b));
const fmt = (v) => (v === null || !Number.isFinite(v) ? 'inf' : String(Math.round(v * 1000) / 1000));

// Runs cmd; exit codes other than okCodes throw. Its warnings are shown only when it fails.
function run(cmd, argv, okCodes = [0]) {
  const t0 = Date.now();
  try {
    execFileSync(cmd, argv, { stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (e) {
    if (e.status === null || !okCodes.includes(e.status)) {
      if (e.stderr) process.stderr.write(e.stderr);
      throw e;
    }
  }
  return (Date.now() - t0) / 1000;
}

// The page's state text, computed from abstraction.json's decoded state.
function stateText(abs, st) {
  const locs = st.loc.map((l, i) => `${abs.objects[i]}:${l.startsWith('hand:') ? `hand(${l.slice(5)})` : l}`);
  const ee = st.ee.startsWith('at:') ? `at(${st.ee.slice(3).replace(':', ',')})` : st.ee;
  return `${locs.join(' ')} | hand ${ee}`;
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1400,900'],
  defaultViewport: { width: 1400, height: 900 },
});

async function openPage(url) {
  const page = await browser.newPage();
  const errors = [];
  const requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:') && !r.url().startsWith('blob:')) requests.push(r.url()); });
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => document.body.dataset.ready === '1' || !document.getElementById('error').hidden, { timeout: 60000 });
  await new Promise((r) => setTimeout(r, 500));  // a few frames
  return { page, errors, requests, seconds: (Date.now() - t0) / 1000 };
}

// Where a recorded run leaves every object (frames; held objects: null) and the arm.
function runEnd(run) {
  const frames = run.start.objects.slice();
  let held = -1, q = run.start.q;
  for (const e of run.events) {
    if (e.kind === 'human' && e.object !== undefined) frames[e.object] = e.to;
    if (e.primitive === 'grab') { held = e.object; frames[e.object] = null; }
    if (e.primitive === 'drop') { held = -1; frames[e.object] = e.pose; }
    if (e.path && e.path.length) q = e.path[e.path.length - 1];
  }
  return { frames, held, q };
}
const dist = (a, b) => Math.hypot(...a.map((v, i) => v - b[i]));
const rotClose = (a, b) => Math.abs(a.reduce((s, v, i) => s + v * b[i], 0)) > 1 - 1e-6;

async function waitRun(page) {
  await page.waitForFunction(() => ['done', 'collision', 'stopped', 'error'].includes(document.body.dataset.run), { timeout: 120000 });
  return page.evaluate(() => window.rscView.runs.state());
}

// Replays recorded runs and checks them against the record.
async function checkRuns(page, sc, dir, record) {
  const listed = await page.$$eval('#runs li', (ls) => ls.map((l) => l.className.includes('violation')));
  check(listed.length === record.runs.length && listed.every((v, i) => v === record.runs[i].violation),
    `Runs panel lists the ${record.runs.length} recorded run(s), violations marked (${listed.filter((v) => v).length})`);
  const colliding = record.runs.findIndex((r) => r.events.some((e) => e.collision));
  const clean = record.runs.findIndex((r) => !r.violation);
  if (colliding >= 0) {
    const run = record.runs[colliding];
    const ev = run.events.findIndex((e) => e.collision);
    const c = run.events[ev].collision;
    const part = c.link !== null ? c.link : record.objects[c.held_object];
    await page.evaluate(() => window.rscView.setSpeed(3));  // animated
    await page.click(`#runs button[data-run="${colliding}"]`);
    const st = await waitRun(page);
    check(st.status === 'collision' && st.event === ev, `replay of run ${run.run} stops at the recorded collision (event ${ev + 1}: ${run.events[ev].action}, ${c.text})`);
    const fk = await page.evaluate(() => window.rscView.tcp());
    check(dist(fk.config, c.q) < 1e-9, 'the arm stands at the recorded colliding configuration');
    const dp = dist(fk.p, c.tcp.p);
    check(dp < 1e-4 && rotClose(fk.q, c.tcp.q), `the drawn TCP is at the record's TCP of that configuration (${(dp * 1000).toFixed(3)} mm)`);
    const colour = await page.evaluate((n) => window.rscView.runs.colour(n), part);
    check(colour === '#ff0000', `the colliding ${c.link !== null ? 'link' : 'held object'} \`${part}\` is drawn red (${colour})`);
    const others = await page.evaluate((n) => ['shoulder_link', 'upper_arm_link', ...window.rscView.data.world.objects.map((o) => o.name)]
      .filter((x) => x !== n).map((x) => window.rscView.runs.colour(x)), part);
    check(!others.includes('#ff0000'), `nothing else is red (${others.join(' ')})`);
    check(JSON.stringify(await page.evaluate(() => window.rscView.runs.red())) === JSON.stringify([part]), 'the page names the red part');
    const status = await page.$eval('#run-status', (e) => e.textContent);
    check(c.what !== null && status.includes(c.text), `the page says what it hit: "${status}"`);
    if (args.screenshots) {
      mkdirSync(args.screenshots, { recursive: true });
      await new Promise((r) => setTimeout(r, 500));
      const file = join(args.screenshots, 'viewer-collision.png');
      await page.screenshot({ path: file });
      console.log(`  screenshot ${file}`);
    }
    await page.click('#run-continue');
    const st2 = await waitRun(page);
    check(st2.status === 'done' && close(st2.total, run.cost), `after "continue" the run replays to its end, cost ${fmt(st2.total)} = recorded ${fmt(run.cost)}`);
    check((await page.evaluate(() => window.rscView.runs.red())).length === 0, 'after "continue" the red is gone');
  }
  let cleanRecord = record, cleanIndex = clean;
  if (sc.clean) {
    // A clean record of the same scene (no human moves) through the file input.
    const cdir = join(dir, 'clean');
    run(args.rsc, ['simulate', join(dir, `${sc.name}.rstrat`), '--scene', sc.scene, '--human', 'random', '--runs', '1', '-o', cdir, '-q']);
    const file = join(cdir, `${sc.name}.runs.json`);
    cleanRecord = JSON.parse(readFileSync(file, 'utf8'));
    cleanIndex = 0;
    const input = await page.$('#runs-file');
    await input.uploadFile(file);
    await page.waitForFunction(() => document.body.dataset.runsLoaded !== undefined, { timeout: 10000 });
    check(await page.$eval('body', (b) => b.dataset.runsLoaded) === `${sc.name}.runs.json`, 'a run record loads through the file input');
  }
  if (cleanIndex >= 0) {
    const run = cleanRecord.runs[cleanIndex];
    await page.evaluate(() => window.rscView.setSpeed(0));
    await page.click(`#runs button[data-run="${cleanIndex}"]`);
    const st = await waitRun(page);
    const sum = run.events.reduce((a, e) => a + (e.cost || 0), 0);
    check(st.status === 'done' && close(st.total, run.cost) && close(sum, run.cost),
      `clean run ${run.run} (${run.human_moves} human moves, ${run.robot_actions} robot actions) replays to the end with the recorded cost ${fmt(run.cost)} (${fmt(st.total)})`);
    const end = runEnd(run);
    const drawn = await page.evaluate((n) => Array.from({ length: n }, (_, i) => window.rscView.runs.objectFrame(i)), end.frames.length);
    const placed = end.frames.every((f, i) => f === null || (dist(drawn[i].p, f.p) < 1e-5 && rotClose(drawn[i].q, f.q)));
    check(placed, 'every object is drawn where the run left it (human moves and drops)');
    const fk = await page.evaluate(() => window.rscView.tcp());
    check(dist(fk.config, end.q) < 1e-9, 'the arm ends at the last waypoint followed');
    check((await page.evaluate(() => window.rscView.runs.red())).length === 0, 'nothing is drawn red');
  }
  if (sc.ball) await checkBallRun(page, sc, dir, record);
  if (sc.ticks) await checkTickRun(page, sc, dir, record);
  if (sc.clean && colliding >= 0) {
    // A hand-edited record whose collision names an object the scene lacks: the replay ends
    // with the reason, and the page is not left busy.
    const bad = JSON.parse(JSON.stringify(record));
    bad.runs[colliding].events.find((e) => e.collision).collision.held_object = 99;
    bad.runs[colliding].events.find((e) => e.collision).collision.link = null;
    const file = join(dir, 'tampered.runs.json');
    writeFileSync(file, JSON.stringify(bad));
    await page.evaluate(() => { delete document.body.dataset.runsLoaded; });
    await (await page.$('#runs-file')).uploadFile(file);
    await page.waitForFunction(() => document.body.dataset.runsLoaded !== undefined, { timeout: 10000 });
    await page.click(`#runs button[data-run="${colliding}"]`);
    const st = await waitRun(page);
    const status = await page.$eval('#run-status', (e) => e.textContent);
    check(st.status === 'error' && !(await page.evaluate(() => window.rscView.busy)) && status.includes('cannot be replayed'),
      `a tampered record stops with its reason, the page not busy: "${status}"`);
  }
  if (sc.clean) {
    // Something that is not a run record of this scene is refused, and says so.
    const bad = join(dir, 'not-runs.json');
    writeFileSync(bad, JSON.stringify({ format: 'rsc-runs/1', scene: 'another', runs: [] }));
    await page.evaluate(() => { delete document.body.dataset.runsLoaded; });
    await (await page.$('#runs-file')).uploadFile(bad);
    await page.waitForFunction(() => document.body.dataset.runsLoaded !== undefined, { timeout: 10000 });
    check(await page.$eval('body', (b) => b.dataset.runsLoaded) === 'error' &&
      (await page.$eval('#runs-summary', (e) => e.textContent)).includes('not of this page'), 'a record of another scene is refused');
  }
}

// Loads a run record through the page's file input; returns what the page says of it.
async function loadRecord(page, file) {
  await page.evaluate(() => { delete document.body.dataset.runsLoaded; });
  await (await page.$('#runs-file')).uploadFile(file);
  await page.waitForFunction(() => document.body.dataset.runsLoaded !== undefined, { timeout: 10000 });
  return { loaded: await page.$eval('body', (b) => b.dataset.runsLoaded), summary: await page.$eval('#runs-summary', (e) => e.textContent) };
}
const tickState = (page) => page.evaluate(() => {
  const b = document.body.dataset;
  return { run: b.tickRun, tick: b.tick, index: b.tickIndex, status: b.tickStatus, event: b.tickEvent,
    shown: document.getElementById('tick-status').textContent, time: document.getElementById('tick-time').textContent,
    panel: !document.getElementById('tick-panel').hidden, config: window.rscView.tcp().config };
});

// Tick mode (`rsc simulate --tick-rate`, docs/viewer.md "Tick replay"): the table simulated
// at 100 Hz with observation noise. The page reads every robot event's samples, replays the
// run through them (the arm ends at the last sample's joints), draws the status strip, and
// scrubbing it (a click on the strip, the slider) shows the sample's tick, status and joints;
// "continue" plays on from there. A record with a malformed `ticks` says so in the summary
// and replays its steps; the step-mode record still replays without the tick panel.
async function checkTickRun(page, sc, dir, stepRecord) {
  const tdir = join(dir, 'ticks');
  run(args.rsc, ['simulate', join(dir, `${sc.name}.rstrat`), '--scene', sc.scene, '--tick-rate', '100', '--noise-mm', '5',
    '--runs', '2', '--seed', '1', '--record', '2', '-o', tdir, '-q'], [0, 7]);
  const file = join(tdir, `${sc.name}.runs.json`);
  const rec = JSON.parse(readFileSync(file, 'utf8'));
  const r0 = rec.runs[0];
  const samples = [];
  r0.events.forEach((e, ev) => (e.ticks || []).forEach((s) => samples.push({ ev, tick: s[0], t: s[1], status: rec.tick.statuses[s[2]], progress: s[3], q: s[4] })));
  const { loaded, summary } = await loadRecord(page, file);
  check(loaded === `${sc.name}.runs.json` && summary.includes('tick mode at 100 Hz'), `a tick-mode record loads: "${summary}"`);
  check(samples.length > 0 && JSON.stringify(await page.evaluate(() => window.rscView.runs.ticks(0).map((s) => [s.ev, s.tick, s.t, s.name, s.q])))
    === JSON.stringify(samples.map((s) => [s.ev, s.tick, s.t, s.status, s.q])), `the page reads run ${r0.run}'s ${samples.length} tick samples as recorded`);
  await page.evaluate(() => window.rscView.setSpeed(0));
  await page.click('#runs button[data-run="0"]');
  const st = await waitRun(page);
  const last = samples[samples.length - 1];
  const ts = await tickState(page);
  check(['done', 'collision'].includes(st.status) && ts.run === '1' && ts.panel, `run ${r0.run} replays through its ticks (${st.status}), the tick panel shown`);
  if (st.status === 'done') {
    check(dist(ts.config, last.q) < 1e-9 && ts.tick === String(last.tick) && ts.status === last.status,
      `the replay ends at the last sample: tick ${ts.tick}, ${ts.status}, the arm at its joints`);
    const sum = r0.events.reduce((a, e) => a + (e.kind === 'robot' && e.cost ? e.cost : 0), 0);
    check(close(st.total, sum), `the replay's cost ${fmt(st.total)} is the sum over its robot events ${fmt(sum)} (the run's ${fmt(r0.cost)})`);
  }
  // Animated (1× is real time): stop mid-run, then "continue" instantly to the same end.
  await page.evaluate(() => window.rscView.setSpeed(1));
  await page.click('#runs button[data-run="0"]');
  await page.waitForFunction(() => Number(document.body.dataset.tickT) > 0.3, { timeout: 20000 });
  await page.click('#run-stop');
  const stS = await waitRun(page);
  const tsS = await tickState(page);
  const tS = Number(await page.$eval('body', (b) => b.dataset.tickT));
  check(stS.status === 'stopped' && tS > 0.3 && tS < last.t && tsS.time.includes(`t ${tS.toFixed(2)} s`),
    `the animated tick replay stops mid-run at t ${tS.toFixed(2)} s ("${tsS.time}", ${tsS.shown})`);
  await page.evaluate(() => window.rscView.setSpeed(0));
  await page.click('#run-continue');
  const stC = await waitRun(page);
  check(stC.status === st.status && close(stC.total, st.total) && dist((await tickState(page)).config, st.status === 'done' ? last.q : ts.config) < 1e-9,
    `"continue" after the stop ends where the instant replay did (${stC.status}, cost ${fmt(stC.total)})`);
  const strip = await page.$eval('#tick-strip', (s) => ({ samples: s.querySelectorAll('rect.sample').length, marks: s.querySelectorAll('rect.mark').length, events: s.querySelectorAll('rect.event').length }));
  const robotEvents = new Set(samples.map((s) => s.ev)).size;
  check(strip.samples === samples.length && strip.events === robotEvents && strip.marks === samples.filter((s) => s.status !== 'executing').length,
    `the status strip has one band per sample (${strip.samples}), ${strip.events} robot events, ${strip.marks} decision marks`);
  // Scrub: click the strip where a sample lies, preferably one far enough from its neighbours
  // in time to be hit exactly; where the samples are denser than the pixels (many decisions),
  // the page takes the sample nearest the clicked time, which must lie within a pixel of it.
  const box = await (await page.$('#tick-strip')).boundingBox();
  const end = last.t;
  const px = end / box.width;  // seconds per pixel
  const mid = Math.floor(samples.length / 2);
  let j = -1;
  for (let d = 0; d < samples.length && j < 0; ++d) {
    for (const k of [mid + d, mid - d]) {
      if (k > 0 && k + 1 < samples.length && samples[k].t - samples[k - 1].t > 2 * px && samples[k + 1].t - samples[k].t > 2 * px) { j = k; break; }
    }
  }
  if (j < 0) j = mid;
  {
    const s = samples[j];
    const before = (await tickState(page)).index;
    await page.mouse.click(box.x + (s.t / end) * box.width, box.y + box.height / 2);
    await page.waitForFunction((b) => document.body.dataset.tickIndex !== b, { timeout: 5000 }, before).catch(() => {});
    const at = await tickState(page);
    const c = Number(at.index);
    const got = samples[c];
    const label = got && (got.status === 'executing' ? `executing ${Math.round(got.progress * 100)}%` : got.status);
    check(got !== undefined && Math.abs(got.t - s.t) <= 1.5 * px && at.tick === String(got.tick) && at.status === got.status &&
          at.shown === label && at.time.includes(`tick ${got.tick}`) && dist(at.config, got.q) < 1e-9,
      `clicking the strip at t ${s.t} s shows sample ${c + 1} (t ${got && got.t} s, within a pixel): tick ${at.tick}, "${at.shown}", the arm at its joints ("${at.time}")`);
  }
  if (args.screenshots) {  // the arm mid-motion at the clicked sample
    mkdirSync(args.screenshots, { recursive: true });
    await new Promise((r) => setTimeout(r, 500));
    const shot = join(args.screenshots, 'viewer-ticks.png');
    await page.screenshot({ path: shot });
    console.log(`  screenshot ${shot}`);
  }
  // The slider to a decision (the first sample that is not executing past the start).
  const k = Math.max(1, samples.findIndex((s, i) => i > 0 && s.status !== 'executing'));
  await page.$eval('#tick-scrub', (el, v) => { el.value = String(v); el.dispatchEvent(new Event('input')); }, k);
  await page.waitForFunction((v) => document.body.dataset.tickIndex === String(v), { timeout: 5000 }, k).catch(() => {});
  const atK = await tickState(page);
  const runText = await page.$eval('#run-status', (e) => e.textContent);
  check(atK.tick === String(samples[k].tick) && atK.status === samples[k].status && runText.includes(`tick ${samples[k].tick}`) && dist(atK.config, samples[k].q) < 1e-9,
    `the slider to sample ${k + 1} shows tick ${atK.tick}, status ${atK.status}: "${runText}"`);
  // "continue" plays on from the scrubbed sample to where the full replay ended.
  await page.click('#run-continue');
  const st2 = await waitRun(page);
  check(st2.status === st.status && close(st2.total, st.total), `"continue" from there replays to the same end (${st2.status}, cost ${fmt(st2.total)})`);
  // A malformed `ticks` array: the summary says where, the run replays its steps.
  const bad = JSON.parse(JSON.stringify(rec));
  const be = bad.runs[0].events.findIndex((e) => e.ticks && e.ticks.length > 1);
  bad.runs[0].events[be].ticks[1] = [1, 'soon'];
  const badFile = join(tdir, 'malformed-ticks.runs.json');
  writeFileSync(badFile, JSON.stringify(bad));
  const m = await loadRecord(page, badFile);
  check(m.loaded === 'malformed-ticks.runs.json' && m.summary.includes(`malformed tick samples`) && m.summary.includes(`run ${r0.run}, event ${be + 1}`) &&
    m.summary.includes('sample 2: not [tick, t, status, progress, q]') && await page.$eval('#error', (e) => e.hidden), `a malformed ticks array is named in the summary: "${m.summary}"`);
  await page.click('#runs button[data-run="0"]');
  const st3 = await waitRun(page);
  check(['done', 'collision'].includes(st3.status) && (await tickState(page)).run === '0', `that run replays its steps without the tick panel (${st3.status})`);
  // The step-mode record again: no tick panel, the replay as before.
  const stepFile = join(dir, 'sim', `${sc.name}.runs.json`);
  const sr = await loadRecord(page, stepFile);
  check(sr.loaded === `${sc.name}.runs.json` && !sr.summary.includes('tick'), 'the step-mode record loads again');
  const sRun = stepRecord.runs.findIndex((r) => !r.violation);
  await page.click(`#runs button[data-run="${sRun}"]`);
  const st4 = await waitRun(page);
  const ts4 = await tickState(page);
  check(st4.status === 'done' && close(st4.total, stepRecord.runs[sRun].cost) && ts4.run === '0' && !ts4.panel,
    `step-mode run ${stepRecord.runs[sRun].run} still replays to its recorded cost ${fmt(st4.total)}, no tick panel`);
}

// The table of `sc` simulated in its world plus a ball on the TCP's way, halfway along the
// longest segment of run 1's first motion (the page's own kinematics place it): the replay
// stops there with the arm's link that touches the ball drawn red, and the ball is drawn.
async function checkBallRun(page, sc, dir, record) {
  const first = record.runs[0].events.find((e) => e.path && e.path.length > 1);
  let best = 0, len = -1;
  for (let k = 0; k + 1 < first.path.length; ++k) {
    const l = Math.max(...first.path[k].map((v, j) => Math.abs(first.path[k + 1][j] - v)));
    if (l > len) { len = l; best = k; }
  }
  const mid = first.path[best].map((v, j) => (v + first.path[best + 1][j]) / 2);
  const at = (await page.evaluate((q) => window.rscView.runs.tcpAt(q), mid)).p;
  let text = readFileSync(sc.scene, 'utf8');
  text = text.replace(/urdf: (\S+)/, (m, f) => `urdf: ${join(dirname(sc.scene), f)}`);
  text = text.replace(/^world:\n/m, `world:\n  - name: ball\n    shape: {sphere: {radius: 0.02}}\n    pose: {xyz: [${at.join(', ')}]}\n`);
  const ballScene = join(dir, 'ball.rscene');
  writeFileSync(ballScene, text);
  const bdir = join(dir, 'ball');
  run(args.rsc, ['simulate', join(dir, `${sc.name}.rstrat`), '--scene', ballScene, '--human', 'random', '--runs', '1', '--seed', '1', '-o', bdir, '-q'], [7]);
  const file = join(bdir, `${sc.name}.runs.json`);
  const rec = JSON.parse(readFileSync(file, 'utf8'));
  const runB = rec.runs[0];
  const ev = runB.events.findIndex((e) => e.collision);
  check(ev >= 0 && runB.events[ev].collision.what === 'ball' && runB.events[ev].collision.link !== null,
    `simulated with a ball on its way, run 1 collides: ${ev >= 0 ? runB.events[ev].collision.text : 'no collision'}`);
  if (ev < 0) return;
  const c = runB.events[ev].collision;
  await page.evaluate(() => { delete document.body.dataset.runsLoaded; });
  await (await page.$('#runs-file')).uploadFile(file);
  await page.waitForFunction(() => document.body.dataset.runsLoaded !== undefined, { timeout: 10000 });
  const summary = await page.$eval('#runs-summary', (e) => e.textContent);
  check(summary.includes('obstacles only in the runs\' world: ball'), `the page says the ball is only in the runs' world: "${summary}"`);
  await page.evaluate(() => window.rscView.setSpeed(0));
  await page.click('#runs button[data-run="0"]');
  const st = await waitRun(page);
  check(st.status === 'collision' && st.event === ev, `the replay stops at the collision (${runB.events[ev].action})`);
  const fk = await page.evaluate(() => window.rscView.tcp());
  check(dist(fk.config, c.q) < 1e-9 && dist(fk.p, c.tcp.p) < 1e-4, 'the arm stands at the recorded colliding configuration, TCP where rsc puts it');
  const colour = await page.evaluate((n) => window.rscView.runs.colour(n), c.link);
  check(colour === '#ff0000', `the colliding link \`${c.link}\` is drawn red (${colour})`);
  const others = await page.evaluate((n) => window.rscView.data.robot.urdf.match(/<link name="[^"]+"/g).map((m) => m.slice(12, -1))
    .filter((x) => x !== n).map((x) => [x, window.rscView.runs.colour(x)]), c.link);
  check(others.every(([, col]) => col !== '#ff0000'), `no other link is red (${others.map(([n, col]) => `${n} ${col}`).join(', ')})`);
  if (args.screenshots) {
    await new Promise((r) => setTimeout(r, 500));
    const shot = join(args.screenshots, 'viewer-collision-link.png');
    await page.screenshot({ path: shot });
    console.log(`  screenshot ${shot}`);
  }
}

try {
  for (const sc of scenes) {
    console.log(`${sc.name}:`);
    const dir = join(resolve(args.work), sc.name);
    mkdirSync(dir, { recursive: true });
    // Unreduced (--symmetry off): the page plays real states and is checked row by row
    // against strategy.json, whose rows are canonical when the game is solved reduced
    // (tests/sim/symmetry_sim_test.cpp checks the reduced plays on real objects).
    const tc = run(args.rsc, ['compile', sc.scene, '-o', dir, '-q', '--no-svg', '--symmetry', 'off']);
    // A run record next to the directory (DIR/sim/NAME.runs.json): `rsc view` embeds it.
    let record = null;
    if (sc.name === 'arch' || sc.script || sc.ball) {
      const human = sc.script ? `scripted:${sc.script}` : 'random';
      // The compiled table (no second compile), with its scene's geometry. Exit 7: the
      // script's collision is a violation.
      run(args.rsc, ['simulate', join(dir, `${sc.name}.rstrat`), '--scene', sc.scene, '--human', human, '--runs', sc.script ? '2' : sc.ball ? '1' : '4', '--seed', '1', '-o', join(dir, 'sim'), '-q'], [0, 7]);
      record = JSON.parse(readFileSync(join(dir, 'sim', `${sc.name}.runs.json`), 'utf8'));
    }
    const tv = run(args.rsc, ['view', dir, '--scene', sc.scene, '-q', '--symmetry', 'off']);
    const html = join(dir, `${sc.name}.html`);
    const size = readFileSync(html).length;
    console.log(`  compile ${tc.toFixed(1)} s, view ${tv.toFixed(1)} s, page ${(size / 1e6).toFixed(2)} MB`);
    const strategy = JSON.parse(readFileSync(join(dir, `${sc.name}.strategy.json`), 'utf8'));
    const dfa = JSON.parse(readFileSync(join(dir, `${sc.name}.dfa.json`), 'utf8'));
    const absPath = join(dir, `${sc.name}.abstraction.json`);
    const abs = existsSync(absPath) ? JSON.parse(readFileSync(absPath, 'utf8')) : null;
    const rowOf = new Map(strategy.rows.map((r) => [`${r.state}/${r.q}/${r.h}`, r]));
    const absState = abs ? new Map(abs.states.map((s) => [String(s.id), s])) : null;

    const { page, errors, requests, seconds } = await openPage(pathToFileURL(html).href);
    console.log(`  page ready in ${seconds.toFixed(1)} s`);
    check(errors.length === 0, `no console errors${errors.length ? `: ${errors.slice(0, 3).join(' | ')}` : ''}`);
    check(requests.length === 0, `no network requests${requests.length ? `: ${requests[0]}` : ''}`);
    check(await page.$eval('#error', (e) => e.hidden), 'no error banner');

    // The canvas is not blank: many pixels differ from the background, in many colours.
    const px = await page.evaluate(() => {
      const c = document.getElementById('canvas');
      const t = document.createElement('canvas');
      t.width = c.width; t.height = c.height;
      const ctx = t.getContext('2d');
      ctx.drawImage(c, 0, 0);
      const d = ctx.getImageData(0, 0, t.width, t.height).data;
      let differ = 0;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - 0xee) + Math.abs(d[i + 1] - 0xf0) + Math.abs(d[i + 2] - 0xf3) > 24) differ += 1;
        colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
      }
      return { frac: differ / (d.length / 4), colours: colours.size };
    });
    check(px.frac > 0.05 && px.colours > 40, `canvas drawn (${(100 * px.frac).toFixed(1)}% non-background pixels, ${px.colours} colours)`);

    // The start: the table's start row and value.
    const startId = await page.$eval('body', (b) => b.dataset.stateId);
    const q0 = Number(await page.$eval('#q', (e) => e.textContent));
    const k = strategy.human_moves;
    const startRow = rowOf.get(`${startId}/${q0}/${k}`);
    check(startRow !== undefined, `start (${startId}, q ${q0}, h ${k}) is a row of strategy.json`);
    check(await page.$eval('#value', (e) => e.textContent) === fmt(strategy.value), `start value shown is E_p = ${fmt(strategy.value)}`);
    if (abs) check(await page.$eval('#state', (e) => e.textContent) === stateText(abs, absState.get(startId)), 'start state text is abstraction.json\'s');

    if (k > 0) {
      // Every move button: click it, compare with abstraction.json and the table, go back.
      const moves = await page.$$eval('#moves button[data-move]', (bs) => bs.map((b) => ({ i: b.dataset.move, label: b.dataset.label, value: b.dataset.value })));
      check(moves.length > 0, `${moves.length} human-move buttons at the start`);
      let okState = 0, okValue = 0, okPass = 0;
      const passText = await page.$eval('#pass', (b) => b.textContent);
      const rv0 = fmt(startRow ? startRow.value : null);
      check(passText.includes(`(value ${rv0})`), `pass button shows the start row's value ${rv0}`);
      let maxAfter = startRow ? startRow.value : 0;
      for (const mv of moves) {
        await page.click(`#moves button[data-move="${mv.i}"]`);
        const id = await page.$eval('body', (b) => b.dataset.stateId);
        const text = await page.$eval('#state', (e) => e.textContent);
        const q = Number(await page.$eval('#q', (e) => e.textContent.split(' ')[0]));
        const value = await page.$eval('#value', (e) => e.textContent);
        if (abs) {
          const edge = abs.human_actions.find((e) => String(e.from) === startId && e.action === mv.label);
          if (edge && String(edge.to) === id && text === stateText(abs, absState.get(id))) okState += 1;
          else console.log(`    move ${mv.label}: page shows ${id} "${text}", abstraction.json ${edge ? edge.to : 'has no such move'}`);
        }
        if (value === mv.value) okValue += 1;
        // The robot's answer after the move is the table's row (state, q, h - 1).
        const row = rowOf.get(`${id}/${q}/${k - 1}`);
        const accepting = dfa.accepting.includes(q);
        const pt = accepting ? null : await page.$eval('#pass', (b) => b.textContent);
        if (accepting || (row && pt.includes(`robot ${row.action}`) && pt.includes(`(value ${fmt(row.value)})`))) okPass += 1;
        else console.log(`    move ${mv.label}: pass button "${pt}", table row ${row ? `${row.action} ${row.value}` : 'missing'}`);
        maxAfter = Math.max(maxAfter, Number(mv.value === 'inf' ? Infinity : mv.value));
        await page.click('#back');
      }
      if (abs) check(okState === moves.length, `after each of ${moves.length} moves the state is abstraction.json's successor (${okState} ok)`);
      check(okValue === moves.length, `after each move the value shown is the one its button promised (${okValue} ok)`);
      check(okPass === moves.length, `after each move the robot's answer and value are strategy.json's row (${okPass} ok)`);
      check(fmt(maxAfter) === fmt(strategy.value), `E_p = max(pass value, values after moves) = ${fmt(maxAfter)}`);
    }

    // One animated robot step (the witness motion plays, then the state advances).
    await page.evaluate(() => window.rscView.setSpeed(3));
    await page.click('#pass');
    await page.waitForFunction(() => !window.rscView.busy, { timeout: 60000 });
    const h1 = await page.evaluate(() => window.rscView.history());
    check(h1.length === 2 && h1[1].action === startRow.action, `animated step: robot ${h1[1] && h1[1].action}`);
    // The robot drawn from the URDF by urdf-loader ends where the compiler's kinematics put
    // the TCP: the pre-grasp pose of the new state's end-effector position.
    const fk = await page.evaluate(() => {
      const V = window.rscView;
      const st = V.data.states[V.node().s];
      if (st.ep <= 0) return null;
      const G = V.data.world.grasps.length;
      return { tcp: V.tcp(), expect: V.data.world.positions[Math.floor((st.ep - 1) / G)].pregrasp[(st.ep - 1) % G] };
    });
    if (fk) {
      const dp = Math.hypot(...fk.tcp.p.map((v, i) => v - fk.expect.p[i]));
      const dq = Math.abs(fk.tcp.q.reduce((a, v, i) => a + v * fk.expect.q[i], 0));
      check(dp < 1e-4 && dq > 1 - 1e-6, `after the step the drawn TCP is at the compiler's pre-grasp pose (${(dp * 1000).toFixed(3)} mm)`);
    }
    await page.click('#back');

    // Nominal and adversarial autoplay (instant), checked against the table.
    for (const adversarial of [false, true]) {
      const what = adversarial ? 'adversarial' : 'nominal';
      await page.evaluate(() => window.rscView.setSpeed(0));
      await page.evaluate((a) => window.rscView.autoplay(a), adversarial);
      const hist = await page.evaluate(() => window.rscView.history());
      const last = hist[hist.length - 1];
      check(last.acc && dfa.accepting.includes(last.q), `${what} play reaches an accepting DFA state (q ${last.q}) in ${hist.length - 1} steps`);
      let sum = 0, rowsOk = true, succOk = true;
      for (let i = 1; i < hist.length; ++i) {
        const prev = hist[i - 1], cur = hist[i];
        if (cur.action !== undefined) {
          const row = rowOf.get(`${prev.state}/${prev.q}/${prev.h}`);
          if (!row || row.action !== cur.action || !close(row.cost, cur.cost)) rowsOk = false;
          if (row) sum += row.cost;
          if (abs && !abs.robot_actions.some((e) => String(e.from) === prev.state && String(e.to) === cur.state && e.action === cur.action)) succOk = false;
        } else if (abs && !abs.human_actions.some((e) => String(e.from) === prev.state && String(e.to) === cur.state && e.action === cur.move)) {
          succOk = false;
        }
      }
      check(rowsOk, `${what}: every robot step is strategy.json's row for its (state, q, h), with its cost`);
      if (abs) check(succOk, `${what}: every step is an action of abstraction.json`);
      check(close(last.spent, sum), `${what}: total cost ${fmt(last.spent)} = sum of the rows' costs ${fmt(sum)}`);
      if (adversarial) check(close(last.spent, strategy.value), `adversarial total ${fmt(last.spent)} = E_p ${fmt(strategy.value)}`);
      else check(last.spent <= strategy.value + 1e-9, `nominal total ${fmt(last.spent)} <= E_p ${fmt(strategy.value)}`);
      check(await page.$eval('#turn', (e) => e.textContent) === `task complete: total cost ${fmt(last.spent)}`, `${what}: the page says the task is complete`);
      // Back to the start for the next play.
      await page.evaluate(() => { while (!document.getElementById('back').disabled) document.getElementById('back').click(); });
    }
    if (record) await checkRuns(page, sc, dir, record);
    check(errors.length === 0, `still no console errors${errors.length ? `: ${errors.slice(0, 3).join(' | ')}` : ''}`);
    if (args.screenshots && !sc.script) {
      mkdirSync(args.screenshots, { recursive: true });
      await page.evaluate(() => window.rscView.setSpeed(0));
      await page.evaluate(async () => { for (let i = 0; i < 3; ++i) await window.rscView.pass(); });
      await new Promise((r) => setTimeout(r, 800));
      const file = join(args.screenshots, `viewer-${sc.name}.png`);
      await page.screenshot({ path: file });
      console.log(`  screenshot ${file}`);
    }
    await page.close();
  }
  // A page whose play graph is cut (rsc view --max-nodes, docs/viewer.md): the nominal
  // autoplay stops at the first cut node and the page says why, without errors.
  if (scenes.length > 0) {
    const sc = scenes[0];
    console.log(`${sc.name}, play graph cut at 3 nodes:`);
    const dir = join(resolve(args.work), `${sc.name}-cut`);
    mkdirSync(dir, { recursive: true });
    run(args.rsc, ['view', sc.scene, '-o', dir, '-q', '--max-nodes', '3']);
    const { page, errors } = await openPage(pathToFileURL(join(dir, `${sc.name}.html`)).href);
    const data = await page.evaluate(() => window.rscView.data.truncated);
    check(data && data.max_nodes === 3 && data.cut > 0, `the data says what was cut: "${data && data.text}"`);
    await page.evaluate(() => window.rscView.setSpeed(0));
    await page.evaluate(() => window.rscView.autoplay(false));
    await page.waitForFunction(() => document.body.dataset.autoplay === 'done', { timeout: 60000 });
    const node = await page.evaluate(() => window.rscView.node());
    const turn = await page.$eval('#turn', (e) => e.textContent);
    check(node.cut === true && turn.startsWith('not in this page: the play graph is cut at 3 nodes'),
      `autoplay stops at a cut node and the page says so: "${turn}"`);
    check(errors.length === 0, `no console errors${errors.length ? `: ${errors.slice(0, 3).join(' | ')}` : ''}`);
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(failures === 0 ? 'viewer.browser: all checks passed' : `viewer.browser: ${failures} check(s) FAILED`);
process.exit(failures === 0 ? 0 : 1);
