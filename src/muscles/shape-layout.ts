// The packed per-frame shape buffer, defined once: what the shape evaluator (shape.ts) writes, the
// renderer uploads as one float texture (a row per muscle) and the GPU turns into tube surfaces
// (src/render/muscle-tube-shader.ts), and what the CPU mesh (tube-mesh.ts) and picking read.
//
// Every muscle is RINGS cross-sections along its path: TENDON_SEGMENTS segments of origin tendon, the
// belly from ring BELLY_FIRST to ring BELLY_LAST, TENDON_SEGMENTS segments of insertion tendon. A ring
// is an ellipse: centre c, semi-axis a along the unit vector u (perpendicular to the path's tangent t
// there) and semi-axis b along w = normalize(t x u). The tangent is not stored: it is the direction
// between the ring's neighbours (`ringTangent` below, the same rule in the shader).

/** Segments of tendon cord at each end (rings evenly spaced along the tendon's arc). */
export const TENDON_SEGMENTS = 3;
/** Cross-sections of the belly, both end rings included. */
export const BELLY_RINGS = 14;
export const RINGS = BELLY_RINGS + 2 * TENDON_SEGMENTS;
export const BELLY_FIRST = TENDON_SEGMENTS;
export const BELLY_LAST = TENDON_SEGMENTS + BELLY_RINGS - 1;

/** Floats per ring: centre, a, u, b (two RGBA texels). */
export const RING = { cx: 0, cy: 1, cz: 2, a: 3, ux: 4, uy: 5, uz: 6, b: 7 } as const;
export const RING_STRIDE = 8;
/** Floats per muscle in the shape buffer. */
export const MUSCLE_STRIDE = RINGS * RING_STRIDE;
/** Texels per muscle row of the shape texture (RGBA float). */
export const TEXELS_PER_MUSCLE = MUSCLE_STRIDE / 4;

/** Vertices around a ring of the drawn (and measured) surface. */
export const TUBE_SIDES = 12;
/** Area of a ring's TUBE_SIDES-gon per a * b (pi for a true ellipse): (n / 2) sin(2 pi / n). */
export const RING_POLYGON_AREA = (TUBE_SIDES / 2) * Math.sin((2 * Math.PI) / TUBE_SIDES);

/** Per-muscle outputs of one evaluation, METRIC_STRIDE floats per muscle. */
export const METRIC = {
  /** Actuator (path) length, world units. */
  length: 0,
  /** Fibre length = length - tendon length (the belly's arc). */
  fibreLength: 1,
  /** length / rest length - 1, rest = L0 + LT (fibres at their optimal length). */
  strain: 2,
  /** Volume of the belly's polyhedral surface (only when measured, else NaN). */
  volume: 3,
  /** 1 when the belly hit its shortest allowed length this frame (tendons gave way). */
  clamped: 4,
  /** Largest cross-section radius sqrt(a b) of the belly. */
  radius: 5,
  /**
   * Height of the belly's outer surface above its path: the largest b + s over its rings, s how far
   * the ring's centre moved out off its bones (bone-contact.ts; 0 off them). What the skin follows
   * (src/skin/bulge.ts).
   */
  outer: 6,
} as const;
export const METRIC_STRIDE = 7;

/** One evaluation's outputs. Allocate with createShapeFrame(), reuse every frame. */
export interface ShapeFrame {
  /** MUSCLE_STRIDE floats per muscle (see RING). */
  rings: Float32Array;
  metrics: Float32Array;
}

export function createShapeFrame(muscleCount: number): ShapeFrame {
  return {
    rings: new Float32Array(muscleCount * MUSCLE_STRIDE),
    metrics: new Float32Array(muscleCount * METRIC_STRIDE),
  };
}

/**
 * Unit tangent at ring k of muscle m into out[o..o+2]: the direction from ring k - j to ring k + j
 * (indices clamped to the muscle's rings) for the smallest j whose rings do not coincide. Returns
 * false when every ring coincides (no direction).
 */
export function ringTangent(rings: ArrayLike<number>, m: number, k: number, out: Float64Array, o: number): boolean {
  const base = m * MUSCLE_STRIDE;
  for (let j = 1; j < RINGS; j++) {
    const p = base + Math.max(0, k - j) * RING_STRIDE;
    const q = base + Math.min(RINGS - 1, k + j) * RING_STRIDE;
    const x = rings[q] - rings[p];
    const y = rings[q + 1] - rings[p + 1];
    const z = rings[q + 2] - rings[p + 2];
    const l = Math.sqrt(x * x + y * y + z * z);
    if (l > 1e-9) {
      out[o] = x / l;
      out[o + 1] = y / l;
      out[o + 2] = z / l;
      return true;
    }
  }
  return false;
}
