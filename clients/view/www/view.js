// AutoDrone live view: draws what autodrone-view streams over its WebSocket
// (a binary frame of every drone and moving obstacle, JSON messages for the
// world, plans, orders, events and replies) and sends clicks back as orders
// and commands. No library, no network beyond the page's own host.
'use strict';

const PHASES = ['idle', 'charging', 'takeoff', 'perceive', 'cruise', 'descend', 'deliver', 'climb', 'land', 'failed', 'change_layer'];
const PHASE_COLOURS = ['#8c8c8c', '#bcbd22', '#17becf', '#9467bd', '#1f77b4', '#2ca02c', '#2ca02c', '#17becf', '#8c564b', '#000000', '#e377c2'];
const FRAME_MAGIC = 0x31564441, HEADER = 64, DRONE = 28, OBSTACLE = 20;

const canvas = document.getElementById('map');
const ctx = canvas.getContext('2d');
const $ = (id) => document.getElementById(id);

const state = {
  world: null, mapImage: null, frame: null, plans: new Map(), orders: new Map(), events: [],
  follow: null, followState: null, reply: null, commandReply: null, connected: false,
  view: { zoom: 1, panX: 0, panY: 0 },
  stats: { framesReceived: 0, framesDrawn: 0, bytesReceived: 0, fps: 0, drawFps: 0, bytesPerFrame: 0, lastSecond: performance.now(), inSecond: 0, drawnInSecond: 0, bytesInSecond: 0 },
  dirty: true,
};

// ---- the connection ------------------------------------------------------
let socket = null;
function connect() {
  socket = new WebSocket(`ws://${location.host}/ws`);
  socket.binaryType = 'arraybuffer';
  socket.onopen = () => { state.connected = true; $('connection').textContent = 'connected to autodrone-view'; };
  socket.onclose = () => {
    state.connected = false;
    $('connection').textContent = 'disconnected: retrying…';
    setTimeout(connect, 1000);
  };
  socket.onmessage = (m) => {
    if (typeof m.data === 'string') onText(JSON.parse(m.data));
    else onFrame(m.data);
  };
}
function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

function onText(m) {
  switch (m.op) {
    case 'world': setWorld(m); break;
    case 'plans': for (const p of m.plans) state.plans.set(p.drone, p); break;
    case 'orders': state.orders.clear(); for (const o of m.orders) state.orders.set(o.id, o); break;
    case 'events': for (const e of m.events) onEvent(e); showEvents(); break;
    case 'reply': showReply(m); break;
    case 'drone': state.followState = m.state; showFollow(); break;
  }
  state.dirty = true;
}

function onEvent(e) {
  const id = e.order;
  if (e.type === 'order_released') state.orders.set(id, { id, x: e.where.x, y: e.where.y, state: 'pending' });
  else if (e.type === 'delivered' && state.orders.has(id)) state.orders.get(id).state = 'delivered';
  else if (e.type === 'order_rejected') state.orders.set(id, { id, x: e.where.x, y: e.where.y, state: 'rejected' });
  state.events.push(e);
  if (state.events.length > 40) state.events.splice(0, state.events.length - 40);
}

function onFrame(buffer) {
  const v = new DataView(buffer);
  if (buffer.byteLength < HEADER || v.getUint32(0, true) !== FRAME_MAGIC) return;
  const n = v.getUint32(28, true), no = v.getUint32(32, true);
  if (buffer.byteLength !== HEADER + n * DRONE + no * OBSTACLE) return;
  const f = {
    seq: v.getUint32(4, true), simTime: v.getFloat64(8, true), rtf: v.getFloat32(16, true), speed: v.getFloat32(20, true),
    paused: v.getUint8(24) !== 0, finished: v.getUint8(25) !== 0,
    orders: v.getUint32(36, true), pending: v.getUint32(40, true), delivered: v.getUint32(44, true), rejected: v.getUint32(48, true),
    collisions: v.getUint32(52, true), separationLosses: v.getUint32(56, true),
    n, id: new Int32Array(n), x: new Float32Array(n), y: new Float32Array(n), z: new Float32Array(n), heading: new Float32Array(n),
    groundSpeed: new Float32Array(n), phase: new Uint8Array(n), battery: new Uint8Array(n), flags: new Uint8Array(n), base: new Uint8Array(n),
    movers: [],
  };
  for (let i = 0, at = HEADER; i < n; ++i, at += DRONE) {
    f.id[i] = v.getInt32(at, true);
    f.x[i] = v.getFloat32(at + 4, true); f.y[i] = v.getFloat32(at + 8, true); f.z[i] = v.getFloat32(at + 12, true);
    f.heading[i] = v.getFloat32(at + 16, true); f.groundSpeed[i] = v.getFloat32(at + 20, true);
    f.phase[i] = v.getUint8(at + 24); f.battery[i] = v.getUint8(at + 25); f.flags[i] = v.getUint8(at + 26); f.base[i] = v.getUint8(at + 27);
  }
  for (let k = 0, at = HEADER + n * DRONE; k < no; ++k, at += OBSTACLE)
    f.movers.push({ x: v.getFloat32(at, true), y: v.getFloat32(at + 4, true), w: v.getFloat32(at + 8, true), d: v.getFloat32(at + 12, true), h: v.getFloat32(at + 16, true) });
  state.frame = f;
  state.stats.framesReceived++;
  state.stats.inSecond++;
  state.stats.bytesReceived += buffer.byteLength;
  state.stats.bytesInSecond += buffer.byteLength;
  state.dirty = true;
  showStatus();
}

// ---- the map ---------------------------------------------------------------
function setWorld(w) {
  state.world = w;
  $('title').textContent = `AutoDrone: ${w.scenario}`;
  // One pixel a cell, shaded by height (light low, dark tall, walls darkest).
  const img = document.createElement('canvas');
  img.width = w.width; img.height = w.height;
  const c = img.getContext('2d');
  const data = c.createImageData(w.width, w.height);
  data.data.fill(255);
  let lo = Infinity, hi = 0;
  for (const r of w.blocked) if (r.height_m < 1e8) { lo = Math.min(lo, r.height_m); hi = Math.max(hi, r.height_m); }
  for (const r of w.blocked) {
    let shade;
    if (r.height_m >= 1e8) shade = [70, 78, 90];
    else { const t = hi > lo ? (r.height_m - lo) / (hi - lo) : 0.5; const g = 205 - 95 * t; shade = [g, g + 4, g + 10]; }
    for (let i = r.start; i < r.start + r.length; ++i) {
      const x = i % w.width, y = Math.floor(i / w.width);
      const at = ((w.height - 1 - y) * w.width + x) * 4;
      data.data[at] = shade[0]; data.data[at + 1] = shade[1]; data.data[at + 2] = shade[2];
    }
  }
  c.putImageData(data, 0, 0);
  state.mapImage = img;
  state.dirty = true;
}

// World metres to canvas pixels and back, with the zoom and pan.
function transform() {
  const w = state.world;
  const cw = canvas.width, ch = canvas.height, margin = 12;
  const base = Math.min((cw - 2 * margin) / w.width_m, (ch - 2 * margin) / w.height_m);
  const s = base * state.view.zoom;
  const ox = (cw - w.width_m * s) / 2 + state.view.panX, oy = (ch - w.height_m * s) / 2 + state.view.panY;
  return { s, ox, oy, toPx: (x, y) => [ox + x * s, oy + (w.height_m - y) * s], toWorld: (px, py) => [(px - ox) / s, w.height_m - (py - oy) / s] };
}

function resize() {
  const r = canvas.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(r.width * dpr));
  canvas.height = Math.max(1, Math.round(r.height * dpr));
  state.dirty = true;
}

function draw() {
  state.dirty = false;
  ctx.fillStyle = '#f4f5f7';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (!state.world) {
    ctx.fillStyle = '#555'; ctx.font = '16px sans-serif';
    ctx.fillText('waiting for the World topic of an AutoDrone server…', 20, 30);
    return;
  }
  const T = transform(), w = state.world;
  ctx.imageSmoothingEnabled = false;
  const [mx, my] = T.toPx(0, w.height_m);
  ctx.drawImage(state.mapImage, mx, my, w.width_m * T.s, w.height_m * T.s);
  ctx.strokeStyle = '#999'; ctx.lineWidth = 1; ctx.strokeRect(mx, my, w.width_m * T.s, w.height_m * T.s);
  const f = state.frame;
  if (f) {
    ctx.fillStyle = 'rgba(148,103,189,0.7)';
    for (const o of f.movers) { const [x, y] = T.toPx(o.x - o.w / 2, o.y + o.d / 2); ctx.fillRect(x, y, o.w * T.s, o.d * T.s); }
  }
  // Plans: every leg faintly (one path for all), with its deflection points
  // when zoomed in; the followed one bold, with its stops and goal.
  const fewDrones = !f || f.n <= 3000;
  if (fewDrones) {
    ctx.beginPath();
    for (const p of state.plans.values()) {
      if (p.leg.length < 2) continue;
      p.leg.forEach((q, i) => { const [x, y] = T.toPx(q.x, q.y); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    }
    ctx.strokeStyle = 'rgba(31,119,180,0.35)';
    ctx.lineWidth = 1;
    ctx.stroke();
    if (T.s > 1) {
      ctx.beginPath();
      for (const p of state.plans.values())
        for (let i = 1; i + 1 < p.leg.length; ++i) { const [x, y] = T.toPx(p.leg[i].x, p.leg[i].y); ctx.moveTo(x + 2, y); ctx.arc(x, y, 2, 0, 7); }
      ctx.fillStyle = 'rgba(31,119,180,0.6)';
      ctx.fill();
    }
  }
  const fp = state.follow === null ? null : state.plans.get(state.follow);
  if (fp) {
    if (fp.leg.length >= 2) {
      ctx.beginPath();
      fp.leg.forEach((q, i) => { const [x, y] = T.toPx(q.x, q.y); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
      ctx.strokeStyle = 'rgba(214,39,40,0.95)';
      ctx.lineWidth = 2.5;
      ctx.stroke();
      ctx.fillStyle = '#d62728';
      for (let i = 1; i + 1 < fp.leg.length; ++i) { const [x, y] = T.toPx(fp.leg[i].x, fp.leg[i].y); ctx.beginPath(); ctx.arc(x, y, 3.5, 0, 7); ctx.fill(); }
    }
    ctx.fillStyle = '#555';
    for (const s of fp.stops) { const [x, y] = T.toPx(s.x, s.y); ctx.fillRect(x - 2, y - 2, 4, 4); }
    const [gx, gy] = T.toPx(fp.goal.x, fp.goal.y);
    ctx.strokeStyle = '#d62728'; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(gx, gy, 6, 0, 7); ctx.stroke();
  }
  // Orders: pending orange squares, delivered green and rejected red dots; one path a kind.
  for (const [kind, colour] of [['delivered', 'rgba(44,160,44,0.7)'], ['rejected', '#d62728'], ['pending', '#ff7f0e']]) {
    ctx.beginPath();
    for (const o of state.orders.values()) {
      if (o.state !== kind) continue;
      const [x, y] = T.toPx(o.x, o.y);
      if (kind === 'pending') ctx.rect(x - 3, y - 3, 6, 6); else { ctx.moveTo(x + 2.5, y); ctx.arc(x, y, 2.5, 0, 7); }
    }
    ctx.fillStyle = colour;
    ctx.fill();
  }
  // Many bases: smaller marks, and names only when zoomed in.
  const labelled = w.bases.length <= 30 || T.s > 2, r = w.bases.length <= 100 || T.s > 2 ? 6 : 3;
  for (const b of w.bases) {
    const [x, y] = T.toPx(b.position.x, b.position.y);
    ctx.fillStyle = '#000'; ctx.fillRect(x - r, y - r, 2 * r, 2 * r);
    ctx.fillStyle = '#ffdd00'; ctx.fillRect(x - r + 2, y - r + 2, 2 * r - 4, 2 * r - 4);
    if (labelled) { ctx.fillStyle = '#000'; ctx.font = '11px sans-serif'; ctx.fillText(b.name, x + 8, y - 6); }
  }
  if (f) drawDrones(f, T);
  state.stats.framesDrawn++;
  state.stats.drawnInSecond++;
}

function drawDrones(f, T) {
  // One path a phase colour: thousands of drones in a dozen fills.
  const big = f.n <= 2000;
  for (let phase = 2; phase < PHASES.length; ++phase) {
    ctx.beginPath();
    let any = false;
    for (let i = 0; i < f.n; ++i) {
      if (f.phase[i] !== phase) continue;  // idle and charging drones (0, 1) sit on their pads
      any = true;
      const [x, y] = T.toPx(f.x[i], f.y[i]);
      if (!big) { ctx.rect(x - 1.5, y - 1.5, 3, 3); continue; }
      const a = -f.heading[i] * Math.PI / 180;
      ctx.moveTo(x + 7 * Math.cos(a), y + 7 * Math.sin(a));
      ctx.lineTo(x + 4 * Math.cos(a + 2.5), y + 4 * Math.sin(a + 2.5));
      ctx.lineTo(x + 4 * Math.cos(a - 2.5), y + 4 * Math.sin(a - 2.5));
      ctx.closePath();
    }
    if (!any) continue;
    ctx.fillStyle = PHASE_COLOURS[phase];
    ctx.fill();
  }
  // Altitude and battery beside each flying drone when there is room for them.
  if (f.n <= 300 || T.s > 3) {
    ctx.fillStyle = '#333';
    ctx.font = '10px sans-serif';
    for (let i = 0; i < f.n; ++i) {
      if (f.phase[i] < 2) continue;
      const [x, y] = T.toPx(f.x[i], f.y[i]);
      ctx.fillText(`${Math.round(f.z[i])} m · ${Math.round(f.battery[i] / 2.55)} %`, x + 8, y + 12);
    }
  }
  const k = state.follow === null ? -1 : f.id.indexOf(state.follow);
  if (k >= 0) {
    const [x, y] = T.toPx(f.x[k], f.y[k]);
    ctx.strokeStyle = '#d62728'; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(x, y, 10, 0, 7); ctx.stroke();
  }
}

function frameLoop() {
  if (state.dirty) {
    const t0 = performance.now();
    draw();
    const ms = performance.now() - t0;
    state.stats.drawMs = state.stats.drawMs === undefined ? ms : 0.9 * state.stats.drawMs + 0.1 * ms;
  }
  const now = performance.now(), st = state.stats;
  if (now - st.lastSecond >= 1000) {
    const secs = (now - st.lastSecond) / 1000;
    st.fps = st.inSecond / secs; st.drawFps = st.drawnInSecond / secs;
    st.bytesPerFrame = st.inSecond ? st.bytesInSecond / st.inSecond : 0;
    st.inSecond = 0; st.drawnInSecond = 0; st.bytesInSecond = 0; st.lastSecond = now;
    $('fps').textContent = `${st.fps.toFixed(1)} · ${Math.round(st.bytesPerFrame)}`;
  }
  requestAnimationFrame(frameLoop);
}

// ---- the side panel ------------------------------------------------------
function showStatus() {
  const f = state.frame;
  $('sim-time').textContent = `${f.simTime.toFixed(1)} s`;
  $('rtf').textContent = `x${f.rtf.toFixed(1)} (asked ${f.speed === 0 ? 'as fast as possible' : 'x' + f.speed})`;
  $('run-state').textContent = f.finished ? 'finished' : f.paused ? 'paused' : 'running';
  let flying = 0;
  for (let i = 0; i < f.n; ++i) flying += f.phase[i] > 1 && f.phase[i] !== 9;
  $('drones').textContent = `${f.n} (${flying} flying)`;
  $('orders').textContent = `${f.orders} (${f.pending} pending)`;
  $('delivered').textContent = `${f.delivered} / ${f.rejected}`;
  $('incidents').textContent = `${f.collisions} / ${f.separationLosses}`;
  if (state.follow !== null && state.followState) showFollow();
}

function showEvents() {
  const list = $('events');
  list.textContent = '';
  for (const e of state.events.slice(-15).reverse()) {
    const li = document.createElement('li');
    li.textContent = `${e.time.toFixed(1)} s ${e.type}${e.drone >= 0 ? ' drone ' + e.drone : ''}${e.order ? ' ' + e.order : ''}${e.detail ? ': ' + e.detail : ''}`;
    list.appendChild(li);
  }
}

function showReply(m) {
  if (m.kind !== 'order') {
    state.commandReply = m;
    const c = $('command-reply');
    c.className = m.accepted ? 'accepted' : 'rejected';
    c.textContent = m.accepted ? `${m.subject}: done` : `refused: ${m.reason}`;
    return;
  }
  state.reply = m;
  const r = $('reply');
  r.className = m.accepted ? 'accepted' : 'rejected';
  r.textContent = m.accepted ? `accepted: ${m.subject}` : `rejected${m.subject ? ' (' + m.subject + ')' : ''}: ${m.reason}`;
}

function showFollow() {
  const s = state.followState;
  if (!s || s.id !== state.follow) return;
  $('follow-box').hidden = false;
  $('follow-id').textContent = s.id;
  $('follow-state').textContent =
    `phase      ${s.phase}${s.returning ? ' (returning)' : ''}\n` +
    `position   ${s.x.toFixed(1)}, ${s.y.toFixed(1)} m\n` +
    `altitude   ${s.z.toFixed(1)} m (vz ${s.vz.toFixed(1)} m/s)\n` +
    `speed      ${Math.hypot(s.vx, s.vy).toFixed(1)} m/s, heading ${s.heading_deg.toFixed(0)}°\n` +
    `battery    ${(100 * s.battery_fraction).toFixed(0)} % (${s.battery_wh.toFixed(1)} Wh)\n` +
    `order      ${s.order || '–'} (${s.payload_kg.toFixed(2)} kg)\n` +
    `base       ${s.base}`;
}

function legend() {
  const el = $('legend');
  PHASES.forEach((p, i) => {
    if (i < 2) return;
    const s = document.createElement('span');
    s.innerHTML = `<i style="background:${PHASE_COLOURS[i]}"></i>${p.replace('_', ' ')}`;
    el.appendChild(s);
  });
  for (const [c, t] of [['#ff7f0e', 'pending order'], ['#2ca02c', 'delivered'], ['#d62728', 'rejected'], ['rgba(148,103,189,0.7)', 'moving obstacle']]) {
    const s = document.createElement('span');
    s.innerHTML = `<i style="background:${c}"></i>${t}`;
    el.appendChild(s);
  }
}

// ---- input -----------------------------------------------------------------
let drag = null;
canvas.addEventListener('mousedown', (e) => { drag = { x: e.clientX, y: e.clientY, panX: state.view.panX, panY: state.view.panY, moved: false }; });
window.addEventListener('mousemove', (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  if (Math.hypot(dx, dy) > 4) drag.moved = true;
  if (drag.moved) {
    const dpr = window.devicePixelRatio || 1;
    state.view.panX = drag.panX + dx * dpr; state.view.panY = drag.panY + dy * dpr; state.dirty = true;
  }
});
// Hovering a drone shows what the frame says of it.
canvas.addEventListener('mousemove', (e) => {
  const tip = $('tip');
  const i = state.world && state.frame ? droneAt(e) : -1;
  if (i < 0) { tip.hidden = true; return; }
  const f = state.frame;
  tip.hidden = false;
  tip.style.left = `${e.offsetX + 14}px`;
  tip.style.top = `${e.offsetY + 10}px`;
  tip.textContent = `drone ${f.id[i]}: ${PHASES[f.phase[i]].replace('_', ' ')}${f.flags[i] & 1 ? ', returning' : ''}; ` +
    `${f.z[i].toFixed(0)} m up, ${f.groundSpeed[i].toFixed(1)} m/s, heading ${f.heading[i].toFixed(0)}°, battery ${Math.round(f.battery[i] / 2.55)} %`;
});
canvas.addEventListener('mouseleave', () => { $('tip').hidden = true; });
window.addEventListener('mouseup', (e) => {
  const d = drag; drag = null;
  if (!d || d.moved || !state.world || e.target !== canvas) return;
  click(e);
});
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  const factor = Math.exp(-e.deltaY * 0.0015);
  const r = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
  const px = (e.clientX - r.left) * dpr, py = (e.clientY - r.top) * dpr;
  const before = transform().toWorld(px, py);
  state.view.zoom = Math.min(200, Math.max(0.5, state.view.zoom * factor));
  const [ax, ay] = transform().toPx(before[0], before[1]);
  state.view.panX += px - ax; state.view.panY += py - ay;
  state.dirty = true;
}, { passive: false });

// The flying drone under the mouse (within 10 px), or -1.
function droneAt(e) {
  const r = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
  const px = (e.clientX - r.left) * dpr, py = (e.clientY - r.top) * dpr;
  const T = transform(), f = state.frame;
  let best = -1, bestD = 10 * dpr;
  for (let i = 0; f && i < f.n; ++i) {
    if (f.phase[i] === 0 || f.phase[i] === 1) continue;
    const [x, y] = T.toPx(f.x[i], f.y[i]);
    const d = Math.hypot(x - px, y - py);
    if (d < bestD) { bestD = d; best = i; }
  }
  return best;
}

function click(e) {
  const r = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
  const px = (e.clientX - r.left) * dpr, py = (e.clientY - r.top) * dpr;
  const T = transform();
  const hit = droneAt(e);
  if (hit >= 0) { follow(state.frame.id[hit]); return; }
  const [x, y] = T.toWorld(px, py);
  const payload = parseFloat($('payload').value);
  state.reply = null;
  $('reply').className = 'muted';
  $('reply').textContent = `ordering a delivery at (${x.toFixed(1)}, ${y.toFixed(1)}) m…`;
  send({ op: 'order', x, y, payload_kg: Number.isFinite(payload) ? payload : 0.5 });
}

function follow(id) {
  state.follow = id;
  state.followState = null;
  send({ op: 'follow', drone: id });
  $('follow-box').hidden = false;
  $('follow-id').textContent = id;
  $('follow-state').textContent = 'waiting for its state…';
  state.dirty = true;
}
$('unfollow').onclick = () => { state.follow = null; send({ op: 'follow' }); $('follow-box').hidden = true; state.dirty = true; };
$('pause').onclick = () => send({ op: 'command', command: 'pause' });
$('resume').onclick = () => send({ op: 'command', command: 'resume' });
$('step').onclick = () => send({ op: 'command', command: 'step', steps: Number($('steps').value) });
$('speed').onclick = () => send({ op: 'command', command: 'speed', value: parseFloat($('speed-value').value) || 0 });

// For tests and the curious: the page's counters and state.
window.autodrone = {
  stats: () => ({ ...state.stats, connected: state.connected, world: !!state.world, drones: state.frame ? state.frame.n : 0,
                  simTime: state.frame ? state.frame.simTime : null, paused: state.frame ? state.frame.paused : null,
                  orders: state.orders.size, plans: state.plans.size, reply: state.reply, commandReply: state.commandReply, follow: state.follow,
                  followState: state.followState }),
  toPx: (x, y) => { const T = transform(), r = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1; const [px, py] = T.toPx(x, y); return [r.left + px / dpr, r.top + py / dpr]; },
  drone: (i) => state.frame && i < state.frame.n ? { id: state.frame.id[i], x: state.frame.x[i], y: state.frame.y[i], phase: PHASES[state.frame.phase[i]] } : null,
};

window.addEventListener('resize', resize);
legend();
resize();
connect();
requestAnimationFrame(frameLoop);
