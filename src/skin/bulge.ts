// Muscle bulge: the skin over a muscle follows that muscle's belly. A biceps that shortens as the
// elbow flexes thickens (the volume-preserving shapes of src/muscles/shape.ts), swells off the humerus
// it lies on (src/muscles/bone-contact.ts) and lifts the skin over it; a triceps that lengthens thins
// and lets it sink.
//
// Binding (once per skin fit, deterministic): every skin vertex at rest is bound to the superficial
// muscles under it, those whose rest belly surface is nearest, at most BULGE_INFLUENCES of them. For
// each candidate k, with g_k the gap from the belly surface (the tube of radius b through the ring
// centres) to the vertex, and r_k the tube's radius at the nearest point:
//   weight_k = share_k * cover(g_k) * p_k
//   p_k = (r_k - rT) / (r_peak - rT)   the belly's own profile there: the muscle shapes
//       (src/muscles/shape.ts) have rho(u) = rT + x g(u) over the tendon cord's radius rT, so a change
//       of x moves the surface at u by p times the change of the peak radius: exactly that belly's
//       local radius change;
//   cover(g) = 1 for g <= BULGE_FULL, (1 - s^2)^2 with s = (g - BULGE_FULL) / (BULGE_REACH - BULGE_FULL)
//       beyond: the fat and the unmodelled soft tissue between a belly and the skin keep their
//       thickness, so the skin over a belly moves with its surface, all of it, as far as the fitted
//       skin usually lies outside the MyoSuite bellies over the limbs (measured on subject 60: median
//       gap 19 mm over the biceps' long head, 22 mm over the brachialis, 24 mm over the short head,
//       5-8 mm over the triceps); further out (over bone, over fat pads) it fades out;
//   share_k = t_k / sum_j t_j with t_0 = 1 and t_k = (1 - s^2)^2, s = clamp((g_k - g_0) / SECOND_WITHIN, 0, 1)
//       for the others: the skin between two bellies follows both, half each where they are equally
//       near, and one alone where the other is SECOND_WITHIN further (shares sum to 1, continuous).
// Per frame, per bound muscle m (a slot): its push d_m = h_m - h_m,rest, the change since the rest pose
// of its belly's outer height h (METRIC.outer, src/muscles/shape-layout.ts): the largest over its
// rings of b + s, b the ring's semi-axis across the path (and across a fan's sheet), s how far its
// centre moved out off the bone it lies on (0 off the bones, where h is the peak thickness b). On a
// bone the ring's inner edge stays on the bone, so its outer surface stands b + s off the path: a
// shortening biceps rises mostly by moving out, which the change of b alone misses (60_01, right elbow
// 23 -> 124 degrees: the biceps' peak b +0.7 mm, h +1.9 mm; tests/unit/skin-bulge.test.ts). The rest
// values h_m,rest are the same metric of the rest frame the skin is bound to (bindSkinBulge). The
// profile share p_k above scales the whole change, the shift's part too. Per vertex
//   bind' = bind + n * sum_k weight_k d_(slot_k)
// with n the vertex's bind normal, before the dual-quaternion blend (src/skin/dq.ts), together with the
// volume correction's push (src/skin/volume.ts). The CPU reference (displaceBind, src/skin/pose.ts)
// and the vertex shader (src/render/skin-layer.ts) apply exactly this, both from setBulge's values.
// No separate limit: the weights sum to at most 1, so a vertex moves at most as far as its muscles'
// own surfaces, which the shape model bounds (a belly thins at most to its tendon cord, swells at most
// to its BELLY_MIN_SHARE length, src/muscles/shape.ts). And nothing is given back: each muscle keeps
// its own volume as it changes shape (a biceps that shortens thickens, the triceps that lengthens
// thins), so the skin's volume changes only by what the bellies' surfaces under it do.
//
// Layout (one fact, one place): slots/weights hold BULGE_INFLUENCES per vertex (unused: weight 0),
// values one float per slot, muscles the muscle system's index of each slot.

import {
  BELLY_FIRST,
  BELLY_LAST,
  METRIC,
  METRIC_STRIDE,
  MUSCLE_STRIDE,
  RING,
  RING_STRIDE,
  type ShapeFrame,
} from '../muscles/shape-layout.ts';
import type { SkinFit } from './fit.ts';
import { slotPush } from './push.ts';

/** Muscles a skin vertex follows. */
export const BULGE_INFLUENCES = 2;
/** Gap from a belly's surface to the skin (metres) up to which the skin follows it fully. */
export const BULGE_FULL = 0.03;
/** Gap (metres) beyond which the skin no longer follows a belly. */
export const BULGE_REACH = 0.05;
/** A second muscle shares a vertex only if its surface is less than this much further than the nearest one's (metres). */
const SECOND_WITHIN = 0.01;
// setBulge's per-frame reads through module constants, not import bindings (namespace getters under
// the Node loaders: src/muscles/shape.ts).
const METRIC_STRIDE_ = METRIC_STRIDE;
const OUTER = METRIC.outer;

export interface SkinBulge {
  /** Muscle system index of each slot. */
  muscles: Int32Array;
  /** Rest outer height h (METRIC.outer, metres) of each slot's muscle. */
  restOuter: Float32Array;
  /** Slot per influence, BULGE_INFLUENCES per vertex. */
  slots: Uint16Array;
  /** Weight per influence (0 = none), BULGE_INFLUENCES per vertex. */
  weights: Float32Array;
  /** This frame's push of each slot (pose units; setBulge writes it). */
  values: Float32Array;
  /** Pose units per metre (the fit's). */
  perMetre: number;
}

/** A vertex's best candidates while binding. */
interface Candidate {
  muscle: number;
  gap: number;
  profile: number;
  /** share_k before normalising (bindVertex). */
  share: number;
}

/**
 * Binds the fit's skin to the muscles of a rest frame: `restSkin` the skin posed at rest (pose units,
 * 3 per vertex), `rest` the muscle frame at the same rest pose.
 */
export function bindSkinBulge(
  fit: Pick<SkinFit, 'vertexCount' | 'perMetre' | 'bind' | 'triangles'>,
  restSkin: ArrayLike<number>,
  rest: ShapeFrame,
  muscleCount: number,
): SkinBulge {
  const rings = rest.rings;
  const boxes = bellyBoxes(rings, muscleCount);
  const peaks = Float64Array.from({ length: muscleCount }, (_, m) => bellyThickness(rings, m));
  const cords = Float64Array.from({ length: muscleCount }, (_, m) => tendonCord(rings, m));
  const N = fit.vertexCount;
  const K = BULGE_INFLUENCES;
  const chosen = new Int32Array(K * N).fill(-1);
  const weights = new Float32Array(K * N);
  const best: Candidate[] = Array.from({ length: K }, () => ({ muscle: -1, gap: Infinity, profile: 0, share: 0 }));
  const toMetre = 1 / fit.perMetre;
  for (let v = 0; v < N; v++) {
    const x = restSkin[3 * v] * toMetre,
      y = restSkin[3 * v + 1] * toMetre,
      z = restSkin[3 * v + 2] * toMetre;
    for (const c of best) {
      c.muscle = -1;
      c.gap = Infinity;
    }
    for (let m = 0; m < muscleCount; m++) {
      // The box's distance less the belly's thickest radius bounds the gap from below.
      const b = 7 * m;
      const ox = x < boxes[b] ? boxes[b] - x : x > boxes[b + 3] ? x - boxes[b + 3] : 0,
        oy = y < boxes[b + 1] ? boxes[b + 1] - y : y > boxes[b + 4] ? y - boxes[b + 4] : 0,
        oz = z < boxes[b + 2] ? boxes[b + 2] - z : z > boxes[b + 5] ? z - boxes[b + 5] : 0;
      const o2 = ox * ox + oy * oy + oz * oz;
      const reach = BULGE_REACH + boxes[b + 6];
      if (o2 >= reach * reach) continue;
      if (Math.sqrt(o2) - boxes[b + 6] >= best[K - 1].gap || !(peaks[m] > 0)) continue;
      nearestOnBelly(rings, m, x, y, z, hit);
      if (hit.gap < best[K - 1].gap) insert(best, m, hit.gap, profileShare(hit.radius, peaks[m], cords[m]));
    }
    bindVertex(best, weights, K * v, chosen);
  }
  return packSlots(chosen, weights, rest.metrics, fit.perMetre);
}

/** Per muscle: the box of its belly's ring centres (min xyz, max xyz) and its largest ring radius. */
function bellyBoxes(rings: ArrayLike<number>, muscleCount: number): Float64Array {
  const out = new Float64Array(7 * muscleCount);
  for (let m = 0; m < muscleCount; m++) {
    const b = 7 * m;
    out.fill(Infinity, b, b + 3);
    out.fill(-Infinity, b + 3, b + 6);
    for (let k = BELLY_FIRST; k <= BELLY_LAST; k++) {
      const o = m * MUSCLE_STRIDE + k * RING_STRIDE;
      out[b + 6] = Math.max(out[b + 6], rings[o + RING.b]);
      for (let i = 0; i < 3; i++) {
        out[b + i] = Math.min(out[b + i], rings[o + i]);
        out[b + 3 + i] = Math.max(out[b + 3 + i], rings[o + i]);
      }
    }
  }
  return out;
}

/** cover(g): 1 up to BULGE_FULL, fading to 0 at BULGE_REACH (the header's formula). */
function cover(gap: number): number {
  const s = Math.min(1, Math.max(0, (gap - BULGE_FULL) / (BULGE_REACH - BULGE_FULL)));
  return (1 - s * s) ** 2;
}

/** p = (r - rT) / (r_peak - rT): the share of the peak's radius change the belly's surface shows at radius r. */
function profileShare(r: number, peak: number, cord: number): number {
  return peak > cord ? Math.min(1, Math.max(0, (r - cord) / (peak - cord))) : 0;
}

/** A vertex's weights from its candidates (nearest first): share_k * cover(g_k) * p_k, into weights/chosen at o. */
function bindVertex(best: Candidate[], weights: Float32Array, o: number, chosen: Int32Array): void {
  let total = 0;
  for (const c of best) {
    const s = c.muscle < 0 ? 1 : Math.min(1, Math.max(0, (c.gap - best[0].gap) / SECOND_WITHIN));
    c.share = (1 - s * s) ** 2;
    total += c.share;
  }
  for (let k = 0; k < best.length; k++) {
    const c = best[k];
    const w = c.muscle < 0 ? 0 : (c.share / total) * cover(c.gap) * c.profile;
    if (!(w > 0)) continue;
    chosen[o + k] = c.muscle;
    weights[o + k] = w;
  }
}

const hit = { gap: Infinity, radius: 0 };

/** Gap from point (x, y, z) to muscle m's belly tube, and the tube's radius at the nearest point. */
function nearestOnBelly(rings: ArrayLike<number>, m: number, x: number, y: number, z: number, out: typeof hit): void {
  out.gap = Infinity;
  out.radius = 0;
  for (let k = BELLY_FIRST; k < BELLY_LAST; k++) {
    const p = m * MUSCLE_STRIDE + k * RING_STRIDE;
    const q = p + RING_STRIDE;
    const ex = rings[q] - rings[p],
      ey = rings[q + 1] - rings[p + 1],
      ez = rings[q + 2] - rings[p + 2];
    const l2 = ex * ex + ey * ey + ez * ez;
    const dx = x - rings[p],
      dy = y - rings[p + 1],
      dz = z - rings[p + 2];
    const f = l2 > 0 ? Math.min(1, Math.max(0, (dx * ex + dy * ey + dz * ez) / l2)) : 0;
    const gx = dx - f * ex,
      gy = dy - f * ey,
      gz = dz - f * ez;
    const d = Math.sqrt(gx * gx + gy * gy + gz * gz);
    const rp = rings[p + RING.b];
    const rq = rings[q + RING.b];
    const r = rp + f * (rq - rp);
    if (d - r < out.gap) {
      out.gap = d - r;
      out.radius = r;
    }
  }
}

/** Keeps best[] sorted by gap (smallest first), one entry per muscle. */
function insert(best: Candidate[], muscle: number, gap: number, profile: number): void {
  let i = best.length - 1;
  while (i > 0 && best[i - 1].gap > gap) {
    best[i].muscle = best[i - 1].muscle;
    best[i].gap = best[i - 1].gap;
    best[i].profile = best[i - 1].profile;
    i--;
  }
  best[i].muscle = muscle;
  best[i].gap = gap;
  best[i].profile = profile;
}

/** Muscles that any vertex follows become slots (in muscle order). */
function packSlots(chosen: Int32Array, weights: Float32Array, metrics: ArrayLike<number>, perMetre: number): SkinBulge {
  const used = [...new Set(chosen.filter((m) => m >= 0))].sort((a, b) => a - b);
  const slotOf = new Map(used.map((m, s) => [m, s]));
  const slots = new Uint16Array(chosen.length);
  for (let i = 0; i < chosen.length; i++) slots[i] = chosen[i] >= 0 ? slotOf.get(chosen[i])! : 0;
  return {
    muscles: Int32Array.from(used),
    restOuter: Float32Array.from(used, (m) => metrics[m * METRIC_STRIDE_ + OUTER]),
    slots,
    weights,
    values: new Float32Array(used.length),
    perMetre,
  };
}

/** Muscle m's belly thickness: the largest semi-axis b (across the path and a fan's sheet) of its rings. */
export function bellyThickness(rings: ArrayLike<number>, m: number): number {
  let b = 0;
  for (let k = BELLY_FIRST; k <= BELLY_LAST; k++) b = Math.max(b, rings[m * MUSCLE_STRIDE + k * RING_STRIDE + RING.b]);
  return b;
}

/** Muscle m's tendon cord radius rT: the thinner end ring of its belly (g(u) = 0 there). */
function tendonCord(rings: ArrayLike<number>, m: number): number {
  const at = (k: number) => rings[m * MUSCLE_STRIDE + k * RING_STRIDE + RING.b];
  return Math.min(at(BELLY_FIRST), at(BELLY_LAST));
}

/**
 * This frame's pushes from a muscle frame's metrics (or none: null): d_m = h_m - h_m,rest per slot, h
 * METRIC.outer. No allocation.
 */
export function setBulge(bulge: SkinBulge, metrics: ArrayLike<number> | null): void {
  const { muscles, restOuter, values, perMetre } = bulge;
  for (let s = 0; s < muscles.length; s++)
    values[s] = metrics ? (metrics[muscles[s] * METRIC_STRIDE_ + OUTER] - restOuter[s]) * perMetre : 0;
}

/** Vertex v's push along its normal this frame: sum_k weight_k values[slot_k] (pose units). */
export function vertexPush(bulge: SkinBulge, v: number): number {
  return slotPush(bulge, BULGE_INFLUENCES, v);
}
