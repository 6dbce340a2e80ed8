// What the browser tests share: their command line, waiting, and Debian's headless
// Chromium driven by playwright-core, with nothing in the background (no network beyond
// loopback).
import { spawn } from 'node:child_process';
import { existsSync, rmSync } from 'node:fs';
import { chromium } from 'playwright-core';

export const CHROMIUM = '/usr/bin/chromium';

/// The value after `name` on the command line, or `fallback`.
export function argument(name, fallback) {
  const at = process.argv.indexOf(name);
  return at >= 0 ? process.argv[at + 1] : fallback;
}

/// A progress line with the time of day.
export const step = (text) => console.log(`[${new Date().toISOString().slice(11, 23)}] ${text}`);

/// Polls `check` every 100 ms until it returns something truthy (returned), or throws after `seconds`.
export async function waitFor(what, check, seconds = 30) {
  const deadline = Date.now() + seconds * 1000;
  for (;;) {
    const value = await check();
    if (value) return value;
    if (Date.now() > deadline) throw new Error(`timed out after ${seconds} s waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

/// Debian's Chromium, headless; exits the test (1) when it is not installed.
export async function launchChromium() {
  if (!existsSync(CHROMIUM)) {
    console.error(`${CHROMIUM} is missing: bash scripts/install-deps installs Debian's chromium`);
    process.exit(1);
  }
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    // Root in CI, and no network beyond loopback: nothing in the background.
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'],
  });
}

/// `cinemesh run RUN_ARGS --ground` into a fresh `out`, its console on a free port:
/// `output()` is what it printed so far, `finished` its exit ({code, signal}).
export function startFlight(cinemesh, runArgs, out) {
  rmSync(out, { recursive: true, force: true });
  const run = spawn(cinemesh, ['run', ...runArgs, '--ground', '--ground-listen', '127.0.0.1:0', '--out', out],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let output = '';
  run.stdout.on('data', (d) => { output += d; });
  run.stderr.on('data', (d) => { output += d; });
  const finished = new Promise((done) => run.on('exit', (code, signal) => done({ code, signal })));
  return { run, finished, output: () => output };
}

/// The flight's console in a new page of `browser` (1500 x 1000): `url`, the `page`, the
/// script errors it has thrown (`pageErrors`), and `api(path)`, a GET of the console's JSON.
export async function openConsole(browser, flight) {
  const url = await waitFor('the ground station URL', () => (flight.output().match(/ground station at (http:\S+)/) || [])[1], 60);
  step(`console at ${url}`);
  const page = await browser.newPage({ viewport: { width: 1500, height: 1000 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(url);
  const api = async (path) => (await page.request.get(url + path.replace(/^\//, ''))).json();
  return { url, page, pageErrors, api };
}

/// Whether the flight ended within `seconds`: its exit ({code, signal}).
export const flightEnd = (flight, seconds) =>
  waitFor('the flight to end', () => Promise.race([flight.finished, new Promise((r) => setTimeout(() => r(null), 200))]), seconds);

/// Reports a failed test with the end of the flight's output, then closes the browser and
/// stops the flight.
export async function finish(name, flight, browser, error) {
  if (error) {
    console.error(`${name}: FAILED: ${error.stack || error}`);
    console.error(`--- cinemesh run said:\n${flight.output().slice(-3000)}`);
    process.exitCode = 1;
  } else {
    console.log(`${name}: passed`);
  }
  if (browser) await browser.close();
  if (flight.run.exitCode === null) flight.run.kill('SIGINT');
  await flight.finished;
}
