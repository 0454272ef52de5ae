// The rodyn viewer: draws the poses rodyn computed (forward kinematics per sample, base frame, m)
// with three.js, plays them at their times, and plots the run's series beside the robot.
//
// Data (the JSON of #rodyn-data): joints [{name, kind, parent}], attachments [{name, kind, body}],
// t [F], q [F·n], frames [F·(9n + 3m)] (per joint: joint-frame origin, unit axis, body origin;
// then the origin of each of the m attachments), extent (m),
// plots [{title, series: [{label, colour, values [F]}]}].
// The URL fragment `#t=SECONDS` opens the page paused at that time, `#frame=K` moves the time
// slider to frame K (the browser test uses both).
// body[data-ready] turns "1" after the first frame is drawn; body[data-frame] is the frame shown.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('rodyn-data').textContent);
  const n = data.joints.length;
  const m = data.attachments.length;
  const F = data.t.length;
  const stride = 9 * n + 3 * m;
  const COLOURS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f',
    '#bcbd22', '#17becf'];
  const colour = (i) => COLOURS[i % COLOURS.length];
  const L = data.extent;
  const r = Math.max(0.018 * L, 0.004);

  document.getElementById('title').textContent = data.title;
  document.getElementById('info').textContent = F > 1
    ? `${n} joints · ${data.samples} samples` + (data.samples > F ? ` (${F} shown)` : '')
    : `${n} joints · still pose`;

  // --- scene ------------------------------------------------------------------------------
  const container = document.getElementById('scene');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf3f5f8);
  const camera = new THREE.PerspectiveCamera(40, 1, L * 0.005, L * 200);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2 * L, -1.5 * L, 4 * L);
  scene.add(sun);

  // The floor grid in the base's xy plane, and the world axes.
  const cell = Math.pow(10, Math.floor(Math.log10(L / 2)));
  const divisions = Math.min(40, 2 * Math.ceil((1.2 * L) / cell));
  const grid = new THREE.GridHelper(divisions * cell, divisions, 0xb8c0cc, 0xdde2e8);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = -2.5 * r; // just below the base, so that arms moving in z = 0 are not cut by it
  scene.add(grid);

  const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 28);
  const unitCone = new THREE.CylinderGeometry(0, 1, 1, 24);
  const unitBox = new THREE.BoxGeometry(1, 1, 1);
  const unitSphere = new THREE.SphereGeometry(1, 24, 16);
  const material = (c) => new THREE.MeshPhongMaterial({ color: c, shininess: 40 });
  const linkMaterial = material(0x9aa7b8);
  const Y = new THREE.Vector3(0, 1, 0);

  // An arrow along +y of its group (shaft and cone), `length` long; orient the group to point it.
  function arrow(c, length, radius) {
    const g = new THREE.Group();
    const m = material(c);
    const shaft = new THREE.Mesh(unitCylinder, m);
    shaft.scale.set(radius, 0.78 * length, radius);
    shaft.position.y = 0.39 * length;
    const head = new THREE.Mesh(unitCone, m);
    head.scale.set(2.6 * radius, 0.22 * length, 2.6 * radius);
    head.position.y = 0.89 * length;
    g.add(shaft, head);
    return g;
  }
  // The world axes at the base origin: x red, y green, z blue.
  [[0xd62728, [1, 0, 0]], [0x2ca02c, [0, 1, 0]], [0x1f5fd6, [0, 0, 1]]].forEach(([c, v]) => {
    const g = arrow(c, 0.32 * L, 0.22 * r);
    g.quaternion.setFromUnitVectors(Y, new THREE.Vector3(...v));
    scene.add(g);
  });

  // The base: a disc under the origin.
  const base = new THREE.Mesh(unitCylinder, material(0x55606e));
  base.scale.set(5 * r, 2.5 * r, 5 * r);
  base.quaternion.setFromUnitVectors(Y, new THREE.Vector3(0, 0, 1));
  base.position.set(0, 0, -1.25 * r);
  scene.add(base);

  const hasChildren = new Array(n).fill(false);
  data.joints.forEach((j) => { if (j.parent >= 0) hasChildren[j.parent] = true; });
  const hasAttachments = new Array(n).fill(false);
  data.attachments.forEach((f) => { if (f.body >= 0) hasAttachments[f.body] = true; });
  const parts = data.joints.map((j, i) => {
    const link = new THREE.Mesh(unitCylinder, linkMaterial);
    const slide = new THREE.Mesh(unitCylinder, material(colour(i)));
    const marker = j.kind === 'prismatic'
      ? new THREE.Mesh(unitBox, material(colour(i)))
      : new THREE.Mesh(unitCylinder, material(colour(i)));
    if (j.kind === 'prismatic') marker.scale.set(3.2 * r, 3.2 * r, 3.2 * r);
    else marker.scale.set(1.9 * r, 4.2 * r, 1.9 * r);
    const axisArrow = arrow(colour(i), 0.17 * L, 0.3 * r);
    const tip = hasChildren[i] || hasAttachments[i] ? null : new THREE.Mesh(unitSphere, material(0x3b4350));
    if (tip) tip.scale.setScalar(1.6 * r);
    [link, slide, marker, axisArrow, tip].forEach((o) => o && scene.add(o));
    return { link, slide, marker, axisArrow, tip };
  });
  // Links from a body's origin to its frames (DH link ends and tool, URDF fixed links); a sphere
  // marks the ends on bodies that carry no other joint, and tools.
  const extras = data.attachments.map((f) => {
    const link = new THREE.Mesh(unitCylinder, linkMaterial);
    const leaf = f.kind === 'tool' || (f.body >= 0 && !hasChildren[f.body]);
    const end = leaf ? new THREE.Mesh(unitSphere, material(f.kind === 'tool' ? 0xe0a000 : 0x3b4350)) : null;
    if (end) end.scale.setScalar((f.kind === 'tool' ? 1.3 : 1.6) * r);
    [link, end].forEach((o) => o && scene.add(o));
    return { link, end, point: new THREE.Vector3() };
  });

  const a = new THREE.Vector3();
  const b = new THREE.Vector3();
  const d = new THREE.Vector3();
  // A cylinder of radius rad from p to q (hidden when they coincide).
  function span(mesh, p, q, rad) {
    d.subVectors(q, p);
    const len = d.length();
    mesh.visible = len > 1e-6 * L;
    if (!mesh.visible) return;
    mesh.position.addVectors(p, q).multiplyScalar(0.5);
    mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(len));
    mesh.scale.set(rad, len, rad);
  }

  const origin = new THREE.Vector3();
  const bodyOrigins = Array.from({ length: n }, () => new THREE.Vector3());
  const jointOrigin = new THREE.Vector3();
  const axis = new THREE.Vector3();
  function pose(f) {
    const o = f * stride;
    for (let i = 0; i < n; i++) {
      const k = o + 9 * i;
      const fr = data.frames;
      jointOrigin.set(fr[k], fr[k + 1], fr[k + 2]);
      axis.set(fr[k + 3], fr[k + 4], fr[k + 5]).normalize();
      bodyOrigins[i].set(fr[k + 6], fr[k + 7], fr[k + 8]);
      const j = data.joints[i];
      const from = j.parent >= 0 ? bodyOrigins[j.parent] : origin;
      const p = parts[i];
      span(p.link, from, jointOrigin, r);
      span(p.slide, jointOrigin, bodyOrigins[i], 0.75 * r);
      p.marker.position.copy(jointOrigin);
      p.marker.quaternion.setFromUnitVectors(Y, axis);
      p.axisArrow.position.copy(jointOrigin);
      p.axisArrow.quaternion.setFromUnitVectors(Y, axis);
      if (p.tip) p.tip.position.copy(bodyOrigins[i]);
    }
    for (let k = 0; k < m; k++) {
      const c = o + 9 * n + 3 * k;
      const e = extras[k];
      e.point.set(data.frames[c], data.frames[c + 1], data.frames[c + 2]);
      const body = data.attachments[k].body;
      span(e.link, body >= 0 ? bodyOrigins[body] : origin, e.point, 0.85 * r);
      if (e.end) e.end.position.copy(e.point);
    }
  }

  // The camera looks at the middle of the robot's first pose from the front right, above.
  const centre = new THREE.Vector3();
  {
    const o = 0;
    for (let i = 0; i < n; i++) centre.add(new THREE.Vector3(data.frames[o + 9 * i + 6],
      data.frames[o + 9 * i + 7], data.frames[o + 9 * i + 8]));
    if (n > 0) centre.divideScalar(n + 1);
  }
  camera.position.set(centre.x + 1.25 * L, centre.y - 1.6 * L, centre.z + 0.95 * L);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.enableDamping = false;
  controls.update();

  // --- side panel: the pose and the plots -------------------------------------------------
  const units = data.joints.map((j) => (j.kind === 'prismatic' ? 'm' : 'rad'));
  const poseBox = document.getElementById('pose');
  const table = document.createElement('table');
  const valueCells = data.joints.map((j, i) => {
    const tr = table.insertRow();
    const name = tr.insertCell();
    const sw = document.createElement('span');
    sw.className = 'sw';
    sw.style.background = colour(i);
    name.appendChild(sw);
    name.appendChild(document.createTextNode(`q${i + 1}  ${j.name}`));
    const v = tr.insertCell();
    v.className = 'v';
    return v;
  });
  poseBox.appendChild(table);

  const SVG = 'http://www.w3.org/2000/svg';
  const t0 = data.t[0];
  const t1 = data.t[F - 1];
  const W = 392;
  const H = 130;
  const PAD = { l: 52, r: 6, t: 6, b: 18 };
  const xOf = (t) => PAD.l + (t1 > t0 ? ((t - t0) / (t1 - t0)) * (W - PAD.l - PAD.r) : 0);
  const cursors = [];
  const fmt = (v) => (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-2 && v !== 0) ? v.toExponential(2) : v.toPrecision(3));
  function el(name, attrs, parent) {
    const e = document.createElementNS(SVG, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  if (F > 1) {
    for (const plot of data.plots) {
      let lo = Infinity;
      let hi = -Infinity;
      for (const s of plot.series) for (const v of s.values) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      if (!(hi > lo)) { lo -= 1; hi += 1; }
      const yOf = (v) => PAD.t + (1 - (v - lo) / (hi - lo)) * (H - PAD.t - PAD.b);
      const box = document.createElement('div');
      box.className = 'plot';
      const h = document.createElement('h3');
      h.textContent = plot.title;
      box.appendChild(h);
      const svg = el('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}` }, box);
      el('rect', { x: PAD.l, y: PAD.t, width: W - PAD.l - PAD.r, height: H - PAD.t - PAD.b, fill: '#fafbfc', stroke: '#ccc' }, svg);
      if (lo < 0 && hi > 0) el('line', { x1: PAD.l, x2: W - PAD.r, y1: yOf(0), y2: yOf(0), stroke: '#ddd' }, svg);
      for (const [v, y] of [[hi, PAD.t + 9], [lo, H - PAD.b]]) {
        el('text', { x: PAD.l - 4, y, 'text-anchor': 'end', 'font-size': 10, fill: '#555' }, svg).textContent = fmt(v);
      }
      for (const [t, anchor] of [[t0, 'start'], [t1, 'end']]) {
        el('text', { x: xOf(t), y: H - 4, 'text-anchor': anchor, 'font-size': 10, fill: '#555' }, svg).textContent = `${fmt(t)} s`;
      }
      for (const s of plot.series) {
        const pts = s.values.map((v, k) => `${xOf(data.t[k]).toFixed(1)},${yOf(v).toFixed(1)}`).join(' ');
        el('polyline', { points: pts, fill: 'none', stroke: colour(s.colour), 'stroke-width': 1.4 }, svg);
      }
      cursors.push(el('line', { x1: 0, x2: 0, y1: PAD.t, y2: H - PAD.b, stroke: '#000', 'stroke-width': 1 }, svg));
      svg.addEventListener('click', (e) => {
        const rect = svg.getBoundingClientRect();
        const x = ((e.clientX - rect.left) / rect.width) * W;
        seek(t0 + ((x - PAD.l) / (W - PAD.l - PAD.r)) * (t1 - t0));
      });
      const legend = document.createElement('div');
      legend.className = 'legend';
      for (const s of plot.series) {
        const item = document.createElement('span');
        const sw = document.createElement('span');
        sw.className = 'sw';
        sw.style.cssText = `display:inline-block;width:9px;height:9px;margin-right:3px;background:${colour(s.colour)}`;
        item.appendChild(sw);
        item.appendChild(document.createTextNode(s.label));
        legend.appendChild(item);
      }
      box.appendChild(legend);
      document.getElementById('plots').appendChild(box);
    }
  }

  // --- playback ---------------------------------------------------------------------------
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const timeLabel = document.getElementById('time');
  slider.max = String(F - 1);
  if (F === 1) document.getElementById('controls').classList.add('still');
  let frame = -1;
  let playTime = t0;
  let playing = F > 1;
  const hash = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
  if (hash) {
    playTime = Math.min(Math.max(Number(hash[1]), t0), t1);
    playing = false;
  }
  // The last frame at or before time t (binary search over the sample times).
  function frameAt(t) {
    let lo = 0;
    let hi = F - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (data.t[mid] <= t + 1e-12) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  // Drawn only when something changed: a new frame, the camera moved, the window resized.
  let dirty = true;
  controls.addEventListener('change', () => { dirty = true; });
  function show(f) {
    if (f === frame) return;
    frame = f;
    dirty = true;
    pose(f);
    slider.value = String(f);
    timeLabel.textContent = `t = ${data.t[f].toFixed(3)} s`;
    for (let i = 0; i < n; i++) valueCells[i].textContent = `${data.q[f * n + i].toFixed(4)} ${units[i]}`;
    for (const c of cursors) {
      const x = xOf(data.t[f]);
      c.setAttribute('x1', x);
      c.setAttribute('x2', x);
    }
    document.body.dataset.frame = String(f);
  }
  function seek(t) {
    playTime = Math.min(Math.max(t, t0), t1);
    show(frameAt(playTime));
  }
  function setPlaying(p) {
    playing = p && F > 1;
    playButton.textContent = playing ? 'pause' : 'play';
  }
  playButton.addEventListener('click', () => {
    if (!playing && playTime >= t1) playTime = t0;
    setPlaying(!playing);
  });
  slider.addEventListener('input', () => {
    setPlaying(false);
    playTime = data.t[Number(slider.value)];
    show(Number(slider.value));
  });
  setPlaying(playing);
  // `#frame=K` moves the time slider to frame K, through its own input handler (paused).
  const frameHash = /(?:^#|&)frame=([0-9]+)/.exec(window.location.hash);
  if (frameHash) {
    slider.value = String(Math.min(Number(frameHash[1]), F - 1));
    slider.dispatchEvent(new Event('input'));
  }

  function resize() {
    const w = Math.max(container.clientWidth, 1);
    const h = Math.max(container.clientHeight, 1);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener('resize', resize);
  resize();

  let last = null;
  function tick(now) {
    if (playing && last !== null) {
      playTime += ((now - last) / 1000) * Number(speedSelect.value);
      if (playTime > t1) playTime = t0 + (playTime - t1) % Math.max(t1 - t0, 1e-9);
    }
    last = now;
    show(frameAt(playTime));
    if (dirty) {
      renderer.render(scene, camera);
      dirty = false;
    }
    requestAnimationFrame(tick);
  }
  show(frameAt(playTime));
  renderer.render(scene, camera);
  dirty = false;
  document.body.dataset.ready = '1';
  requestAnimationFrame(tick);
  window.rodynViewer = { seek, frames: F, get frame() { return frame; } };
})();
