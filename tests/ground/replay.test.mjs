// A recorded flight replayed into the ground station, in a browser (ctest ground.replay):
// a short lock-step flight is recorded (`cinemesh run`), `cinemesh replay` plays it onto
// a domain of its own and cinemesh-ground serves it; in Debian's headless Chromium the
// page shows the recorded drones moving, its replay bar pauses the flight (nothing moves)
// and steps it one second on.
//
//   node replay.test.mjs --cinemesh build/dev/bin/cinemesh --out build/dev/ground-replay
import { spawn, execFileSync } from 'node:child_process';
import { readFileSync, rmSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { argument, launchChromium, step, waitFor } from './browser.mjs';

const cinemesh = resolve(argument('--cinemesh', 'build/dev/bin/cinemesh'));
const out = resolve(argument('--out', 'build/dev/ground-replay'));
const repository = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
function started(command, args) {
  const child = spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  child.output = '';
  child.stdout.on('data', (d) => { child.output += d; });
  child.stderr.on('data', (d) => { child.output += d; });
  return child;
}

// The flight, recorded.
rmSync(out, { recursive: true, force: true });
step('flying open-field with 2 drones, recorded');
try {
  execFileSync(cinemesh, ['run', '--scenario', 'open-field', '--drones', '2', '--duration', '8', '--no-video', '--out', out],
    { stdio: ['ignore', 'pipe', 'pipe'] });
} catch (error) {
  console.log(`not ok - the flight failed (${error.status}):\n${error.stdout}\n${error.stderr}`);
  process.exit(1);
}
const team = JSON.parse(readFileSync(join(out, 'metrics.json'), 'utf8')).team;
const ddsConfig = join(out, 'cyclonedds.xml');
const domain = String(201 + (process.pid % 29));

const replay = started(cinemesh, ['replay', join(out, 'flight.mcap'), '--domain', domain, '--dds-config', ddsConfig,
  '--rate', '1', '--stay']);
const ground = started(join(dirname(cinemesh), 'cinemesh-ground'), ['--scenario', join(repository, 'scenarios', 'open-field.yaml'),
  '--drones', '2', '--domain', domain, '--dds-config', ddsConfig, '--team', team, '--listen', '127.0.0.1:0', '--stay']);

let browser;
try {
  const url = await waitFor('the ground station URL', () => (ground.output.match(/console at (http:\S+)/) || [])[1]);
  step(`console at ${url}, replaying team ${team} on domain ${domain}`);
  browser = await launchChromium();
  const page = await browser.newPage({ viewport: { width: 1500, height: 1000 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
  const api = async () => (await page.request.get(`${url}api/state`)).json();

  // The recorded drones move on the page's map and in its table.
  await waitFor('the replay bar', () => page.isVisible('#replay-bar'));
  const airborne = await waitFor('a drone in the air', async () => {
    const s = await api();
    return s.drones.some((d) => d.position && d.position[2] > 1.0) && s;
  });
  const moved = await waitFor('the drones to move', async () => {
    const s = await api();
    return s.drones.some((d, i) => d.position && Math.hypot(d.position[0] - airborne.drones[i].position[0],
      d.position[1] - airborne.drones[i].position[1], d.position[2] - airborne.drones[i].position[2]) > 0.5) && s;
  });
  assert.ok(moved.time > airborne.time, 'the flight clock advances');
  const draws = await page.evaluate(() => window.cinemesh.mapDraws);
  assert.ok(draws > 2, `${draws} map draws`);
  await page.screenshot({ path: join(out, 'replay.png') });
  step('the recorded drones move');

  // Pause: nothing moves.
  await page.click('#replay-play');
  await waitFor('the page to say paused', async () => (await page.textContent('#replay-play')) === 'Play');
  const paused = await api();
  assert.equal(paused.replay.paused, true);
  await new Promise((r) => setTimeout(r, 1500));
  const still = await api();
  assert.equal(still.replay.position_s, paused.replay.position_s, 'a paused replay stays');
  assert.deepEqual(still.drones.map((d) => d.position), paused.drones.map((d) => d.position), 'no drone moves while paused');
  step(`paused at ${paused.replay.position_s.toFixed(2)} s`);

  // Step: one second more, then paused again.
  await page.click('#replay-step');
  const stepped = await waitFor('one step', async () => {
    const s = await api();
    return s.replay.position_s >= paused.replay.position_s + 0.99 && s;
  }, 10);
  await new Promise((r) => setTimeout(r, 500));
  const after = await api();
  assert.ok(Math.abs(after.replay.position_s - (paused.replay.position_s + 1.0)) < 0.05,
    `stepped from ${paused.replay.position_s} to ${after.replay.position_s}`);
  assert.equal(after.replay.paused, true, 'paused again after the step');
  assert.ok(stepped.time > still.time, 'the flight clock moved with the step');
  step(`stepped to ${after.replay.position_s.toFixed(2)} s`);
  assert.deepEqual(pageErrors, [], 'no script error on the page');
  console.log('ok - the page shows the recorded flight, pauses it and steps it');
} catch (error) {
  console.log(`not ok - ${error.stack}\n--- replay:\n${replay.output}\n--- ground:\n${ground.output}`);
  process.exitCode = 1;
} finally {
  if (browser) await browser.close();
  replay.kill('SIGTERM');
  ground.kill('SIGTERM');
}
