// pourplan's web viewer: reads window.POURPLAN_VIEW (data/view.js, pourplan.view/1) and, when
// the view names them, the packed particle frames (data/frames.js, pourplan.frames/1).
// docs/viewer.md documents both formats; nothing else is read.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { buildBodies, poseAt } from './scene.js';
import { buildPlots } from './plots.js';
import { bytesFromBase64, decodeFrames, positionsAt, CLASS_NAMES } from './frames.js';

const VIEW_FORMAT = 'pourplan.view/1';
const CLASS_COLORS = [0x2f6fd0, 0x20a060, 0xd03030, 0x30c0d8];
const DEG = 180 / Math.PI;

const api = { ready: false, error: null, frameError: null, plots: {}, state: null, setTime: null };
window.pourplanViewer = api;

function showMessage(text, fatal = false) {
  const m = document.getElementById('message');
  m.textContent = text;
  m.hidden = false;
  if (fatal) m.classList.add('fatal');
}

function interp(xs, ys, t) {
  if (!xs || xs.length === 0) return null;
  if (t <= xs[0]) return ys[0];
  if (t >= xs[xs.length - 1]) return ys[ys.length - 1];
  let lo = 0, hi = xs.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xs[mid] <= t) lo = mid;
    else hi = mid;
  }
  const a = ys[lo], b = ys[hi];
  if (a == null || b == null) return a ?? b;
  return a + ((t - xs[lo]) / (xs[hi] - xs[lo])) * (b - a);
}

function checkView(data) {
  if (data === undefined)
    throw new Error('data/view.js is missing or did not load: write this folder with pourplan view PLAN.json');
  if (!data || data.format !== VIEW_FORMAT)
    throw new Error(`data/view.js: expected format ${VIEW_FORMAT}, found ${data && data.format}`);
  for (const key of ['bodies', 'times_s', 'plan'])
    if (!data[key]) throw new Error(`data/view.js: the key '${key}' is missing`);
}

function loadScript(src) {
  return new Promise((resolve, reject) => {
    const s = document.createElement('script');
    s.src = src;
    s.onload = () => resolve();
    s.onerror = () => reject(new Error(`${src} could not be loaded (missing?)`));
    document.body.appendChild(s);
  });
}

function start(data) {
  const canvas = document.getElementById('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe6ee);
  THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667080, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1.5, -1, 3);
  scene.add(sun);

  const bodies = buildBodies(data);
  for (const b of bodies) scene.add(b.group);
  const plan = data.plan, val = data.validation;
  const times = data.times_s;
  const end = Math.max(times[times.length - 1], val ? val.series.times_s[val.series.times_s.length - 1] : 0);
  const fill = plan.fill_m3 > 0 ? plan.fill_m3 : val ? val.fill_m3 : 0;
  document.getElementById('title').textContent = `pourplan view: ${data.scene.name}`;
  const sub = [`plan ${plan.status}`];
  if (plan.planning_seconds != null) sub.push(`planned in ${plan.planning_seconds.toFixed(2)} s`);
  sub.push(`predicted in the target ${(100 * plan.predicted_share_in_target).toFixed(1)} %`);
  if (val) sub.push(`simulated ${(100 * val.quality).toFixed(1)} % (dx ${(1000 * val.dx_m).toFixed(1)} mm)`);
  document.getElementById('subtitle').textContent = sub.join(' · ');

  // The predicted streams: the current waypoint's arc bright, every landing point faint.
  const arcMaterial = new THREE.LineBasicMaterial({ color: 0x7b2cbf });
  const arc = new THREE.Line(new THREE.BufferGeometry(), arcMaterial);
  arc.frustumCulled = false;
  scene.add(arc);
  const landingMarker = new THREE.Mesh(new THREE.SphereGeometry(0.006, 16, 12),
                                       new THREE.MeshBasicMaterial({ color: 0xffa000 }));
  scene.add(landingMarker);
  const landings = plan.landing_m.filter((p) => p);
  if (landings.length > 0) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(landings.flat(), 3));
    scene.add(new THREE.Points(g, new THREE.PointsMaterial({ color: 0xffa000, size: 0.004, transparent: true, opacity: 0.5 })));
  }
  const streamByWaypoint = new Map(plan.streams.map((s) => [s.waypoint, s]));
  const waypointDt = plan.waypoint_times_s.length > 1 ? plan.waypoint_times_s[1] - plan.waypoint_times_s[0] : 1;

  // Particles, once their frames are in.
  let frames = null, points = null, positions = null, colors = null, shownFrame = -1;
  const legend = document.getElementById('legend');
  legend.innerHTML = val
    ? CLASS_NAMES.map((n, i) => `<span class="swatch" style="background:#${CLASS_COLORS[i].toString(16).padStart(6, '0')}"></span>${n}`).join('')
    : 'no validation: only the predicted stream is shown';
  function attachFrames(decoded) {
    frames = decoded;
    const P = decoded.particleCount;
    positions = new Float32Array(3 * P);
    colors = new Float32Array(3 * P);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    const size = Math.max(0.003, 0.8 * (decoded.header.dx_m || 0.005));
    points = new THREE.Points(g, new THREE.PointsMaterial({ size, vertexColors: true, sizeAttenuation: true }));
    points.frustumCulled = false;
    scene.add(points);
  }

  // The camera on the pour: the cup's whole path and the target (the arm and the obstacles may
  // reach out of the picture; the orbit camera brings them in).
  const box = new THREE.Box3();
  for (const b of bodies) {
    if (b.body.kind !== 'source' && b.body.kind !== 'target') continue;
    if (b.body.poses) poseAt(b.body, times, 0, b.group);
    box.expandByObject(b.group);
    if (b.body.kind === 'source')
      for (const p of b.body.poses) box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2]));
  }
  const center = box.getCenter(new THREE.Vector3());
  const radius = Math.max(0.12, box.getSize(new THREE.Vector3()).length() / 2);
  const distance = (1.1 * radius) / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
  camera.position.copy(center).add(new THREE.Vector3(0.5, -0.8, 0.4).normalize().multiplyScalar(distance));
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(center);
  controls.update();

  let t = 0, playing = false, last = null;
  const slider = document.getElementById('slider');
  const speed = document.getElementById('speed');
  const play = document.getElementById('play');
  const hud = {
    time: document.getElementById('hud-time'),
    theta: document.getElementById('hud-theta'),
    poured: document.getElementById('hud-poured'),
    landed: document.getElementById('hud-landed'),
  };
  const state = { t: 0, theta_deg: null, frame: -1, predicted_poured_ml: null, simulated_poured_ml: null, landed_share: null };

  function update() {
    for (const b of bodies) if (b.body.poses) poseAt(b.body, times, t, b.group);
    const w = Math.round(t / waypointDt);
    const s = t <= plan.waypoint_times_s[plan.waypoint_times_s.length - 1] + 1e-9 ? streamByWaypoint.get(w) : null;
    arc.visible = landingMarker.visible = !!s;
    if (s) {
      arc.geometry.setAttribute('position', new THREE.Float32BufferAttribute(s.points.flat(), 3));
      const p = s.points[s.points.length - 1];
      landingMarker.position.set(p[0], p[1], p[2]);
    }
    if (frames) {
      const f = positionsAt(frames, t, positions);
      points.geometry.attributes.position.needsUpdate = true;
      if (f !== shownFrame) {
        const cls = frames.frames[f].cls;
        const c = new THREE.Color();
        for (let i = 0; i < cls.length; ++i) {
          c.setHex(CLASS_COLORS[cls[i]] ?? 0x000000);
          colors[3 * i] = c.r;
          colors[3 * i + 1] = c.g;
          colors[3 * i + 2] = c.b;
        }
        points.geometry.attributes.color.needsUpdate = true;
        shownFrame = f;
      }
    }
    const thetaRad = t <= plan.waypoint_times_s[plan.waypoint_times_s.length - 1] || !val
      ? interp(plan.waypoint_times_s, plan.theta_rad, t)
      : interp(val.series.times_s, val.series.theta_rad, t);
    state.t = t;
    state.theta_deg = thetaRad == null ? null : thetaRad * DEG;
    state.frame = frames ? shownFrame : -1;
    const vol = interp(plan.volume_times_s, plan.volume_m3, t);
    state.predicted_poured_ml = vol == null ? null : (fill - vol) * 1e6;
    state.simulated_poured_ml = val ? (1 - interp(val.series.times_s, val.series.simulated_in_source, t)) * val.fill_m3 * 1e6 : null;
    state.landed_share = val ? interp(val.series.times_s, val.series.in_target, t) : null;
    hud.time.textContent = t.toFixed(2);
    hud.theta.textContent = state.theta_deg == null ? '–' : state.theta_deg.toFixed(1);
    hud.poured.textContent = [
      state.predicted_poured_ml == null ? null : `${state.predicted_poured_ml.toFixed(1)} ml predicted`,
      state.simulated_poured_ml == null ? null : `${state.simulated_poured_ml.toFixed(1)} ml simulated`,
    ].filter(Boolean).join(' · ') || '–';
    hud.landed.textContent = state.landed_share == null
      ? `${(100 * plan.predicted_share_in_target).toFixed(1)} % predicted at the end`
      : `${(100 * state.landed_share).toFixed(1)} % simulated`;
    slider.value = String(Math.round((1000 * t) / end));
    for (const p of Object.values(api.plots)) p.uplot.redraw(false, false);
  }

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * devicePixelRatio) || canvas.height !== Math.floor(h * devicePixelRatio)) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }
  }

  function setTime(value) {
    t = Math.min(end, Math.max(0, value));
    update();
    resize();
    renderer.render(scene, camera);
    return state;
  }

  slider.addEventListener('input', () => setTime((Number(slider.value) / 1000) * end));
  play.addEventListener('click', () => {
    playing = !playing;
    if (playing && t >= end) t = 0;
    play.textContent = playing ? 'Pause' : 'Play';
    last = null;
  });
  function frame(now) {
    if (playing) {
      if (last != null) t += ((now - last) / 1000) * Number(speed.value);
      if (t >= end) {
        t = end;
        playing = false;
        play.textContent = 'Play';
      }
      update();
    }
    last = now;
    resize();
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(frame);
  }

  api.plots = buildPlots(document.getElementById('plots'), data, () => t);
  api.state = () => ({ ...state });
  api.setTime = setTime;
  api.end = end;
  setTime(0);
  requestAnimationFrame(frame);

  if (data.frames_script) {
    loadScript(data.frames_script)
      .then(() => {
        if (window.POURPLAN_FRAMES === undefined) throw new Error(`${data.frames_script} did not set the frames`);
        attachFrames(decodeFrames(bytesFromBase64(window.POURPLAN_FRAMES)));
        setTime(t);
        api.framesLoaded = true;
      })
      .catch((e) => {
        api.frameError = e.message;
        showMessage(`The simulated particles cannot be shown: ${e.message}. The plan is shown without them.`);
      })
      .finally(() => {
        api.ready = true;
      });
  } else {
    if (val) showMessage('This validation was run without --out, so it has no particle frames to show.');
    api.ready = true;
  }
}

try {
  const data = window.POURPLAN_VIEW;
  checkView(data);
  start(data);
} catch (e) {
  api.error = e.message;
  api.ready = true;
  showMessage(`pourplan view cannot show this folder: ${e.message}`, true);
}
