// Decoding the report's embedded meshes, and the colours shared by the viewer and the plots.

function bytes(b64) {
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
  return out;
}
const u16 = (b64) => new Uint16Array(bytes(b64).buffer);
const u32 = (b64) => new Uint32Array(bytes(b64).buffer);
const i32 = (b64) => new Int32Array(bytes(b64).buffer);
const f32 = (b64) => new Float32Array(bytes(b64).buffer);

// Positions are quantised to 16 bits over the run's bounding box [x0 y0 z0 x1 y1 z1].
function positions(b64, bounds) {
  const q = u16(b64);
  const out = new Float32Array(q.length);
  for (let i = 0; i < q.length; ++i) {
    const k = i % 3;
    out[i] = bounds[k] + (q[i] / 65535) * (bounds[k + 3] - bounds[k]);
  }
  return out;
}

function triangles(part) {
  return part.index_bits === 16 ? u16(part.triangles) : u32(part.triangles);
}

export function decodePhase(m, bounds) {
  return {
    surface: {
      positions: positions(m.surface.positions, bounds),
      triangles: triangles(m.surface),
      region: i32(m.surface.region),
    },
    medial: {
      positions: positions(m.medial.positions, bounds),
      triangles: triangles(m.medial),
      piece: i32(m.medial.piece),
      radius: f32(m.medial.radius),
      curvature: f32(m.medial.curvature),
    },
    curves: { positions: positions(m.curves.positions, bounds), kind: bytes(m.curves.kind) },
    points: { positions: positions(m.points.positions, bounds), kind: bytes(m.points.kind) },
  };
}

// A tracked id's colour: hues a golden angle apart, so that neighbouring ids differ; -1 grey.
export function colourOf(id) {
  if (id < 0) return [0.7, 0.7, 0.7];
  const h = (id * 0.618033988749895 + 0.08) % 1;
  return hsl(h, 0.65, 0.52);
}

function hsl(h, s, l) {
  const f = (n) => {
    const k = (n + h * 12) % 12;
    const a = s * Math.min(l, 1 - l);
    return l - a * Math.max(-1, Math.min(k - 3, 9 - k, 1));
  };
  return [f(0), f(8), f(4)];
}

const clamp = (t) => Math.max(0, Math.min(1, t));
// Dark blue to yellow (viridis-like), for radii.
export function ramp(t) {
  t = clamp(t);
  return [0.27 + t * (0.99 - 0.27), 0.0 + t * 0.9, 0.33 + (t < 0.5 ? t * 0.5 : (1 - t) * 0.5) - t * 0.15];
}
// Blue, white, red around the middle, for signed curvature.
export function diverging(t) {
  t = clamp(t);
  return t < 0.5 ? [2 * t, 2 * t, 1] : [1, 2 * (1 - t), 2 * (1 - t)];
}
