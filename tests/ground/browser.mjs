// What the browser tests share: their command line, waiting, and Debian's headless
// Chromium driven by playwright-core, with nothing in the background (no network beyond
// loopback).
import { existsSync } from 'node:fs';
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
