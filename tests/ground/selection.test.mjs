// The operator picks whom to film (ctest ground.selection): Debian's headless Chromium,
// driven by playwright-core, against a lock-step flight paced at real time on a field
// where the actor and a bystander walk side by side (two-walkers.yaml). In a camera tile
// that shows both, the test clicks the bystander, then the actor again; after each click
// the drone's tracker marks whom was clicked, and the bench (which knows who was under the
// click) finds that the master's fused track followed that person (metrics.json's
// selections) and never someone else once it had; every camera's sightings and the live
// frame were on whom was picked.
//
//   node selection.test.mjs --cinemesh build/dev/bin/cinemesh --out build/dev/ground-selection
import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { argument, finish, flightEnd, launchChromium, openConsole, startFlight, step, waitFor } from './browser.mjs';

const cinemesh = resolve(argument('--cinemesh', 'build/dev/bin/cinemesh'));
const out = resolve(argument('--out', 'build/dev/ground-selection'));
const scenario = join(dirname(fileURLToPath(import.meta.url)), 'two-walkers.yaml');

const flight = startFlight(cinemesh, ['--scenario', scenario, '--duration', '20', '--no-video'], out);

let browser;
let failure = null;
try {
  browser = await launchChromium();
  const { page, pageErrors, api } = await openConsole(browser, flight);
  const tall = (p) => p.box[3] >= 40;  // big enough to click without doubt

  // A camera that shows both: her box (the actor's) and his, apart.
  const seen = await waitFor('a camera tile with the actor and the bystander in it', async () => {
    const s = await api('/api/state');
    if (s.phase !== 'shoot') return null;
    for (const d of s.drones) {
      const people = (d.camera && d.camera.people) || [];
      const her = people.find((p) => p.actor && tall(p));
      const him = people.find((p) => !p.actor && tall(p) && Math.abs(p.box[0] - (her ? her.box[0] : p.box[0])) > p.box[2]);
      if (her && him) return { drone: d.id, her: her.id, him: him.id };
    }
    return null;
  }, 60);
  step(`camera ${seen.drone}: the actor is person ${seen.her}, the bystander person ${seen.him}`);

  // Clicks the centre of person `id`'s box as the tile draws it; false while the tile does not show it.
  const click = async (drone, id) => {
    const box = await page.locator(`#tile-${drone} .person[data-id="${id}"]`).boundingBox();
    if (!box) return false;
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    return true;
  };
  const picked = (number, drone, id) => async () => {
    const s = await api('/api/state');
    const selection = s.mission && s.mission.selection;
    if (!selection || selection.number < number) return null;
    const people = (s.drones[drone].camera && s.drones[drone].camera.people) || [];
    return people.some((p) => p.id === id && p.actor) ? selection : null;
  };

  // The bystander first: the drone marks him as the actor.
  await waitFor(`person ${seen.him}'s box in tile ${seen.drone}`, () => click(seen.drone, seen.him));
  const first = await waitFor('the pick of the bystander, marked in the tile', picked(1, seen.drone, seen.him), 20);
  assert.equal(first.drone, seen.drone);
  assert.equal(first.person, seen.him, 'the console named the box under the click');
  await page.screenshot({ path: join(out, 'picked-bystander.png') });
  step(`picked the bystander (person ${seen.him}) in camera ${seen.drone}`);

  // Let the team film him a while, then the actor again.
  await new Promise((r) => setTimeout(r, 6000));
  await waitFor(`person ${seen.her}'s box in tile ${seen.drone}`, () => click(seen.drone, seen.her), 20);
  await waitFor('the pick of the actor, marked in the tile', picked(2, seen.drone, seen.her), 20);
  await page.screenshot({ path: join(out, 'picked-actor.png') });
  step(`picked the actor (person ${seen.her}) again`);

  const ended = await flightEnd(flight, 120);
  assert.equal(ended.code, 0, `cinemesh run exited with ${JSON.stringify(ended)}:\n${flight.output()}`);
  const metrics = JSON.parse(readFileSync(join(out, 'metrics.json'), 'utf8'));
  const picks = metrics.selections;
  assert.equal(picks.length, 2, `two picks judged: ${JSON.stringify(picks)}`);
  assert.equal(picks[0].picked, 'bystander 0', `the first click was on the bystander: ${JSON.stringify(picks[0])}`);
  assert.equal(picks[1].picked, 'actor', `the second on the actor: ${JSON.stringify(picks[1])}`);
  for (const p of picks) {
    assert.ok(p.followed_after_s !== null && p.followed_after_s < 5, `the fused track followed the ${p.picked}: ${JSON.stringify(p)}`);
  }
  assert.equal(metrics.actor_identity_switches, 0, 'once on whom was picked, the fused track never followed another');
  for (const camera of metrics.per_camera) {
    assert.ok(camera.detection_precision >= 0.95, `camera ${camera.drone}'s sightings were on whom was picked: ${JSON.stringify(camera)}`);
  }
  assert.ok(metrics.live_actor_visible_pct >= 98, `the live frame on whom was picked: ${metrics.live_actor_visible_pct} %`);
  assert.deepEqual(metrics.collisions, []);
  assert.deepEqual(pageErrors, [], 'no script errors on the page');
  step(`the fused track followed the bystander after ${picks[0].followed_after_s.toFixed(2)} s, ` +
    `the actor after ${picks[1].followed_after_s.toFixed(2)} s; screenshots in ${out}`);
} catch (error) {
  failure = error;
}
await finish('ground.selection', flight, browser, failure);
