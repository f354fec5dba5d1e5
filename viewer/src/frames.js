// Reads pourplan.frames/1 (docs/viewer.md): "PPFRAMES", a uint32 header length, a JSON
// header padded to 4 bytes, then per frame P x (x, y, z) uint16 and P class bytes, padded to 4.

export const FRAMES_FORMAT = 'pourplan.frames/1';
export const CLASS_NAMES = ['source', 'target', 'spilled', 'airborne'];

export function bytesFromBase64(text) {
  if (typeof text !== 'string') throw new Error('expected the frames as base64 text');
  let binary;
  try {
    binary = atob(text);
  } catch (e) {
    throw new Error('the frames are not valid base64');
  }
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

export function decodeFrames(bytes) {
  const magic = 'PPFRAMES';
  if (bytes.length < 12 || String.fromCharCode(...bytes.subarray(0, 8)) !== magic)
    throw new Error(`expected a ${FRAMES_FORMAT} file (starting with ${magic})`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const headerLength = view.getUint32(8, true);
  if (12 + headerLength > bytes.length) throw new Error('the header is cut short');
  let header;
  try {
    header = JSON.parse(new TextDecoder().decode(bytes.subarray(12, 12 + headerLength)));
  } catch (e) {
    throw new Error('the header is not JSON');
  }
  if (header.format !== FRAMES_FORMAT) throw new Error(`expected format ${FRAMES_FORMAT}, found ${header.format}`);
  const P = header.particle_count, F = header.frame_count;
  if (!Number.isInteger(P) || !Number.isInteger(F) || P < 0 || F < 0) throw new Error('bad particle or frame count');
  if (!Array.isArray(header.times_s) || header.times_s.length !== F) throw new Error('expected one time per frame');
  const perFrame = Math.ceil((7 * P) / 4) * 4;
  const start = 12 + headerLength;
  if (bytes.length - start !== perFrame * F)
    throw new Error(`expected ${F} frames of ${perFrame} bytes, found ${bytes.length - start} bytes`);
  // A copy aligned for Uint16Array views.
  const body = new Uint8Array(bytes.length - start);
  body.set(bytes.subarray(start));
  const frames = [];
  for (let f = 0; f < F; ++f) {
    const at = f * perFrame;
    frames.push({
      t: header.times_s[f],
      q: new Uint16Array(body.buffer, at, 3 * P),
      cls: body.subarray(at + 6 * P, at + 7 * P),
    });
  }
  const lo = header.box_min_m, hi = header.box_max_m, steps = header.quantization_steps;
  const scale = [0, 1, 2].map((a) => (hi[a] - lo[a]) / steps);
  return { header, frames, particleCount: P, lo, scale };
}

// Positions at time t into `out` (Float32Array 3P), linear between the two frames around t;
// returns the frame index whose classes apply.
export function positionsAt(decoded, t, out) {
  const { frames, particleCount: P, lo, scale } = decoded;
  if (frames.length === 0) return -1;
  let f = 0;
  while (f + 1 < frames.length && frames[f + 1].t <= t) ++f;
  const a = frames[f], b = frames[Math.min(f + 1, frames.length - 1)];
  const w = b.t > a.t ? Math.min(1, Math.max(0, (t - a.t) / (b.t - a.t))) : 0;
  for (let i = 0; i < 3 * P; ++i) {
    const axis = i % 3;
    const q = a.q[i] + w * (b.q[i] - a.q[i]);
    out[i] = lo[axis] + q * scale[axis];
  }
  return f;
}
