// Every tendon's wrapped path, per frame, from a figure's body matrices (a `BodyPose`): built once from
// a `BodyModel`, then `evaluate` writes all paths into ONE packed frame buffer (layout below) without
// allocating. The wrapping is MuJoCo's (wrap.ts); arcs are sampled so that the drawn polyline never
// cuts through a wrap surface.
//
// Inputs per frame: 16 floats per body, column-major, body-local model metres -> world in the pose's
// units (the subject fit included). Sites and geom centres are mapped by their body's matrix exactly.
// A wrap surface under a matrix whose linear part A is not a rotation (the fit's scale, possibly
// NON-UNIFORM) becomes an elliptic cylinder / an ellipsoid; Sinew wraps over the closest circular one:
// - cylinder: its axis is the image of the geom's axis (direction A z_g, through the mapped centre),
//   exact; its radius r' = r sqrt(|det A| / |A z_g|), the circle with the cross-section's area (a unit
//   length of the geom's cylinder, volume pi r^2, maps to volume |det A| pi r^2 over axial length
//   |A z_g|); for a uniform scale s, r' = s r.
// - sphere: radius r' = r cbrt(|det A|), the sphere of the ellipsoid's volume (s r for a uniform s).
// - The geom's frame is A's image made orthonormal (cylinder: z' = A z_g / |A z_g|, x' = A x_g without
//   its z' part, normalised, y' = z' x x'; sphere: from x' and y' the same way).
// Under a rigid (or uniformly scaled) pose the paths are MuJoCo's exactly (scaled by s); lengths come
// out in the pose's units.
//
// THE FRAME BUFFER (`TendonPathFrame`, one ArrayBuffer, views defined by `TendonPathLayout.bytes`):
//   length  Float64Array[n]       path length of slot i (MuJoCo's ten_length: straight parts + arcs)
//   count   Int32Array[n]         points of slot i this frame (2 .. capacity[i])
//   points  Float32Array[3 * P]   x, y, z of every point slot
//   ref     Int32Array[P]         per point: the site's index (site), the wrap geom's index into
//                                 model.geoms (tangent, arc), -1 (pulley)
//   kind    Uint8Array[P]         per point: PATH_POINT.site, .tangent, .arc or .pulley
// Slot i is the model's tendon layout.tendon[i] (all tendons in model order, or the list given to
// the evaluator, e.g. one per muscle). Its points are point slots start[i] .. start[i] + count[i] - 1,
// in path order: the tendon's sites, and where it wraps a surface, the tangent point where it meets
// the surface, the arc's corner points, the tangent point where it leaves; a pulley is a point
// (0, 0, 0) of kind pulley that ends one branch of the path (do not join across it). The two tangent
// points coincide (and there are no corners) where a side site inside the surface makes the path
// touch it at a single point. `start`, `capacity` and P are fixed at build time (sites + pulleys +
// per wrap geom 2 tangent points and up to ceil(2 pi / arcStep) corners), so a frame never grows.
// (points, start, count, length) is exactly `MusclePaths` of shape.ts.
//
// Arc corners: an arc of sweep angle phi gets n = ceil(|phi| / arcStep) corners, the vertices of the
// polyline circumscribed about it (wrap.ts, sampleWrapArc): every segment from the first tangent point
// through the corners to the second touches the surface at one point and stays outside it. Corners lie
// off the surface by r (1 / cos(phi / 2n) - 1): at most 0.86 % of the radius at the default 15 degrees.

import type { BodyModel } from '../anatomy/body-model.ts';
import { bodyPoint, writeMatrix } from '../anatomy/model-fk.ts';
import {
  buildTendonTable,
  createTendonPath,
  evaluateTendon,
  GEOM_CENTER,
  GEOM_RADIUS,
  GEOM_ROTATION,
  GEOM_STRIDE,
  OBJ_SITE,
  POINT_PULLEY,
  POINT_SITE,
  sampleWrapArc,
  TendonDefinitionError,
  type TendonPath,
  type TendonTable,
  WRAP_AXIS,
  WRAP_CYLINDER,
  WRAP_RESULT_SIZE,
  WRAP_SPHERE,
  WRAP_T0,
  WRAP_T1,
} from './wrap.ts';

// Imported names copied into module constants: the per-frame code must not go through an import
// binding (module namespace getters under the Node test, CLI and bench loaders).
const bodyPoint_ = bodyPoint;
const evaluateTendon_ = evaluateTendon;
const sampleWrapArc_ = sampleWrapArc;
const GEOM_CENTER_ = GEOM_CENTER;
const GEOM_RADIUS_ = GEOM_RADIUS;
const GEOM_ROTATION_ = GEOM_ROTATION;
const GEOM_STRIDE_ = GEOM_STRIDE;
const POINT_PULLEY_ = POINT_PULLEY;
const POINT_SITE_ = POINT_SITE;
const WRAP_AXIS_ = WRAP_AXIS;
const WRAP_T0_ = WRAP_T0;
const WRAP_T1_ = WRAP_T1;

/** What a path point is (TendonPathFrame.kind). */
export const PATH_POINT = { site: 0, tangent: 1, arc: 2, pulley: 3 } as const;

/** Default largest angle between arc corners: 15 degrees. */
export const DEFAULT_ARC_STEP = Math.PI / 12;

export interface TendonPathLayout {
  /** Path slots in a frame. */
  count: number;
  /** Per slot: the model tendon it holds. */
  tendon: Int32Array;
  /** Per slot: its first point slot, and how many point slots it has. */
  start: Int32Array;
  capacity: Int32Array;
  /** Point slots in a frame (P). */
  points: number;
  /** Largest angle between arc corners, radians. */
  arcStep: number;
  /** Byte offsets of the views in the frame's ArrayBuffer, and its size. */
  bytes: { length: number; count: number; points: number; ref: number; kind: number; total: number };
}

/** One frame of every slot's path: views on one ArrayBuffer (layout in the file comment). */
export interface TendonPathFrame {
  buffer: ArrayBuffer;
  length: Float64Array;
  count: Int32Array;
  points: Float32Array;
  ref: Int32Array;
  kind: Uint8Array;
}

export interface TendonPathOptions {
  /** Model tendons to evaluate, one slot each, in this order (default: all, in model order). */
  tendons?: readonly number[];
  /** Largest angle between arc corners, radians, in (0, pi/2] (default DEFAULT_ARC_STEP). */
  arcStep?: number;
}

export interface TendonPathEvaluator {
  readonly layout: TendonPathLayout;
  /** Writes every slot's path for the body matrices (16 per body, see the file comment) into `out`. */
  evaluate(matrices: ArrayLike<number>, out: TendonPathFrame): void;
  /**
   * Lengths only (the batch path of whole-clip tracks): slot i's path length (the same number as
   * `evaluate` writes into TendonPathFrame.length) into lengths[offset + i]; no points, no arc samples.
   */
  evaluateLengths(matrices: ArrayLike<number>, lengths: { [i: number]: number }, offset?: number): void;
}

/** A model the evaluator cannot use: names the tendon, site or geom. */
export class TendonPathError extends Error {
  override readonly name = 'TendonPathError';
}

/** The frame views over `buffer` (a new one by default; or one received from a worker). */
export function createTendonPathFrame(
  layout: TendonPathLayout,
  buffer: ArrayBuffer = new ArrayBuffer(layout.bytes.total),
): TendonPathFrame {
  const b = layout.bytes;
  if (buffer.byteLength !== b.total)
    throw new TendonPathError(`a tendon path frame has ${b.total} bytes, this buffer ${buffer.byteLength}`);
  return {
    buffer,
    length: new Float64Array(buffer, b.length, layout.count),
    count: new Int32Array(buffer, b.count, layout.count),
    points: new Float32Array(buffer, b.points, 3 * layout.points),
    ref: new Int32Array(buffer, b.ref, layout.points),
    kind: new Uint8Array(buffer, b.kind, layout.points),
  };
}

function frameBytes(n: number, points: number): TendonPathLayout['bytes'] {
  const length = 0;
  const count = length + 8 * n;
  const pts = count + 4 * n;
  const ref = pts + 12 * points;
  const kind = ref + 4 * points;
  return { length, count, points: pts, ref, kind, total: Math.ceil((kind + points) / 8) * 8 };
}

/** Most corners one arc can get: a full turn. */
const maxCorners = (arcStep: number): number => Math.ceil((2 * Math.PI) / arcStep);

function buildLayout(table: TendonTable, tendons: Int32Array, arcStep: number): TendonPathLayout {
  const corners = maxCorners(arcStep);
  const start = new Int32Array(tendons.length);
  const capacity = new Int32Array(tendons.length);
  let points = 0;
  tendons.forEach((t, i) => {
    let geoms = 0;
    for (let j = table.start[t]; j < table.start[t + 1]; j++)
      if (table.kind[j] === WRAP_SPHERE || table.kind[j] === WRAP_CYLINDER) geoms++;
    start[i] = points;
    capacity[i] = table.maxPoints[t] + geoms * corners;
    points += capacity[i];
  });
  return {
    count: tendons.length,
    tendon: tendons,
    start,
    capacity,
    points,
    arcStep,
    bytes: frameBytes(tendons.length, points),
  };
}

function checkModel(model: BodyModel): void {
  const nb = model.bodies.length;
  const ns = model.siteNames.length;
  if (model.siteBody.length !== ns || model.sitePos.length !== 3 * ns)
    throw new TendonPathError(
      `the model has ${ns} site names but ${model.siteBody.length} site bodies and ${model.sitePos.length / 3} site positions`,
    );
  model.siteBody.forEach((b, s) => {
    if (!(b >= 0 && b < nb))
      throw new TendonPathError(`site '${model.siteNames[s]}': body index ${b} is not in 0..${nb - 1}`);
  });
  model.geoms.forEach((g) => {
    if (!(g.body >= 0 && g.body < nb))
      throw new TendonPathError(`wrap geom '${g.name}': body index ${g.body} is not in 0..${nb - 1}`);
    if (!(g.radius > 0 && g.radius < Infinity))
      throw new TendonPathError(`wrap geom '${g.name}': radius ${g.radius} is not a positive number`);
  });
}

/** Each wrap geom's placement in its body (column-major 4x4, from its pos and quat). */
function geomLocalMatrices(model: BodyModel): Float64Array {
  const out = new Float64Array(16 * model.geoms.length);
  const q = new Float64Array(4);
  const x = new Float64Array(3);
  model.geoms.forEach((g, i) => {
    const n = Math.hypot(...g.quat);
    for (let c = 0; c < 4; c++) q[c] = g.quat[c] / n;
    x.set(g.pos);
    writeMatrix(q, 0, x, 0, out, 16 * i);
  });
  return out;
}

// Per-frame scratch of placeGeom: the image of the geom's three axes under the body's linear part.
const axes = new Float64Array(9);

/**
 * World wrap geom g (GEOM_STRIDE floats into `geoms`) from its body's matrix M (matrices[16 b..]) and
 * its local placement G: centre M G_t; frame and radius as in the file comment.
 */
function placeGeom(
  matrices: ArrayLike<number>,
  b: number,
  G: Float64Array,
  radii: Float64Array,
  cylinder: boolean,
  geoms: Float64Array,
  g: number,
): void {
  const m = 16 * b;
  const o = g * GEOM_STRIDE_;
  const gl = 16 * g;
  bodyPoint_(matrices, b, G[gl + 12], G[gl + 13], G[gl + 14], geoms, o + GEOM_CENTER_);
  // axes[3c..3c+2] = A * (column c of G's rotation)
  for (let c = 0; c < 3; c++) {
    const gx = G[gl + 4 * c],
      gy = G[gl + 4 * c + 1],
      gz = G[gl + 4 * c + 2];
    for (let r = 0; r < 3; r++)
      axes[3 * c + r] = matrices[m + r] * gx + matrices[m + 4 + r] * gy + matrices[m + 8 + r] * gz;
  }
  const det =
    axes[0] * (axes[4] * axes[8] - axes[5] * axes[7]) -
    axes[1] * (axes[3] * axes[8] - axes[5] * axes[6]) +
    axes[2] * (axes[3] * axes[7] - axes[4] * axes[6]);
  // Orthonormalise: the kept axis first (cylinder z, sphere x), then the next one without it.
  const first = cylinder ? 2 : 0;
  const second = cylinder ? 0 : 1;
  const keptLength = normalizeAxis(first);
  const along =
    axes[3 * second] * axes[3 * first] +
    axes[3 * second + 1] * axes[3 * first + 1] +
    axes[3 * second + 2] * axes[3 * first + 2];
  for (let r = 0; r < 3; r++) axes[3 * second + r] -= along * axes[3 * first + r];
  normalizeAxis(second);
  // the third = first x second (z x x = y for a cylinder, x x y = z for a sphere)
  const third = 3 - first - second;
  const ax = axes[3 * first],
    ay = axes[3 * first + 1],
    az = axes[3 * first + 2];
  const cx = axes[3 * second],
    cy = axes[3 * second + 1],
    cz = axes[3 * second + 2];
  axes[3 * third] = ay * cz - az * cy;
  axes[3 * third + 1] = az * cx - ax * cz;
  axes[3 * third + 2] = ax * cy - ay * cx;
  // rotation row-major, columns = the axes
  for (let r = 0; r < 3; r++) for (let k = 0; k < 3; k++) geoms[o + GEOM_ROTATION_ + 3 * r + k] = axes[3 * k + r]!;
  geoms[o + GEOM_RADIUS_] = radii[g] * (cylinder ? Math.sqrt(Math.abs(det) / keptLength) : Math.cbrt(Math.abs(det)));
}

/** Point k of the evaluated path into point slot w of the frame, with its kind and reference. */
function putPoint(path: TendonPath, k: number, out: TendonPathFrame, w: number, kind: number, ref: number): void {
  out.points[3 * w] = path.points[3 * k]!;
  out.points[3 * w + 1] = path.points[3 * k + 1]!;
  out.points[3 * w + 2] = path.points[3 * k + 2]!;
  out.kind[w] = kind;
  out.ref[w] = ref;
}

/** Makes axis c of `axes` unit length; returns the length it had. */
function normalizeAxis(c: number): number {
  const n = Math.sqrt(
    axes[3 * c] * axes[3 * c] + axes[3 * c + 1] * axes[3 * c + 1] + axes[3 * c + 2] * axes[3 * c + 2],
  );
  for (let r = 0; r < 3; r++) axes[3 * c + r] /= n;
  return n;
}

export function createTendonPathEvaluator(model: BodyModel, options: TendonPathOptions = {}): TendonPathEvaluator {
  checkModel(model);
  const arcStep = options.arcStep ?? DEFAULT_ARC_STEP;
  if (!(arcStep > 0 && arcStep <= Math.PI / 2)) throw new TendonPathError(`arcStep ${arcStep} is not in (0, pi/2]`);
  let table: TendonTable;
  try {
    table = buildTendonTable(
      model.tendons,
      model.geoms.map((g) => g.type),
      model.siteNames.length,
    );
  } catch (e) {
    if (e instanceof TendonDefinitionError)
      throw new TendonPathError(`tendon '${model.tendons[e.tendon].name}', object ${e.object}: ${e.detail}`);
    throw e;
  }
  const tendons = Int32Array.from(options.tendons ?? model.tendons.map((_, t) => t));
  tendons.forEach((t) => {
    if (!(t >= 0 && t < model.tendons.length))
      throw new TendonPathError(`tendon index ${t} is not in 0..${model.tendons.length - 1}`);
  });
  const layout = buildLayout(table, tendons, arcStep);

  const ns = model.siteNames.length;
  const ng = model.geoms.length;
  const siteBody = model.siteBody;
  const sitePos = model.sitePos;
  const geomBody = Int32Array.from(model.geoms, (g) => g.body);
  const geomRadius = Float64Array.from(model.geoms, (g) => g.radius);
  const geomCylinder = Uint8Array.from(model.geoms, (g) => (g.type === 'cylinder' ? 1 : 0));
  const geomLocal = geomLocalMatrices(model);
  const sites = new Float64Array(3 * ns);
  // The sites the evaluated tendons use (path and side sites): the only ones placed per frame.
  const used = new Set<number>();
  for (const t of tendons) {
    for (let j = table.start[t]; j < table.start[t + 1]; j++) {
      if (table.kind[j] === OBJ_SITE) used.add(table.ref[j]);
      if (table.side[j] >= 0) used.add(table.side[j]);
    }
  }
  const usedSites = Int32Array.from([...used].sort((a, b) => a - b));
  const geoms = new Float64Array(GEOM_STRIDE * ng);
  const path: TendonPath = createTendonPath(Math.max(2, ...Array.from(tendons, (t) => table.maxPoints[t])));
  const arc = new Float64Array(WRAP_RESULT_SIZE);
  const corners = maxCorners(arcStep);

  /** Copies the evaluated path of slot i into the frame, sampling each arc; returns the point count. */
  function writeSlot(i: number, out: TendonPathFrame): number {
    const first = layout.start[i];
    let w = first;
    for (let k = 0; k < path.count; k++) {
      const obj = path.obj[k];
      if (obj === POINT_SITE_) putPoint(path, k, out, w++, PATH_POINT.site, path.site[k]);
      else if (obj === POINT_PULLEY_) putPoint(path, k, out, w++, PATH_POINT.pulley, -1);
      else {
        // A wrap pair: tangent, corners, tangent (k + 1).
        putPoint(path, k, out, w++, PATH_POINT.tangent, obj);
        for (let c = 0; c < 3; c++) {
          arc[WRAP_T0_ + c] = path.points[3 * k + c]!;
          arc[WRAP_T1_ + c] = path.points[3 * k + 3 + c]!;
        }
        for (let c = 0; c < 4; c++) arc[WRAP_AXIS_ + c] = path.arcs[4 * k + c]!;
        const sweep = Math.abs(arc[WRAP_AXIS_ + 3]);
        const n = sweep > 0 ? Math.min(corners, Math.ceil(sweep / arcStep)) : 0;
        sampleWrapArc_(arc, 0, geoms, obj * GEOM_STRIDE_, n, true, out.points, 3 * w, 3);
        for (let c = 0; c < n; c++) {
          out.kind[w] = PATH_POINT.arc;
          out.ref[w++] = obj;
        }
        putPoint(path, ++k, out, w++, PATH_POINT.tangent, obj);
      }
    }
    return w - first;
  }

  /** The used sites and every wrap geom in the world of `matrices`. */
  function place(matrices: ArrayLike<number>): void {
    for (let k = 0; k < usedSites.length; k++) {
      const s = usedSites[k];
      bodyPoint_(matrices, siteBody[s], sitePos[3 * s], sitePos[3 * s + 1], sitePos[3 * s + 2], sites, 3 * s);
    }
    for (let g = 0; g < ng; g++)
      placeGeom(matrices, geomBody[g], geomLocal, geomRadius, geomCylinder[g] === 1, geoms, g);
  }

  function evaluate(matrices: ArrayLike<number>, out: TendonPathFrame): void {
    place(matrices);
    for (let i = 0; i < layout.count; i++) {
      evaluateTendon_(table, layout.tendon[i], sites, geoms, path);
      out.length[i] = path.length;
      out.count[i] = writeSlot(i, out);
    }
  }

  function evaluateLengths(matrices: ArrayLike<number>, lengths: { [i: number]: number }, offset = 0): void {
    place(matrices);
    for (let i = 0; i < layout.count; i++) {
      evaluateTendon_(table, layout.tendon[i], sites, geoms, path);
      lengths[offset + i] = path.length;
    }
  }

  return { layout, evaluate, evaluateLengths };
}
