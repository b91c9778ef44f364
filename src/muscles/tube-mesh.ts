// The surface a muscle's rings describe (shape-layout.ts): the tube the GPU draws, here on the CPU for
// the volume check, picking and tests. One template for every muscle: RINGS rings of TUBE_SIDES
// vertices, then one centre vertex per end for the caps. Vertex (k, j) of muscle m is
//   c_k + a_k cos(theta_j) u_k + b_k sin(theta_j) w_k,   theta_j = 2 pi j / TUBE_SIDES,
//   w_k = normalize(t_k x u_k), t_k = ringTangent(k) (a ring without a tangent collapses to its centre);
// src/render/muscle-tube-shader.ts computes exactly this on the GPU. (u, w, t) is right-handed, so the
// triangles below face outwards. A left-side muscle is MIRRORED: theta_j = -2 pi j / TUBE_SIDES and
// every triangle wound the other way, so a left tube is the exact mirror image of its right twin's,
// triangulation included (otherwise the quads' diagonals would run the other way round on one side).
import {
  BELLY_FIRST,
  BELLY_LAST,
  MUSCLE_STRIDE,
  RING,
  RING_STRIDE,
  RINGS,
  ringTangent,
  TUBE_SIDES,
} from './shape-layout.ts';

// Imported constants copied into module constants: the per-ring loops must not go through an
// import binding (module namespace getters under the Node test, CLI and bench loaders).
const ringTangent_ = ringTangent;
const BELLY_FIRST_ = BELLY_FIRST;
const BELLY_LAST_ = BELLY_LAST;
const MUSCLE_STRIDE_ = MUSCLE_STRIDE;
const RINGS_ = RINGS;
const RING_STRIDE_ = RING_STRIDE;
const TUBE_SIDES_ = TUBE_SIDES;
const R_A = RING.a;
const R_B = RING.b;
const R_CX = RING.cx;
const R_CY = RING.cy;
const R_CZ = RING.cz;
const R_UX = RING.ux;
const R_UY = RING.uy;
const R_UZ = RING.uz;

/** Template vertices: RINGS_ * TUBE_SIDES_ ring vertices, then the first and the last ring's centres. */
export const TUBE_VERTICES = RINGS_ * TUBE_SIDES_ + 2;
export const TUBE_CAP_START = RINGS_ * TUBE_SIDES_;

const COS = new Float64Array(TUBE_SIDES_);
const SIN = new Float64Array(TUBE_SIDES_);
for (let j = 0; j < TUBE_SIDES_; j++) {
  COS[j] = Math.cos((2 * Math.PI * j) / TUBE_SIDES_);
  SIN[j] = Math.sin((2 * Math.PI * j) / TUBE_SIDES_);
}

/** Ring-index range [from, to] triangles: the side bands between them and a cap at each end. */
function pushTube(out: number[], from: number, to: number, capFrom: number, capTo: number, mirrored: boolean): void {
  const at = (k: number, j: number): number => k * TUBE_SIDES_ + (j % TUBE_SIDES_);
  const tri = (a: number, b: number, c: number): void => {
    if (mirrored) out.push(a, c, b);
    else out.push(a, b, c);
  };
  for (let k = from; k < to; k++) {
    for (let j = 0; j < TUBE_SIDES_; j++) {
      tri(at(k, j), at(k, j + 1), at(k + 1, j));
      tri(at(k, j + 1), at(k + 1, j + 1), at(k + 1, j));
    }
  }
  for (let j = 0; j < TUBE_SIDES_; j++) tri(capFrom, at(from, j + 1), at(from, j));
  for (let j = 0; j < TUBE_SIDES_; j++) tri(capTo, at(to, j), at(to, j + 1));
}

/**
 * The drawn template: per vertex its ring index and side index (the caps' centres: side -1), and the
 * triangles of the whole tube (tendon ends capped).
 */
export function tubeTemplate(mirrored: boolean): { ring: Float32Array; side: Float32Array; indices: Uint16Array } {
  const ring = new Float32Array(TUBE_VERTICES);
  const side = new Float32Array(TUBE_VERTICES);
  for (let k = 0; k < RINGS_; k++) {
    for (let j = 0; j < TUBE_SIDES_; j++) {
      ring[k * TUBE_SIDES_ + j] = k;
      side[k * TUBE_SIDES_ + j] = j;
    }
  }
  ring[TUBE_CAP_START] = 0;
  ring[TUBE_CAP_START + 1] = RINGS_ - 1;
  side[TUBE_CAP_START] = side[TUBE_CAP_START + 1] = -1;
  const indices: number[] = [];
  pushTube(indices, 0, RINGS_ - 1, TUBE_CAP_START, TUBE_CAP_START + 1, mirrored);
  return { ring, side, indices: Uint16Array.from(indices) };
}

const tangent = new Float64Array(3);
/** The current ring's w axis (ringAxes). */
const w = new Float64Array(3);

/** w_k = normalize(t_k x u_k) of ring k into `w`; false when the ring has no tangent. */
function ringAxes(rings: ArrayLike<number>, r: number, m: number, k: number): boolean {
  if (!ringTangent_(rings, m, k, tangent, 0)) return false;
  const ux = rings[r + R_UX];
  const uy = rings[r + R_UY];
  const uz = rings[r + R_UZ];
  const x = tangent[1] * uz - tangent[2] * uy;
  const y = tangent[2] * ux - tangent[0] * uz;
  const z = tangent[0] * uy - tangent[1] * ux;
  const l = Math.sqrt(x * x + y * y + z * z) || 1;
  w[0] = x / l;
  w[1] = y / l;
  w[2] = z / l;
  return true;
}

/** The TUBE_SIDES vertices of ring k of muscle m into out from vertex index v (centre only without a tangent). */
function ringVertices(
  rings: ArrayLike<number>,
  m: number,
  k: number,
  mirrored: boolean,
  out: Float64Array,
  v: number,
): void {
  const r = m * MUSCLE_STRIDE_ + k * RING_STRIDE_;
  const cx = rings[r + R_CX];
  const cy = rings[r + R_CY];
  const cz = rings[r + R_CZ];
  const ok = ringAxes(rings, r, m, k);
  const a = ok ? rings[r + R_A] : 0;
  const b = ok ? (mirrored ? -rings[r + R_B] : rings[r + R_B]) : 0;
  const ux = rings[r + R_UX];
  const uy = rings[r + R_UY];
  const uz = rings[r + R_UZ];
  for (let j = 0, o = 3 * v; j < TUBE_SIDES_; j++, o += 3) {
    const ca = a * COS[j];
    const sb = b * SIN[j];
    out[o] = cx + ca * ux + sb * w[0];
    out[o + 1] = cy + ca * uy + sb * w[1];
    out[o + 2] = cz + ca * uz + sb * w[2];
  }
}

/** Centre of ring k of muscle m into out at vertex index v. */
function ringCentre(rings: ArrayLike<number>, m: number, k: number, out: Float64Array, v: number): void {
  const r = m * MUSCLE_STRIDE_ + k * RING_STRIDE_;
  out[3 * v] = rings[r + R_CX]!;
  out[3 * v + 1] = rings[r + R_CY]!;
  out[3 * v + 2] = rings[r + R_CZ]!;
}

/** Positions of muscle m's whole tube (TUBE_VERTICES x 3) into out (mirrored: a left-side muscle). */
export function tubePositions(rings: ArrayLike<number>, m: number, mirrored: boolean, out: Float64Array): Float64Array {
  for (let k = 0; k < RINGS_; k++) ringVertices(rings, m, k, mirrored, out, k * TUBE_SIDES_);
  ringCentre(rings, m, 0, out, TUBE_CAP_START);
  ringCentre(rings, m, RINGS_ - 1, out, TUBE_CAP_START + 1);
  return out;
}

/**
 * Volume of muscle m's belly surface: the rings BELLY_FIRST .. BELLY_LAST of the tube closed by flat
 * caps at both end rings, exactly the polyhedron the template's triangles make, in closed form. With
 * ring k = centre c + [alpha beta] e_j (alpha = a u, beta = b w, e_j = (cos, sin) of theta_j) and
 * the next ring d + [gamma delta] e_j, h = d - c, the band between them closed by both caps has
 *   6 V = h . ( N sin D (alpha x beta + gamma x delta)
 *             + N/2 (cos D (gamma x alpha + delta x beta) + sin D (gamma x beta - delta x alpha) + alpha x gamma + beta x delta) )
 * (signed tetrahedra from c; N = TUBE_SIDES, D = 2 pi / N; the sums of the e_j products over a full
 * ring are N/2 cos D, N/2 sin D or 0, and the terms of third order vanish). With gamma x alpha =
 * -(alpha x gamma) and delta x beta = -(beta x delta) that is
 *   6 V = h . ( N sin D (alpha x beta + gamma x delta) + N/2 (1 - cos D) (alpha x gamma + beta x delta)
 *             + N/2 sin D (gamma x beta + alpha x delta) ),
 * one product with h of a sum of crosses, each ring's own alpha x beta computed once for both its bands.
 * A tube is the sum of its closed bands (the inner caps cancel). The volume is quadratic in a common
 * scale of a and b. Mirrored tubes: beta, delta negated and the winding reversed.
 */
export function bellyVolume(rings: ArrayLike<number>, m: number, mirrored: boolean, tangents?: Float64Array): number {
  measureBelly(rings, m, mirrored, tangents);
  return bellyVolumeSlot[0];
}

/** The belly volume (bellyVolume's), left in bellyVolumeSlot[0]: the per-frame path's form (no float returned). */
export const bellyVolumeSlot = new Float64Array(1);

/** Scratch: ring tangents for measureBelly's callers that have none (zero where a ring has no tangent). */
const ownTangents = new Float64Array(3 * RINGS_);
const HALF_N_SIN = (TUBE_SIDES_ / 2) * Math.sin((2 * Math.PI) / TUBE_SIDES_);
const HALF_N_ONE_MINUS_COS = (TUBE_SIDES_ / 2) * (1 - Math.cos((2 * Math.PI) / TUBE_SIDES_));

/**
 * bellyVolume into bellyVolumeSlot[0]. `tangents`: the muscle's ring tangents (3 per ring,
 * ringTangent's), when the caller has them already; else they are taken here.
 */
export function measureBelly(rings: ArrayLike<number>, m: number, mirrored: boolean, tangents?: Float64Array): void {
  let t = tangents;
  if (!t) {
    t = ownTangents;
    for (let k = BELLY_FIRST_; k <= BELLY_LAST_; k++) {
      if (ringTangent_(rings, m, k, t, 3 * k)) continue;
      t[3 * k] = t[3 * k + 1] = t[3 * k + 2] = 0;
    }
  }
  bandsVolume(rings, m, mirrored ? -1 : 1, t);
}

/**
 * The sum of bellyVolume's closed bands in one pass, every ring's alpha = a u, beta = sign b w and
 * alpha x beta computed once and carried to the next band in locals (no scratch buffers: this runs once
 * per muscle per frame), into bellyVolumeSlot[0]. A ring whose tangent is zero has none and collapses
 * to its centre.
 */
function bandsVolume(rings: ArrayLike<number>, m: number, sign: number, t: Float64Array): void {
  const base = m * MUSCLE_STRIDE_;
  const own = 2 * HALF_N_SIN;
  let sum = 0;
  let pcx = 0,
    pcy = 0,
    pcz = 0;
  let pax = 0,
    pay = 0,
    paz = 0;
  let pbx = 0,
    pby = 0,
    pbz = 0;
  let pnx = 0,
    pny = 0,
    pnz = 0;
  for (let k = BELLY_FIRST_; k <= BELLY_LAST_; k++) {
    const r = base + k * RING_STRIDE_;
    const tx = t[3 * k];
    const ty = t[3 * k + 1];
    const tz = t[3 * k + 2];
    const ux = rings[r + R_UX];
    const uy = rings[r + R_UY];
    const uz = rings[r + R_UZ];
    // w = normalize(t x u), folded into beta's factor.
    const wx = ty * uz - tz * uy;
    const wy = tz * ux - tx * uz;
    const wz = tx * uy - ty * ux;
    const has = tx !== 0 || ty !== 0 || tz !== 0;
    const a = has ? rings[r + R_A] : 0;
    const b = has ? (sign * rings[r + R_B]) / (Math.sqrt(wx * wx + wy * wy + wz * wz) || 1) : 0;
    const ax = a * ux,
      ay = a * uy,
      az = a * uz;
    const bx = b * wx,
      by = b * wy,
      bz = b * wz;
    const nx = ay * bz - az * by;
    const ny = az * bx - ax * bz;
    const nz = ax * by - ay * bx;
    const cx = rings[r + R_CX];
    const cy = rings[r + R_CY];
    const cz = rings[r + R_CZ];
    if (k > BELLY_FIRST_) {
      // The band from the previous ring (alpha, beta) to this one (gamma, delta): bellyVolume's 6 V.
      const vx =
        own * (pnx + nx) +
        HALF_N_ONE_MINUS_COS * (pay * az - paz * ay + (pby * bz - pbz * by)) +
        HALF_N_SIN * (ay * pbz - az * pby + (pay * bz - paz * by));
      const vy =
        own * (pny + ny) +
        HALF_N_ONE_MINUS_COS * (paz * ax - pax * az + (pbz * bx - pbx * bz)) +
        HALF_N_SIN * (az * pbx - ax * pbz + (paz * bx - pax * bz));
      const vz =
        own * (pnz + nz) +
        HALF_N_ONE_MINUS_COS * (pax * ay - pay * ax + (pbx * by - pby * bx)) +
        HALF_N_SIN * (ax * pby - ay * pbx + (pax * by - pay * bx));
      sum += (cx - pcx) * vx + (cy - pcy) * vy + (cz - pcz) * vz;
    }
    pcx = cx;
    pcy = cy;
    pcz = cz;
    pax = ax;
    pay = ay;
    paz = az;
    pbx = bx;
    pby = by;
    pbz = bz;
    pnx = nx;
    pny = ny;
    pnz = nz;
  }
  bellyVolumeSlot[0] = (sign * sum) / 6;
}
