// The live view of `mpcue serve --http` (docs/live-view.md): frames arrive as Server-Sent Events
// (/events, about 30 per second); the 3D scene, the traces and the figures are drawn from the
// newest. window.mpcueLive exposes what was received, for the browser test.
'use strict';

(function () {
  const TRACE_LENGTH = 300;  // samples kept: 10 s at 30 frames per second
  const COLOURS = { vehicle: '#9aa5b1', reference: '#4ea1ff', platform: '#ff9d3b' };
  const LEG_COLOURS = ['#e6194b', '#3cb44b', '#ffe119', '#4363d8', '#f58231', '#911eb4'];

  const live = { frames: 0, last: null, platform: null, scene: false, traces: [], commands: [] };
  window.mpcueLive = live;

  const $ = (id) => document.getElementById(id);
  let token = document.body.dataset.token || new URLSearchParams(location.search).get('token') || '';
  if (token.startsWith('__')) token = '';  // a page not served by mpcue
  if (!token) $('token-field').hidden = false;

  // ---- Buttons: the same operator commands as the control port (park, resume, stop) ----
  async function command(name) {
    if (!token) token = $('token').value.trim();
    const headers = token ? { 'X-Mpcue-Token': token } : {};
    try {
      const r = await fetch('/api/' + name, { method: 'POST', headers });
      $('command-result').textContent = r.ok ? name + ': sent' : name + ': ' + (await r.text()).trim();
      live.commands.push({ name, status: r.status });
    } catch (e) {
      $('command-result').textContent = name + ': ' + e;
    }
  }
  for (const name of ['park', 'resume', 'stop']) $(name).addEventListener('click', () => command(name));

  // ---- Traces: canvas 2D, a ring of the last TRACE_LENGTH frames ----
  const history = [];
  function drawTrace(canvas, series, limits) {
    const g = canvas.getContext('2d');
    const w = canvas.width, h = canvas.height;
    g.clearRect(0, 0, w, h);
    let lo = Infinity, hi = -Infinity;
    for (const s of series) for (const v of s.values) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    for (const l of limits) { lo = Math.min(lo, l); hi = Math.max(hi, l); }
    if (!isFinite(lo)) { lo = -1; hi = 1; }
    if (!limits.length) { const m = Math.max(Math.abs(lo), Math.abs(hi), 0.5); lo = -m; hi = m; }
    const pad = 0.08 * (hi - lo || 1);
    lo -= pad; hi += pad;
    const y = (v) => h - ((v - lo) / (hi - lo)) * h;
    g.strokeStyle = '#2c333b'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(0, y(0)); g.lineTo(w, y(0)); g.stroke();
    g.setLineDash([5, 4]); g.strokeStyle = '#c94f4f';
    for (const l of limits) { g.beginPath(); g.moveTo(0, y(l)); g.lineTo(w, y(l)); g.stroke(); }
    g.setLineDash([]);
    for (const s of series) {
      g.strokeStyle = s.colour; g.lineWidth = 1.6; g.beginPath();
      s.values.forEach((v, i) => {
        const x = w - (s.values.length - 1 - i) * (w / (TRACE_LENGTH - 1));
        i ? g.lineTo(x, y(v)) : g.moveTo(x, y(v));
      });
      g.stroke();
    }
    g.fillStyle = '#8fa3b8'; g.font = '11px sans-serif';
    g.fillText(hi.toPrecision(3), 4, 12); g.fillText(lo.toPrecision(3), 4, h - 4);
  }

  function drawTraces() {
    const cue = (i) => ['vehicle', 'reference', 'platform'].map((name) => ({
      colour: COLOURS[name], values: history.map((f) => f[name][i]) }));
    drawTrace($('trace-fx'), cue(0), []);
    drawTrace($('trace-fy'), cue(1), []);
    drawTrace($('trace-wz'), cue(2), []);
    const p = live.platform;
    if (p && p.hexapod) {
      const legs = [0, 1, 2, 3, 4, 5].map((i) => ({ colour: LEG_COLOURS[i], values: history.map((f) => f.legs[i]) }));
      const mins = p.hexapod.strokes.map((s) => s[0]), maxs = p.hexapod.strokes.map((s) => s[1]);
      drawTrace($('trace-legs'), legs, [Math.min(...mins), Math.max(...maxs)]);
    } else if (p) {
      // A Cartesian platform: each axis as the fraction of its limit (+-1 dashed).
      const axes = [0, 1, 2, 3, 4, 5].map((i) => ({ colour: LEG_COLOURS[i], values: history.map((f) => {
        const a = p.axes[i], v = f.pose[i];
        return v >= 0 ? v / a.max : -v / a.min;
      }) }));
      drawTrace($('trace-legs'), axes, [-1, 1]);
    }
    live.traces = history.length;
  }

  // ---- The 3D scene (three.js from Debian's libjs-three) ----
  let view = null;
  function strokeColour(fraction) {
    // 0: mid-stroke (green) .. 1: at an end of the stroke (red)
    const u = Math.min(1, Math.max(0, fraction));
    return new THREE.Color().setHSL((1 - u) * 0.33, 0.85, 0.5);
  }
  function buildScene(p) {
    const note = $('scene-note');
    if (typeof THREE === 'undefined') {
      note.hidden = false; note.textContent = 'The 3D view needs three.js: apt-get install libjs-three.';
      return null;
    }
    let renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      note.hidden = false; note.textContent = 'No WebGL in this browser: ' + e.message;
      return null;
    }
    const box = $('scene');
    renderer.setSize(box.clientWidth, box.clientHeight);
    renderer.setClearColor(0x0f1215);
    box.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    const camera = new THREE.PerspectiveCamera(40, box.clientWidth / box.clientHeight, 0.01, 100);
    camera.up.set(0, 0, 1);  // ISO 8855: z up
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.7); sun.position.set(2, 3, 5); scene.add(sun);
    const grid = new THREE.GridHelper(6, 30, 0x33404d, 0x222a33); grid.rotation.x = Math.PI / 2; scene.add(grid);
    scene.add(new THREE.AxesHelper(0.4));
    const v = { renderer, scene, camera, platform: p, legs: [] };
    const head = new THREE.Mesh(new THREE.SphereGeometry(0.035, 16, 12), new THREE.MeshLambertMaterial({ color: 0xffd54f }));
    const top = new THREE.Group();
    if (p.hexapod) {
      const hx = p.hexapod, h = hx.motion_reference_point;
      v.m0 = new THREE.Vector3(h[0], h[1], hx.neutral_height + h[2]);
      const plate = (points, colour) => {
        const shape = new THREE.Shape(points.map((q) => new THREE.Vector2(q[0], q[1])));
        const mesh = new THREE.Mesh(new THREE.ShapeGeometry(shape),
          new THREE.MeshLambertMaterial({ color: colour, side: THREE.DoubleSide, transparent: true, opacity: 0.75 }));
        return mesh;
      };
      const order = (pts) => pts.slice().sort((a, b) => Math.atan2(a[1], a[0]) - Math.atan2(b[1], b[0]));
      const base = plate(order(hx.base_joints), 0x4a5663); base.position.z = hx.base_joints[0][2]; scene.add(base);
      const upper = plate(order(hx.platform_joints.map((u) => [u[0] - h[0], u[1] - h[1]])), 0x5d7fa6);
      upper.position.z = hx.platform_joints[0][2] - h[2];
      top.add(upper);
      v.joints = hx.platform_joints.map((u) => new THREE.Vector3(u[0] - h[0], u[1] - h[1], u[2] - h[2]));
      for (let i = 0; i < 6; ++i) {
        const leg = new THREE.Mesh(new THREE.CylinderGeometry(0.018, 0.018, 1, 10), new THREE.MeshLambertMaterial({ color: 0x3cb44b }));
        scene.add(leg); v.legs.push(leg);
      }
      // Far enough to see the whole base, from behind and to the right of the driver.
      const r = Math.max(0.4, ...hx.base_joints.map((b) => Math.hypot(b[0], b[1])));
      camera.position.set(-3.0 * r, -2.7 * r, v.m0.z + 1.6 * r);
      v.target = new THREE.Vector3(0, 0, v.m0.z * 0.5);
    } else {
      // A Cartesian platform: its box of positions around the neutral head point, and the pose.
      const a = p.axes;
      v.m0 = new THREE.Vector3(0, 0, 1.0);
      const size = [a[0].max - a[0].min, a[1].max - a[1].min, a[2].max - a[2].min];
      const frame = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(size[0], size[1], size[2])),
        new THREE.LineBasicMaterial({ color: 0xc94f4f }));
      frame.position.set(v.m0.x + (a[0].max + a[0].min) / 2, v.m0.y + (a[1].max + a[1].min) / 2, v.m0.z + (a[2].max + a[2].min) / 2);
      scene.add(frame);
      const seat = new THREE.Mesh(new THREE.BoxGeometry(0.5, 0.4, 0.03), new THREE.MeshLambertMaterial({ color: 0x5d7fa6 }));
      seat.position.z = -0.4;
      top.add(seat);
      camera.position.set(-2.0, -1.8, 2.0);
      v.target = v.m0.clone();
    }
    top.add(head);
    top.add(new THREE.AxesHelper(0.25));
    scene.add(top);
    v.top = top;
    if (THREE.OrbitControls) {
      v.controls = new THREE.OrbitControls(camera, renderer.domElement);
      v.controls.target.copy(v.target); v.controls.update();
    } else {
      camera.lookAt(v.target);
    }
    live.scene = true;
    return v;
  }

  const yAxis = typeof THREE === 'undefined' ? null : new THREE.Vector3(0, 1, 0);  // a cylinder's axis

  function drawScene(f) {
    if (!view) return;
    const q = f.pose;
    view.top.position.set(view.m0.x + q[0], view.m0.y + q[1], view.m0.z + q[2]);
    view.top.rotation.set(q[3], q[4], q[5], 'ZYX');  // R = Rz(yaw) Ry(pitch) Rx(roll)
    view.top.updateMatrixWorld(true);
    const hx = view.platform.hexapod;
    if (hx) {
      for (let i = 0; i < 6; ++i) {
        const b = new THREE.Vector3(...hx.base_joints[i]);
        const u = view.joints[i].clone().applyMatrix4(view.top.matrixWorld);
        const d = u.clone().sub(b), length = d.length();
        const leg = view.legs[i];
        leg.position.copy(b).addScaledVector(d, 0.5);
        leg.quaternion.setFromUnitVectors(yAxis, d.normalize());
        leg.scale.set(1, length, 1);
        const [lo, hi] = hx.strokes[i];
        leg.material.color.copy(strokeColour(Math.abs((f.legs[i] - lo) / (hi - lo) - 0.5) * 2));
      }
    }
    view.renderer.render(view.scene, view.camera);
  }

  // ---- Figures ----
  let rateMark = null;
  function showFigures(f) {
    const state = $('state');
    state.textContent = f.state;
    state.className = 'state ' + f.state.replace(/ /g, '-');
    const now = f.t;
    if (!rateMark || now - rateMark.t >= 1.0 || now < rateMark.t) {
      if (rateMark && now > rateMark.t)
        live.inputRate = (f.packets.ok - rateMark.ok) / (now - rateMark.t);
      rateMark = { t: now, ok: f.packets.ok };
    }
    if (live.inputRate !== undefined) $('input-rate').textContent = live.inputRate.toFixed(1) + ' Hz';
    const p = f.packets;
    const rejected = p.too_short + p.too_long + p.bad_magic + p.bad_version + p.non_finite + p.absurd;
    $('packets').textContent = `${p.ok} ok, ${rejected} rejected (short ${p.too_short}, long ${p.too_long}, ` +
      `magic ${p.bad_magic}, version ${p.bad_version}, non-finite ${p.non_finite}, absurd ${p.absurd}), ${p.stale} stale`;
    $('tick-time').textContent = `${f.tick_us.toFixed(1)} µs (1 s: median ${f.window.tick_us_median.toFixed(1)}, ` +
      `p99 ${f.window.tick_us_p99.toFixed(1)}, max ${f.window.tick_us_max.toFixed(1)} µs), period ${f.period_ms.toFixed(2)} ms, ` +
      `${f.window.rate_hz.toFixed(1)} Hz`;
    $('misses').textContent = String(f.deadline_misses);
    $('sent').textContent = `${f.packets_sent} packets, ${f.send_errors} errors`;
    $('watchdog').textContent = String(f.watchdog_trips);
  }

  // ---- Data ----
  let pending = null;
  function onFrame(f) {
    live.frames += 1;
    live.last = f;
    history.push(f);
    if (history.length > TRACE_LENGTH) history.shift();
    pending = f;
  }
  function animate() {
    if (pending) {
      const f = pending; pending = null;
      drawScene(f); drawTraces(); showFigures(f);
    }
    requestAnimationFrame(animate);
  }

  fetch('/api/platform').then((r) => r.json()).then((p) => {
    live.platform = p;
    $('platform-name').textContent = p.name + (p.hexapod ? ' (hexapod)' : ' (Cartesian)');
    if (!p.hexapod) $('legs-caption').textContent = 'pose axes x y z roll pitch yaw, fraction of their limits';
    view = buildScene(p);
    const events = new EventSource('/events?rate=30');
    events.onmessage = (e) => onFrame(JSON.parse(e.data));
    events.onerror = () => { $('state').textContent = 'disconnected'; $('state').className = 'state'; };
    requestAnimationFrame(animate);
  });
})();
