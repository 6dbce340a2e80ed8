// The ground station in a browser (ctest ground.browser): Debian's headless Chromium,
// driven by playwright-core, against a lock-step flight paced at real time
// (`cinemesh run --ground`). It checks that the page loads, the map and every camera
// tile update, a weight change reaches the master and changes its next plan, bad
// requests get a 4xx and change nothing, a pinned camera goes live, and land-all
// lands every drone. Screenshots go into the run's output folder.
//
//   node console.test.mjs --cinemesh build/dev/bin/cinemesh --out build/dev/ground-browser
import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import assert from 'node:assert/strict';
import { argument, finish, flightEnd, launchChromium, openConsole, startFlight, step, waitFor } from './browser.mjs';

const cinemesh = resolve(argument('--cinemesh', 'build/dev/bin/cinemesh'));
const out = resolve(argument('--out', 'build/dev/ground-browser'));

// The flight: open-field, 3 drones, 14 s of the actor's script, the console on a free port.
const flight = startFlight(cinemesh, ['--scenario', 'open-field', '--duration', '14', '--no-video'], out);

let browser;
let failure = null;
try {
  browser = await launchChromium();
  const { url, page, pageErrors, api } = await openConsole(browser, flight);
  page.on('dialog', (dialog) => dialog.accept());

  // The page loads; the map and every camera tile update.
  await waitFor('the first state', () => page.evaluate(() => window.cinemesh && window.cinemesh.states > 0));
  const drawsBefore = await page.evaluate(() => window.cinemesh.mapDraws);
  await waitFor('the map to redraw', async () => (await page.evaluate(() => window.cinemesh.mapDraws)) > drawsBefore + 4);
  await waitFor('every camera tile to show two frames', async () => {
    const frames = await page.$$eval('.tile', (tiles) => tiles.map((t) => Number(t.dataset.frames || 0)));
    return frames.length === 3 && frames.every((n) => n >= 2);
  });
  assert.equal(await page.locator('.tile img').first().evaluate((img) => img.naturalWidth > 0), true, 'a tile shows its JPEG');
  assert.equal(await page.locator('#drones tbody tr').count(), 3);
  await page.screenshot({ path: join(out, 'console.png') });
  step('map and camera tiles update');

  // A weight change reaches the master and changes its next plan.
  const before = await waitFor('a plan of the shoot', async () => {
    const s = await api('/api/state');
    return s.phase === 'shoot' && s.plan && s.settings ? s : null;
  });
  await page.fill('input[name=preferred_distance]', '20');
  await page.fill('input[name=distance]', '2');
  await page.click('#apply');
  await waitFor('the change to be sent', async () => (await page.textContent('#request-status')).startsWith('sent change'));
  const after = await waitFor('a plan with the new settings', async () => {
    const s = await api('/api/state');
    return s.plan && s.plan.settings_version > before.plan.settings_version ? s : null;
  });
  assert.equal(after.settings.rules.preferred_distance, 20);
  assert.equal(after.settings.rules.distance, 2);
  assert.ok(Math.abs(after.plan.total_cost - before.plan.total_cost) > 1e-3,
    `the plan's cost changed (${before.plan.total_cost} -> ${after.plan.total_cost})`);
  step(`plan v${before.plan.settings_version} cost ${before.plan.total_cost.toFixed(3)} -> ` +
    `v${after.plan.settings_version} cost ${after.plan.total_cost.toFixed(3)}`);

  // Bad requests: a 4xx naming the problem, and nothing changes.
  const post = (path, body) => page.request.post(url + path, { data: body, headers: { 'Content-Type': 'application/json' } });
  for (const [path, body, status] of [
    ['api/settings', '{"weights": {"visibilty": 3}}', 400],
    ['api/settings', '{"weights": {"visibility": -3}}', 422],
    ['api/settings', '{"weights": {"visibility": 1e12}}', 422],
    ['api/settings', 'not json', 400],
    ['api/settings', `{"pad": "${'x'.repeat(8000)}"}`, 413],
    ['api/pin', '{"camera": 7}', 422],
    ['api/land-all', '{"now": true}', 400],
  ]) {
    const response = await post(path, body);
    assert.equal(response.status(), status, `${path} ${body.slice(0, 40)}`);
    const answer = await response.json();
    assert.ok(answer.error && answer.error.length > 5, `${path}: an error message (${JSON.stringify(answer)})`);
  }
  await new Promise((r) => setTimeout(r, 500));
  const unchanged = await api('/api/state');
  assert.equal(unchanged.settings.version, after.settings.version, 'the refused requests changed nothing');
  step('bad requests refused with 4xx');

  // A pinned camera goes live.
  const pinned = (before.live && before.live.camera === 1) ? 2 : 1;
  await page.selectOption('#pin', String(pinned));
  await waitFor(`camera ${pinned} live`, async () => {
    const s = await api('/api/state');
    return s.live && s.live.camera === pinned && s.settings.pinned_camera === pinned;
  });
  await waitFor('the live tile highlighted', async () => page.locator(`#tile-${pinned}.live`).count());
  await page.screenshot({ path: join(out, 'console-pinned.png') });
  step(`camera ${pinned} pinned live`);

  // The mission from the page: the preflight line, hold, then the shoot again.
  assert.match(await page.textContent('#preflight'), /^preflight: (go|no-go)/);
  await page.click('button[data-command=hold]');
  await waitFor('the hold', async () => (await api('/api/state')).phase === 'hold');
  await page.click('button[data-command=shoot]');
  await waitFor('the shoot again', async () => (await api('/api/state')).phase === 'shoot');
  const refused = await post('api/mission', '{"command": "land", "drone": 9}');
  assert.equal(refused.status(), 422, 'a drone not in the team');
  step('hold, then shoot again, from the page');

  // Land-all lands every drone.
  await page.click('#land-all');
  await waitFor('the landing', async () => (await api('/api/state')).phase === 'land');
  await page.screenshot({ path: join(out, 'console-landing.png') });
  const ended = await flightEnd(flight, 60);
  assert.equal(ended.code, 0, `cinemesh run exited with ${JSON.stringify(ended)}:\n${flight.output()}`);
  const metrics = JSON.parse(readFileSync(join(out, 'metrics.json'), 'utf8'));
  assert.equal(metrics.operator_land_all, true, 'the mission landed on the operator\'s land-all');
  assert.equal(metrics.all_landed, true);
  assert.ok(metrics.filmed_s < 14, `the shoot was cut short (${metrics.filmed_s} s of 14)`);
  assert.deepEqual(metrics.collisions, []);
  const masterLog = readFileSync(join(out, 'logs', 'master.log'), 'utf8');
  assert.match(masterLog, /operator 'operator' \(change #1\): rules.preferred_distance 0 -> 20, rules.distance 4 -> 2/);
  assert.deepEqual(pageErrors, [], 'no script errors on the page');
  step(`land-all: every drone landed after ${metrics.filmed_s.toFixed(1)} s of shoot; screenshots in ${out}`);
} catch (error) {
  failure = error;
}
await finish('ground.browser', flight, browser, failure);
