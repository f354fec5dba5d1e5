// The scene's bodies as three.js meshes, from pourplan.view/1's shapes (docs/viewer.md).
import * as THREE from 'three';
import { ConvexGeometry } from 'three/addons/geometries/ConvexGeometry.js';

const COLORS = {
  link: 0x8a9bb0,
  source: 0x3a7bd5,
  target: 0x2e9d5b,
  obstacle: 0xe07b39,
  table: 0xc8b79a,
};

function geometryOf(shape) {
  switch (shape.type) {
    case 'box':
      return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'sphere':
      return new THREE.SphereGeometry(shape.radius, 24, 16);
    case 'cylinder':
      return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 32).rotateX(Math.PI / 2);
    case 'capsule':
      return new THREE.CapsuleGeometry(shape.radius, shape.length, 6, 24).rotateX(Math.PI / 2);
    case 'convex':
      return new ConvexGeometry(shape.vertices.map((v) => new THREE.Vector3(v[0], v[1], v[2])));
    case 'lathe': {
      // The solid's (r, z) section, closed, turned about z.
      const pts = shape.section.map((p) => new THREE.Vector2(Math.max(0, p[0]), p[1]));
      pts.push(pts[0].clone());
      return new THREE.LatheGeometry(pts, 64).rotateX(Math.PI / 2);
    }
    default:
      throw new Error(`unknown shape type '${shape.type}'`);
  }
}

// Poses are [x, y, z, qw, qx, qy, qz] (docs/viewer.md); three.js takes (x, y, z, w).
export function setPose(object, p) {
  object.position.set(p[0], p[1], p[2]);
  object.quaternion.set(p[4], p[5], p[6], p[3]);
}

// One Group per body; its shapes inside at their origins.
export function buildBodies(data) {
  const bodies = [];
  for (const body of data.bodies) {
    const group = new THREE.Group();
    group.name = body.name;
    const translucent = body.kind === 'source' || body.kind === 'target' || body.kind === 'obstacle';
    const material = new THREE.MeshStandardMaterial({
      color: COLORS[body.kind] ?? 0x999999,
      roughness: 0.6,
      metalness: body.kind === 'link' ? 0.3 : 0.0,
      transparent: translucent,
      opacity: translucent ? (body.kind === 'obstacle' ? 0.55 : 0.4) : 1,
      side: body.kind === 'source' || body.kind === 'target' ? THREE.DoubleSide : THREE.FrontSide,
      depthWrite: !translucent,
    });
    for (const shape of body.shapes) {
      const mesh = new THREE.Mesh(geometryOf(shape), material);
      setPose(mesh, shape.origin);
      group.add(mesh);
    }
    if (body.pose) setPose(group, body.pose);
    bodies.push({ body, group });
  }
  return bodies;
}

// A moving body's pose at time t: linear between the samples around t, slerp for the rotation.
const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
export function poseAt(body, times, t, group) {
  const poses = body.poses;
  if (!poses || poses.length === 0) return;
  let i = 0;
  if (times.length > 1) {
    const step = times[1] - times[0];
    i = Math.min(poses.length - 1, Math.max(0, Math.floor(t / step)));
  }
  const j = Math.min(poses.length - 1, i + 1);
  const span = times[j] - times[i];
  const w = span > 0 ? Math.min(1, Math.max(0, (t - times[i]) / span)) : 0;
  const a = poses[i], b = poses[j];
  group.position.set(a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]));
  qa.set(a[4], a[5], a[6], a[3]);
  qb.set(b[4], b[5], b[6], b[3]);
  group.quaternion.slerpQuaternions(qa, qb, w);
}
