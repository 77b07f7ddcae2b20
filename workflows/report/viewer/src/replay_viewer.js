// twinpick's 3D replay: the cell, the objects and the robot of one recorded run at every logged
// time, with orbit/pan/zoom, a time slider, play/pause, speed, and timeline markers (gripper
// events, closest clearance, failed checks). Reads the run from <script id="replay-data">
// (schema "twinpick.replay" v1, written by workflows/report/replay_scene.cc) and reports what it
// shows in <output id="replay-state"> (time, frame, TCP position) for tests and operators.
import {
  WebGLRenderer, Scene, PerspectiveCamera, Group, Mesh, BufferGeometry, BufferAttribute,
  MeshStandardMaterial, BoxGeometry, SphereGeometry, CylinderGeometry, CapsuleGeometry, PlaneGeometry,
  HemisphereLight, DirectionalLight, Color, SRGBColorSpace, Vector3, Quaternion, Matrix4, PCFSoftShadowMap,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

// Base64 -> typed array.
function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

// One MuJoCo geom (body frame) as a three.js mesh.
function makePart(part, meshes) {
  let geometry;
  const s = part.size;
  switch (part.kind) {
    case 'box': geometry = new BoxGeometry(2 * s[0], 2 * s[1], 2 * s[2]); break;
    case 'sphere': geometry = new SphereGeometry(s[0], 24, 16); break;
    case 'ellipsoid': geometry = new SphereGeometry(1, 24, 16); geometry.scale(s[0], s[1], s[2]); break;
    case 'cylinder': geometry = new CylinderGeometry(s[0], s[0], 2 * s[1], 32); geometry.rotateX(Math.PI / 2); break;
    case 'capsule': geometry = new CapsuleGeometry(s[0], 2 * s[1], 6, 16); geometry.rotateX(Math.PI / 2); break;
    case 'plane': geometry = new PlaneGeometry(2 * (s[0] || 2), 2 * (s[1] || 2)); break;
    case 'mesh': {
      const m = meshes[part.mesh];
      geometry = new BufferGeometry();
      geometry.setAttribute('position', new BufferAttribute(m.positions, 3));
      geometry.setIndex(new BufferAttribute(m.indices, 1));
      geometry.computeVertexNormals();
      break;
    }
    default: return null;
  }
  const color = new Color().setRGB(part.rgba[0], part.rgba[1], part.rgba[2], SRGBColorSpace);
  const material = new MeshStandardMaterial({
    color, roughness: part.role === 'robot' ? 0.45 : 0.7, metalness: 0.05,
    transparent: part.rgba[3] < 1, opacity: part.rgba[3], flatShading: part.kind === 'mesh' && part.role !== 'robot',
  });
  const mesh = new Mesh(geometry, material);
  mesh.position.set(part.pos[0], part.pos[1], part.pos[2]);
  mesh.quaternion.set(part.quat[1], part.quat[2], part.quat[3], part.quat[0]);
  mesh.castShadow = part.kind !== 'plane';
  mesh.receiveShadow = true;
  mesh.userData.part = part;
  return mesh;
}

// Format seconds for the clock.
const fmt = (t) => t.toFixed(2) + ' s';

function start() {
  const dataElement = document.getElementById('replay-data');
  const root = document.getElementById('replay3d');
  if (!dataElement || !root) return;
  const data = JSON.parse(dataElement.textContent);
  const view = root.querySelector('.replay-view');
  const stateOut = document.getElementById('replay-state');

  // WebGL may be missing (old browser, GPU blocked): say so on the page, keep the rest working.
  let renderer;
  try {
    renderer = new WebGLRenderer({ antialias: true });
  } catch (e) {
    view.textContent = '3D replay unavailable: this browser could not start WebGL (' + e.message + ').';
    root.dataset.ready = 'no-webgl';
    return;
  }
  const width = view.clientWidth || 960, height = Math.round(width * 9 / 16);
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = PCFSoftShadowMap;
  view.appendChild(renderer.domElement);

  // Scene, z up like the cell; lights with one shadow-casting sun.
  const scene = new Scene();
  scene.background = new Color(0xe8ecf0);
  const camera = new PerspectiveCamera(45, width / height, 0.02, 30);
  camera.up.set(0, 0, 1);
  // The overview camera's line of sight, a little further out (the viewer is wider than the video).
  const cam = data.camera;
  const eye = new Vector3(...cam.eye), target = new Vector3(...cam.target);
  camera.position.copy(eye.sub(target).multiplyScalar(1.2).add(target));
  scene.add(new HemisphereLight(0xffffff, 0x8a8f96, 1.6));
  const sun = new DirectionalLight(0xffffff, 1.8);
  sun.position.set(0.6, 0.8, 2.5);
  sun.target.position.set(0.5, 0, 0.4);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  Object.assign(sun.shadow.camera, { left: -1.2, right: 1.2, top: 1.2, bottom: -1.2, near: 0.5, far: 5 });
  scene.add(sun, sun.target);

  // Meshes, then the body tree (each body a Group in its parent; joints turn them).
  const meshes = data.meshes.map((m) => ({ positions: decode(m.positions, Float32Array),
    indices: m.index_bits === 16 ? decode(m.indices, Uint16Array) : decode(m.indices, Uint32Array) }));
  const bodies = data.bodies.map((b) => {
    const g = new Group();
    g.name = b.name;
    g.userData.rest = { pos: new Vector3(...b.pos), quat: new Quaternion(b.quat[1], b.quat[2], b.quat[3], b.quat[0]) };
    g.position.copy(g.userData.rest.pos);
    g.quaternion.copy(g.userData.rest.quat);
    return g;
  });
  data.bodies.forEach((b, i) => (b.parent >= 0 ? bodies[b.parent] : scene).add(bodies[i]));
  const collisionParts = [];
  const highlight = new Set(data.closest ? [data.closest.body_a, data.closest.body_b] : []);
  for (const part of data.parts) {
    const mesh = makePart(part, meshes);
    if (!mesh) continue;
    if (part.role === 'robot_collision') { mesh.visible = false; collisionParts.push(mesh); }
    const owner = part.body >= 0 ? bodies[part.body] : scene;  // -1: a geom of the world body (table, floor)
    if ((highlight.has(owner.name) || highlight.has(part.name)) && part.role !== 'robot_collision') {
      mesh.material.emissive = new Color(0xff6a00);
      mesh.material.emissiveIntensity = 0.45;
    }
    owner.add(mesh);
  }

  // Joint motion of one frame: hinge rotation about its axis through its anchor; free bodies take the pose.
  const frames = decode(data.frames, Float32Array), times = decode(data.times, Float32Array);
  const nChannels = data.channels, nFrames = times.length;
  const tmpQ = new Quaternion(), tmpV = new Vector3();
  function applyFrame(k) {
    const base = k * nChannels;
    data.bodies.forEach((b, i) => {
      const g = bodies[i], j = b.joint;
      if (!j) return;
      if (j.type === 'free') {
        g.position.set(frames[base + j.channel], frames[base + j.channel + 1], frames[base + j.channel + 2]);
        g.quaternion.set(frames[base + j.channel + 4], frames[base + j.channel + 5], frames[base + j.channel + 6],
                         frames[base + j.channel + 3]);
        return;
      }
      // body = rest * T(anchor) * R(axis, q) * T(-anchor)
      tmpQ.setFromAxisAngle(tmpV.set(j.axis[0], j.axis[1], j.axis[2]), frames[base + j.channel]);
      const anchor = new Vector3(...j.pos);
      const shift = anchor.clone().sub(anchor.clone().applyQuaternion(tmpQ)).applyQuaternion(g.userData.rest.quat);
      g.position.copy(g.userData.rest.pos).add(shift);
      g.quaternion.copy(g.userData.rest.quat).multiply(tmpQ);
    });
  }

  // The TCP in world as drawn (for the state output).
  const tcpBody = bodies[data.tcp.body];
  function tcpWorld() {
    scene.updateMatrixWorld(true);
    return new Vector3(...data.tcp.pos).applyMatrix4(tcpBody.matrixWorld);
  }

  // Controls: orbit about the work area.
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(cam.target[0], cam.target[1], cam.target[2]);
  controls.update();

  // Timeline UI.
  const slider = root.querySelector('#replay-slider');
  const clock = root.querySelector('#replay-clock');
  const playButton = root.querySelector('#replay-play');
  const speedSelect = root.querySelector('#replay-speed');
  const phaseLabel = root.querySelector('#replay-phase');
  const collisionToggle = root.querySelector('#replay-collision');
  const t0 = times[0], t1 = times[nFrames - 1], span = Math.max(t1 - t0, 1e-6);
  slider.min = t0; slider.max = t1; slider.step = 0.01;
  let current = t0, playing = false, lastWall = 0;

  const frameAt = (t) => {  // the last frame at or before t (binary search)
    let lo = 0, hi = nFrames - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (times[mid] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  };
  const phaseAt = (t) => { for (const p of data.phases) if (t >= p.t0 && t < p.t1) return p.name; return data.phases.length ? data.phases[data.phases.length - 1].name : ''; };

  function render() { renderer.render(scene, camera); }
  function setTime(t) {
    current = Math.min(t1, Math.max(t0, t));
    const k = frameAt(current);
    applyFrame(k);
    slider.value = current;
    clock.textContent = fmt(current) + ' / ' + fmt(t1);
    phaseLabel.textContent = phaseAt(current);
    const p = tcpWorld();
    stateOut.dataset.t = times[k].toFixed(4);
    stateOut.dataset.frame = k;
    stateOut.dataset.tcp = [p.x, p.y, p.z].map((v) => v.toFixed(5)).join(' ');
    stateOut.textContent = 't = ' + fmt(times[k]) + ', TCP at (' + [p.x, p.y, p.z].map((v) => v.toFixed(3)).join(', ') + ') m';
    render();
  }

  // Markers on the timeline: click jumps there.
  const track = root.querySelector('#replay-markers');
  for (const p of data.phases) {
    const band = document.createElement('div');
    band.className = 'phase-band phase-' + p.name;
    band.style.left = (100 * (p.t0 - t0) / span) + '%';
    band.style.width = (100 * (p.t1 - p.t0) / span) + '%';
    band.title = p.name + ' ' + fmt(p.t0) + '–' + fmt(p.t1);
    band.textContent = p.name;
    track.appendChild(band);
  }
  for (const mk of data.markers) {
    const b = document.createElement('button');
    b.className = 'marker marker-' + mk.kind;
    b.dataset.kind = mk.kind;
    b.dataset.t = mk.t;
    b.style.left = (100 * (Math.min(t1, Math.max(t0, mk.t)) - t0) / span) + '%';
    b.title = mk.label + ' (t = ' + fmt(mk.t) + ')';
    b.addEventListener('click', () => { playing = false; playButton.textContent = 'Play'; setTime(mk.t); });
    track.appendChild(b);
  }

  // Play / pause / speed / slider / collision shapes.
  function tick(wall) {
    if (!playing) return;
    const dt = lastWall ? (wall - lastWall) / 1000 : 0;
    lastWall = wall;
    setTime(current + dt * Number(speedSelect.value));
    if (current >= t1) { playing = false; playButton.textContent = 'Play'; return; }
    requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', () => {
    playing = !playing;
    playButton.textContent = playing ? 'Pause' : 'Play';
    if (playing) { if (current >= t1) setTime(t0); lastWall = 0; requestAnimationFrame(tick); }
  });
  slider.addEventListener('input', () => { playing = false; playButton.textContent = 'Play'; setTime(Number(slider.value)); });
  collisionToggle.addEventListener('change', () => { for (const m of collisionParts) m.visible = collisionToggle.checked; render(); });
  controls.addEventListener('change', render);
  // Keys over the viewer: space plays/pauses, arrows step one frame (shift: one second).
  root.tabIndex = 0;
  root.addEventListener('keydown', (e) => {
    if (e.key === ' ') { playButton.click(); e.preventDefault(); }
    if (e.key === 'ArrowLeft' || e.key === 'ArrowRight') {
      const k = frameAt(current) + (e.key === 'ArrowRight' ? 1 : -1);
      playing = false; playButton.textContent = 'Play';
      setTime(e.shiftKey ? current + (e.key === 'ArrowRight' ? 1 : -1) : times[Math.min(nFrames - 1, Math.max(0, k))]);
      e.preventDefault();
    }
  });

  // Start at #t=<seconds> when the address asks for it (links to a moment, tests), else at the start.
  const hash = /(?:^#|&)t=([0-9.]+)/.exec(window.location.hash);
  setTime(hash ? Number(hash[1]) : t0);
  root.dataset.ready = 'yes';
}

start();
