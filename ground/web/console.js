// The ground station's console: polls /api/state, draws the map and the cameras, and
// sends the operator's changes. No library, nothing fetched from elsewhere.
'use strict';

const POLL_MS = 250;
const DRONE_COLOURS = ['#4da3ff', '#ff6b6b', '#6bd66b', '#d98cff', '#ffa64d', '#4dd9d9', '#ff8cc6', '#c6c64d'];
const $ = (id) => document.getElementById(id);

// What the page has drawn, for whoever tests it.
const progress = { states: 0, mapDraws: 0, cameraUpdates: 0, lastError: null };
window.cinemesh = progress;

let world = null;
let state = null;
let formFilled = false;
const cameraStamps = new Map();

function colour(i) { return DRONE_COLOURS[i % DRONE_COLOURS.length]; }
function fixed(v, digits = 1) { return typeof v === 'number' ? v.toFixed(digits) : '–'; }

async function getJson(path) {
  const response = await fetch(path, { cache: 'no-store' });
  if (!response.ok) throw new Error(`${path}: ${response.status}`);
  return response.json();
}

// --- The map -------------------------------------------------------------------------

function mapTransform(canvas) {
  const min = world.bounds.min, max = world.bounds.max;
  const scale = Math.min(canvas.width / (max[0] - min[0]), canvas.height / (max[1] - min[1]));
  return {
    scale,
    x: (x) => (x - min[0]) * scale,
    y: (y) => canvas.height - (y - min[1]) * scale,  // north up
  };
}

function drawObstacles(ctx, t) {
  for (const o of world.obstacles) {
    ctx.fillStyle = `rgba(77, 107, 69, ${0.35 + 0.65 * o.occupancy})`;
    ctx.beginPath();
    if (o.shape === 'circle') {
      ctx.arc(t.x(o.x), t.y(o.y), o.r * t.scale, 0, 2 * Math.PI);
    } else {
      const c = Math.cos(o.yaw), s = Math.sin(o.yaw);
      const corners = [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([a, b]) => [
        o.x + a * o.hx * c - b * o.hy * s, o.y + a * o.hx * s + b * o.hy * c]);
      corners.forEach(([x, y], k) => (k ? ctx.lineTo(t.x(x), t.y(y)) : ctx.moveTo(t.x(x), t.y(y))));
      ctx.closePath();
    }
    ctx.fill();
  }
}

function drawPath(ctx, t, points, style, width, dash = []) {
  if (!points || points.length < 2) return;
  ctx.strokeStyle = style;
  ctx.lineWidth = width;
  ctx.setLineDash(dash);
  ctx.beginPath();
  points.forEach((p, k) => (k ? ctx.lineTo(t.x(p[0]), t.y(p[1])) : ctx.moveTo(t.x(p[0]), t.y(p[1]))));
  ctx.stroke();
  ctx.setLineDash([]);
}

function drawMap() {
  const canvas = $('map');
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const t = mapTransform(canvas);
  drawObstacles(ctx, t);
  for (const d of world.launches.map((p, i) => ({ p, i }))) {
    ctx.strokeStyle = colour(d.i);
    ctx.strokeRect(t.x(d.p[0]) - 4, t.y(d.p[1]) - 4, 8, 8);
  }
  if (state.actor) {
    drawPath(ctx, t, state.actor.forecast, '#ffd24d', 2, [4, 3]);
    const p = state.actor.position;
    ctx.fillStyle = '#ffd24d';
    ctx.beginPath();
    ctx.arc(t.x(p[0]), t.y(p[1]), 6, 0, 2 * Math.PI);
    ctx.fill();
  }
  for (const d of state.drones) {
    drawPath(ctx, t, d.trajectory, colour(d.id), 1.5);
    for (const v of d.viewpoints || []) {
      ctx.strokeStyle = colour(d.id);
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.arc(t.x(v[0]), t.y(v[1]), 3, 0, 2 * Math.PI);
      ctx.stroke();
    }
    if (!d.position) continue;
    const x = t.x(d.position[0]), y = t.y(d.position[1]);
    ctx.save();
    ctx.translate(x, y);
    ctx.rotate(-d.yaw);
    ctx.fillStyle = colour(d.id);
    ctx.beginPath();
    ctx.moveTo(10, 0);
    ctx.lineTo(-6, 6);
    ctx.lineTo(-6, -6);
    ctx.closePath();
    ctx.fill();
    ctx.restore();
    ctx.fillStyle = '#fff';
    ctx.fillText(String(d.id), x + 8, y - 8);
    if (state.live && state.live.camera === d.id) {
      ctx.strokeStyle = '#e33';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(x, y, 13, 0, 2 * Math.PI);
      ctx.stroke();
    }
  }
  progress.mapDraws += 1;
}

// --- Cameras, drones, figures --------------------------------------------------------

function describeRules() {
  if (world.lattice_follows_heading) return;
  const form = $('weights-form');
  for (const name of ['action_line', 'action_line_side']) {
    form.elements[name].disabled = true;
    form.elements[name].title = 'the 180° rule is relative to the actor\'s heading: it needs a scenario with lattice.frame: heading';
  }
}

function buildTiles() {
  const tiles = $('tiles');
  const pin = $('pin');
  for (let i = 0; i < world.drones; i += 1) {
    const tile = document.createElement('div');
    tile.className = 'tile';
    tile.id = `tile-${i}`;
    tile.innerHTML = `<img alt="camera ${i}"><div class="people"></div><span>camera ${i}</span>`;
    tile.title = 'click a person to film them: the drones take whom you click for the actor';
    tile.addEventListener('click', (event) => pickPerson(i, tile, event));
    tiles.appendChild(tile);
    const option = document.createElement('option');
    option.value = String(i);
    option.textContent = `camera ${i}`;
    pin.appendChild(option);
  }
}

// Where a tile's image is drawn in it (object-fit: contain): its scale and offset [CSS px].
function imagePlacement(tile) {
  const img = tile.querySelector('img');
  if (!img.naturalWidth || !img.naturalHeight) return null;
  const scale = Math.min(tile.clientWidth / img.naturalWidth, tile.clientHeight / img.naturalHeight);
  return {
    scale,
    left: (tile.clientWidth - img.naturalWidth * scale) / 2,
    top: (tile.clientHeight - img.naturalHeight * scale) / 2,
    width: img.naturalWidth,
    height: img.naturalHeight,
  };
}

// The people the drone's tracker follows in its image, the actor marked, over the tile.
function drawPeople(tile, people) {
  const layer = tile.querySelector('.people');
  const place = imagePlacement(tile);
  layer.replaceChildren();
  if (!place) return;
  for (const person of people) {
    const [x, y, w, h] = person.box;
    const box = document.createElement('div');
    box.className = person.actor ? 'person actor' : 'person';
    box.dataset.id = String(person.id);
    box.style.left = `${place.left + x * place.scale}px`;
    box.style.top = `${place.top + y * place.scale}px`;
    box.style.width = `${w * place.scale}px`;
    box.style.height = `${h * place.scale}px`;
    layer.appendChild(box);
  }
}

// A click on a tile: the person under it in that drone's image is the actor from now on.
function pickPerson(drone, tile, event) {
  const place = imagePlacement(tile);
  if (!place) return;
  const bounds = tile.getBoundingClientRect();
  const x = (event.clientX - bounds.left - tile.clientLeft - place.left) / place.scale;
  const y = (event.clientY - bounds.top - tile.clientTop - place.top) / place.scale;
  if (x < 0 || y < 0 || x >= place.width || y >= place.height) return;
  post('/api/mission', { command: 'select', drone, x: Math.round(x * 10) / 10, y: Math.round(y * 10) / 10 });
}

function updateCameras() {
  const live = state.live ? state.live.camera : null;
  for (const d of state.drones) {
    const tile = $(`tile-${d.id}`);
    if (!tile) continue;
    tile.classList.toggle('live', d.id === live);
    if (d.camera && cameraStamps.get(d.id) !== d.camera.stamp) {
      cameraStamps.set(d.id, d.camera.stamp);
      tile.querySelector('img').src = `/api/camera/${d.id}.jpg?t=${d.camera.stamp}`;
      tile.dataset.frames = String(Number(tile.dataset.frames || 0) + 1);
      progress.cameraUpdates += 1;
      if (d.id === live) $('live-image').src = `/api/camera/${d.id}.jpg?t=${d.camera.stamp}`;
    }
    drawPeople(tile, d.camera ? d.camera.people || [] : []);
  }
  const pinned = state.settings ? state.settings.pinned_camera : null;
  $('live-caption').textContent = live === null ? 'no cut yet'
    : `camera ${live}${pinned === live ? ' (pinned)' : ''}, score ${fixed(state.live.score, 2)}, since ${fixed(state.live.since)} s`;
}

function updateDrones() {
  const body = $('drones').querySelector('tbody');
  body.innerHTML = '';
  for (const d of state.drones) {
    const row = document.createElement('tr');
    row.id = `drone-${d.id}`;
    const cells = [
      [`<span style="color:${colour(d.id)}">■</span> ${d.id}`, false],
      [d.flying_state || '–', false],
      [d.failsafe || '–', d.failsafe && d.failsafe !== 'nominal'],
      [d.battery_percent !== undefined ? `${d.battery_percent} %` : '–', false],
      [d.position ? `${fixed(d.position[2])} m` : '–', false],
      [d.speed !== undefined ? `${fixed(d.speed)} m/s` : '–', false],
    ];
    for (const [html, alert] of cells) {
      const cell = document.createElement('td');
      cell.innerHTML = html;
      if (alert) cell.className = 'alert';
      row.appendChild(cell);
    }
    body.appendChild(row);
  }
}

function updateFigures() {
  $('scenario').textContent = `${world.scenario}, ${world.drones} drones`;
  $('time').textContent = fixed(state.time);
  $('phase').textContent = state.phase;
  $('live-camera').textContent = state.live ? `camera ${state.live.camera}` : '–';
  $('plan-cost').textContent = state.plan ? fixed(state.plan.total_cost, 2) : '–';
  $('settings-version').textContent = state.settings ? `v${state.settings.version}` : '–';
  $('seen-by').textContent = state.actor && state.actor.seen_by >= 0 ? `${state.actor.seen_by} cameras` : '–';
  $('closest').textContent = fixed(state.figures.closest_drones_m);
  const log = $('log');
  log.innerHTML = '';
  for (const entry of state.log.slice().reverse()) {
    const item = document.createElement('li');
    item.className = entry.level;
    item.textContent = `${new Date(entry.wall * 1000).toLocaleTimeString()} ${entry.text}`;
    log.appendChild(item);
  }
}

function fillForm(settings) {
  const form = $('weights-form');
  for (const [name, value] of Object.entries(settings.weights)) form.elements[name].value = value;
  for (const [name, value] of Object.entries(settings.rules)) form.elements[name].value = value;
  $('pin').value = settings.pinned_camera === null ? '' : String(settings.pinned_camera);
}

// --- The operator's requests ---------------------------------------------------------

async function post(path, body) {
  const status = $('request-status');
  try {
    const response = await fetch(path, {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
    });
    const answer = await response.json();
    if (!response.ok) throw new Error(answer.error || `${response.status}`);
    status.className = 'ok';
    if (answer.changed !== undefined) {
      status.textContent = answer.changed === 'nothing' ? 'nothing changed' : `sent change #${answer.change}: ${answer.changed}`;
    } else if (answer.sent !== undefined) {
      status.textContent = `sent ${answer.sent}`;
    } else {
      status.textContent = `replay: ${answer.paused ? 'paused' : 'playing'} x${answer.rate}`;
    }
    return answer;
  } catch (error) {
    status.className = 'error';
    status.textContent = `refused: ${error.message}`;
    progress.lastError = error.message;
    return null;
  }
}

function formSettings() {
  const form = $('weights-form');
  const number = (name) => Number(form.elements[name].value);
  const weights = {};
  for (const name of ['diversity', 'collision', 'visibility', 'obstacle', 'occlusion', 'prior']) weights[name] = number(name);
  const rules = {};
  for (const name of ['no_overhead', 'no_overhead_max_deg', 'action_line', 'preferred_distance', 'distance']) rules[name] = number(name);
  rules.action_line_side = form.elements.action_line_side.value;
  if (form.elements.action_line.disabled) {  // not this scenario's to change
    delete rules.action_line;
    delete rules.action_line_side;
  }
  return { weights, rules };
}

function wireControls() {
  $('weights-form').addEventListener('submit', async (event) => {
    event.preventDefault();
    const answer = await post('/api/settings', formSettings());
    if (answer) fillForm(answer.settings);
  });
  $('pin').addEventListener('change', () => {
    const value = $('pin').value;
    post('/api/pin', { camera: value === '' ? null : Number(value) });
  });
  // A replay's bar (`cinemesh replay`): play or pause, one step while paused, the rate.
  const rate = () => Number($('replay-rate').value);
  $('replay-play').addEventListener('click', () => {
    post('/api/replay', { paused: !(state.replay && state.replay.paused), rate: rate() });
  });
  $('replay-step').addEventListener('click', () => post('/api/replay', { paused: true, step_s: 1, rate: rate() }));
  $('replay-rate').addEventListener('change', () => post('/api/replay', { rate: rate() }));
  $('land-all').addEventListener('click', () => {
    if (window.confirm('Land every drone where it is, now?')) post('/api/land-all', {});
  });
  // The mission's commands; the two that name a drone take the one selected.
  for (const button of document.querySelectorAll('button.mission')) {
    button.addEventListener('click', () => {
      const body = { command: button.dataset.command };
      if (button.dataset.drone) body.drone = Number($('mission-drone').value);
      if (body.command === 'emergency' && !window.confirm(`Stop drone ${body.drone}'s motors now? It falls.`)) return;
      post('/api/mission', body);
    });
  }
}

function updateReplay() {
  const r = state.replay;
  $('replay-bar').hidden = !r;
  if (!r) return;
  $('replay-file').textContent = r.file;
  $('replay-position').textContent = `${fixed(r.position_s)} / ${fixed(r.length_s)}${r.ended ? ' (end)' : ''}`;
  $('replay-play').textContent = r.paused ? 'Play' : 'Pause';
  $('replay-step').disabled = !r.paused || r.ended;
}

function updateMission() {
  const select = $('mission-drone');
  if (select.options.length !== state.drones.length) {
    select.innerHTML = state.drones.map((d) => `<option value="${d.id}">${d.id}</option>`).join('');
  }
  const m = state.mission;
  if (!m) return;
  const orders = m.orders.map((o, i) => (o === 'fly' ? '' : ` drone ${i}: ${o};`)).join('');
  $('mission-status').textContent = `${m.phase} since t ${fixed(m.since)} s (${m.decided_by}: ${m.reason})${orders}`;
  $('preflight').textContent = m.go ? 'preflight: go' : `preflight: no-go: ${m.no_go}`;
  $('preflight').className = m.go ? 'ok' : 'alert';
}

// --- The loop ------------------------------------------------------------------------

async function poll() {
  try {
    state = await getJson('/api/state');
    progress.states += 1;
    $('connection').className = 'ok';
    $('connection').textContent = 'live';
    if (state.settings && !formFilled) {
      fillForm(state.settings);
      formFilled = true;
    }
    drawMap();
    updateCameras();
    updateDrones();
    updateMission();
    updateReplay();
    updateFigures();
  } catch (error) {
    $('connection').className = 'bad';
    $('connection').textContent = `no data (${error.message})`;
  }
  setTimeout(poll, POLL_MS);
}

async function start() {
  for (;;) {
    try {
      world = await getJson('/api/world');
      break;
    } catch (error) {
      $('connection').textContent = `no data (${error.message})`;
      await new Promise((resolve) => setTimeout(resolve, 1000));
    }
  }
  buildTiles();
  describeRules();
  wireControls();
  poll();
}

start();
