// Volume-preserving correction: the skin keeps its rest volume while it moves.
//
// Dual-quaternion skinning (src/skin/dq.ts) keeps each bone's part rigid, but the blended band round a
// joint still gains or loses volume as the joint turns: the skin over a flexed knee or hip folds into
// itself, a raised arm stretches the armpit. Over the shared clips that is up to 10 % of the body
// (61_08: deep knee, hip and trunk flexion). The correction follows the pose-space idea of Lewis,
// Cordner and Fong (2000, "Pose space deformation: a unified approach to shape interpolation and
// skeleton-driven deformation", SIGGRAPH): a correction of the bind mesh per joint, a function of that
// joint's rotation learnt once from samples of it, added before skinning.
//
// Rest volume: the skin at the skeleton's rest pose (CMU's T-pose, every G = I). That is the body the
// fit puts on the subject, and everything else that moves with the pose is measured from it too (the
// muscles' rest lengths and bellies, the bulge): at rest the correction is exactly zero and the fitted
// skin is left as fitted. (MakeHuman's modelled A-pose encloses 3.5-5 % less, nearly all of it in the
// trunk: the fit straightens MakeHuman's curved spine onto CMU's. Holding that volume would shrink the
// lower trunk by some 15 mm in every upright frame.)
//
// Model, per joint j (a bone c with rotation channels and skin on both sides of it, at c's start):
//   - its rotation relative to the parent in the bone's own frame: M = C^T G_p^T G_c C (C the ASF
//     axis frame: what the AMC channels rotate), as a unit quaternion (x, y, z, w), w >= 0;
//   - the volume change when only this joint turns: dV_j(M) = sum_k a_jk m_k over the monomials
//     m = (x, y, z, x^2, y^2, z^2, xy, yz, zx) of the channels the bone has (a knee: x, x^2), zero at
//     rest. Least squares over samples of M spread over the ASF `limits` of its channels, each
//     sample's dV measured exactly on the skinned mesh (only the band round the joint is skinned: the
//     parts on either side move rigidly, and a rigid part's volume change is a closed form, below).
//     Joints act on different bands, so the changes add: on every shared clip the sum of the joints'
//     changes is within 1-2 % of the body of the whole pose's;
//   - the vertices the joint blends, with h = 4 w (1 - w), w their skin weight on the joint's side of
//     the skeleton (1 halfway through the blend, 0 where one side alone moves them), up to
//     VOLUME_INFLUENCES joints per vertex, are pushed along their bind normals by
//       push_j = -dV_j(M) / A_j,   A_j = sum_v h_vj area_v
//     since moving a surface by d along its normal changes the volume by d x its area, to first
//     order: the joint's change undone.
// Per frame: setSkinVolume (the pushes from the pose, no allocation, a few microseconds) and
//   bind' = bind + n * (sum_k h_k push_(joint_k) + the muscle bulge, src/skin/bulge.ts)
// before the dual-quaternion blend, the same on the CPU (src/skin/pose.ts) and in the vertex shader
// (src/render/skin-layer.ts).
//
// Rigid part (x -> R x + t): each triangle's signed tetrahedron det[a, b, c] / 6 (closedMeshVolume's
// term, src/anatomy/closed-mesh.ts) becomes
//   det[Ra + t, Rb + t, Rc + t] / 6 = det[a, b, c] / 6 + t . R (a x b + b x c + c x a) / 6
// so a rigid part's change is t . R S / 6 with S the sum of those cross products at rest.

import { closedMeshVolume } from '../anatomy/closed-mesh.ts';
import { createPose, restPose } from '../kinematics/fk.ts';
import { matrixToQuat, mul3, rotateLeft, setIdentity } from '../kinematics/rotation.ts';
import type { Pose, Skeleton, Units } from '../kinematics/types.ts';
import { SKIN_INFLUENCES } from './asset.ts';
import { DQ_STRIDE, poseDualQuats, skinPoints } from './dq.ts';
import { vertexAreas } from './mesh.ts';
import { slotPush } from './push.ts';

/** Joints whose correction a vertex follows. */
export const VOLUME_INFLUENCES = 2;
/** Monomials of the model: x, y, z, x^2, y^2, z^2, xy, yz, zx of the joint quaternion's vector part. */
const TERMS = 9;
const TERM_AXES: readonly (readonly number[])[] = [[0], [1], [2], [0, 0], [1, 1], [2, 2], [0, 1], [1, 2], [2, 0]];
/** Samples of a joint's rotation, by the number of its rotation channels (1, 2, 3). */
const SAMPLES = [0, 9, 16, 32];
/** Range of a rotation channel the ASF gives no limits for (radians). */
const DEFAULT_LIMIT = Math.PI / 2;

export interface SkinVolume {
  /** The bone of each joint (the joint is at its start), and that bone's parent. */
  joints: Int32Array;
  parents: Int32Array;
  /** Per joint, the bone's ASF axis frame C (row-major 3x3). */
  frames: Float64Array;
  /** Per joint, TERMS model coefficients: volume change (pose units^3). */
  coefficients: Float64Array;
  /** Per joint, the area that carries its push: sum of h x vertex area (bind space, pose units^2). */
  area: Float64Array;
  /** Per vertex, VOLUME_INFLUENCES joints (as skeleton bone indices) and their h (0 = none). */
  slots: Uint8Array;
  weights: Float32Array;
  /** This frame's push per skeleton bone (the joint at its start; pose units). setSkinVolume writes it. */
  values: Float32Array;
}

/** What the correction needs of a fit (src/skin/fit.ts). */
export interface VolumeFitInput {
  skeleton: Skeleton;
  units: Units;
  vertexCount: number;
  triangles: Uint16Array;
  bind: Float32Array;
  bones: Uint8Array;
  weights: Float32Array;
  bindRotations: Float64Array;
  bindOffsets: Float64Array;
}

// ------------------------------------------------------------------------------ per frame

const ab = new Float64Array(9);
const abc = new Float64Array(9);
const rel = new Float64Array(9);
const quat = new Float64Array(4);
const terms = new Float64Array(TERMS);

/** The joint rotation M = C^T G_p^T G_c C of a pose (pose.world, column-major) into rel (row-major). */
function jointRotation(world: ArrayLike<number>, frames: Float64Array, j: number, p: number, c: number): void {
  // G(i, r) of bone b is world[16 b + 4 r + i].
  for (let r = 0; r < 3; r++)
    for (let k = 0; k < 3; k++)
      ab[3 * r + k] =
        world[16 * p + 4 * r] * world[16 * c + 4 * k] +
        world[16 * p + 4 * r + 1] * world[16 * c + 4 * k + 1] +
        world[16 * p + 4 * r + 2] * world[16 * c + 4 * k + 2];
  mul3(ab, 0, frames, 9 * j, abc, 0);
  transposeTimes(frames, 9 * j, abc, rel);
}

/** out = C^T y (C at c[o..], row-major 3x3). */
function transposeTimes(c: Float64Array, o: number, y: Float64Array, out: Float64Array): void {
  for (let r = 0; r < 3; r++)
    for (let k = 0; k < 3; k++) out[3 * r + k] = c[o + r] * y[k] + c[o + 3 + r] * y[3 + k] + c[o + 6 + r] * y[6 + k];
}

/** The monomials of a rotation matrix m (row-major) into terms. */
function rotationTerms(m: Float64Array): void {
  matrixToQuat(m, 0, quat, 0);
  const s = quat[3] < 0 ? -1 : 1;
  const x = s * quat[0],
    y = s * quat[1],
    z = s * quat[2];
  terms[0] = x;
  terms[1] = y;
  terms[2] = z;
  terms[3] = x * x;
  terms[4] = y * y;
  terms[5] = z * z;
  terms[6] = x * y;
  terms[7] = y * z;
  terms[8] = z * x;
}

/** This frame's pushes from a pose (the fit's units). No allocation. */
export function setSkinVolume(volume: SkinVolume, pose: Pose): void {
  const { joints, parents, frames, coefficients, area, values } = volume;
  for (let j = 0; j < joints.length; j++) {
    jointRotation(pose.world, frames, j, parents[j], joints[j]);
    rotationTerms(rel);
    let dv = 0;
    for (let k = 0; k < TERMS; k++) dv += coefficients[TERMS * j + k] * terms[k];
    values[joints[j]] = -dv / area[j];
  }
}

/** Vertex v's push along its normal this frame: sum_k h_k values[joint_k] (pose units). */
export function volumePush(volume: SkinVolume, v: number): number {
  return slotPush(volume, VOLUME_INFLUENCES, v);
}

// ------------------------------------------------------------------------------- binding

/** No correction (a fit whose binding is still being computed elsewhere): every push 0. */
export function emptySkinVolume(boneCount: number, vertexCount: number): SkinVolume {
  return {
    joints: new Int32Array(0),
    parents: new Int32Array(0),
    frames: new Float64Array(0),
    coefficients: new Float64Array(0),
    area: new Float64Array(0),
    slots: new Uint8Array(VOLUME_INFLUENCES * vertexCount),
    weights: new Float32Array(VOLUME_INFLUENCES * vertexCount),
    values: new Float32Array(boneCount),
  };
}

/** The per-joint models and the vertices' joints, for a fit (setup: once per fit, allocates). */
export function bindSkinVolume(fit: VolumeFitInput): SkinVolume {
  const { skeleton, vertexCount: N } = fit;
  const n = skeleton.boneCount;
  const rest = restPose(skeleton, createPose(skeleton, fit.units));
  const dq = new Float32Array(DQ_STRIDE * n);
  poseDualQuats(rest, fit.bindRotations, fit.bindOffsets, n, dq);
  const restSkin = new Float64Array(3 * N);
  skinPoints(fit.bind, fit.bones, fit.weights, dq, N, restSkin);
  const areas = vertexAreas(fit.bind, fit.triangles);
  const sampler = new JointSampler(fit, rest, restSkin);
  const bestJoint = new Int32Array(VOLUME_INFLUENCES * N).fill(-1);
  const bestH = new Float32Array(VOLUME_INFLUENCES * N);
  const models: { bone: number; coefficients: Float64Array }[] = [];
  const side = new Float64Array(N);
  for (let c = 1; c < n; c++) {
    if (!skeleton.dofs[c].some((d) => d === 'rx' || d === 'ry' || d === 'rz')) continue;
    const inside = subtreeOf(skeleton, c);
    if (!sideWeights(fit, inside, side)) continue;
    models.push({ bone: c, coefficients: sampler.fitJoint(c, inside, side) });
    for (let v = 0; v < N; v++) keepStrongest(bestJoint, bestH, v, c, 4 * side[v] * (1 - side[v]));
  }
  const slotOf = new Map(models.map((m, j) => [m.bone, j]));
  const area = new Float64Array(models.length);
  for (let i = 0; i < bestJoint.length; i++)
    if (bestJoint[i] >= 0) area[slotOf.get(bestJoint[i])!] += bestH[i] * areas[Math.floor(i / VOLUME_INFLUENCES)];
  const kept = models.filter((_, j) => area[j] > 0);
  return {
    joints: Int32Array.from(kept, (m) => m.bone),
    parents: Int32Array.from(kept, (m) => skeleton.parents[m.bone]),
    frames: Float64Array.from(kept.flatMap((m) => Array.from(skeleton.axes.subarray(9 * m.bone, 9 * m.bone + 9)))),
    coefficients: Float64Array.from(kept.flatMap((m) => Array.from(m.coefficients))),
    area: Float64Array.from(kept, (m) => area[slotOf.get(m.bone)!]),
    slots: Uint8Array.from(bestJoint, (b) => Math.max(0, b)),
    weights: bestH,
    values: new Float32Array(n),
  };
}

/** 1 for bone c and the bones below it. */
function subtreeOf(skeleton: Skeleton, c: number): Uint8Array {
  const inside = new Uint8Array(skeleton.boneCount);
  inside[c] = 1;
  for (let b = c + 1; b < skeleton.boneCount; b++) if (inside[skeleton.parents[b]]) inside[b] = 1;
  return inside;
}

/** Each vertex's skin weight on the bones marked in `inside`, into out; false when no vertex is blended across. */
function sideWeights(fit: VolumeFitInput, inside: Uint8Array, out: Float64Array): boolean {
  let blended = false;
  for (let v = 0; v < fit.vertexCount; v++) {
    let w = 0;
    for (let k = 0; k < SKIN_INFLUENCES; k++)
      if (inside[fit.bones[SKIN_INFLUENCES * v + k]]) w += fit.weights[SKIN_INFLUENCES * v + k];
    out[v] = w < MIXED ? 0 : w > 1 - MIXED ? 1 : w;
    if (out[v] > 0 && out[v] < 1) blended = true;
  }
  return blended;
}

/** Weights closer than this to 0 or 1 count as 0 or 1 (one side alone moves the vertex). */
const MIXED = 1e-6;

/** Keeps each vertex's VOLUME_INFLUENCES largest h, strongest first. */
function keepStrongest(joint: Int32Array, h: Float32Array, v: number, c: number, value: number): void {
  if (!(value > 0)) return;
  let i = VOLUME_INFLUENCES - 1;
  const o = VOLUME_INFLUENCES * v;
  if (value <= h[o + i]) return;
  while (i > 0 && h[o + i - 1] < value) {
    h[o + i] = h[o + i - 1];
    joint[o + i] = joint[o + i - 1];
    i--;
  }
  h[o + i] = value;
  joint[o + i] = c;
}

const AXIS: Record<string, number> = { rx: 0, ry: 1, rz: 2 };

/** Samples one joint at a time: the exact volume change of the skin when only that joint turns. */
class JointSampler {
  private readonly pose: Pose;
  private readonly dq: Float32Array;
  private readonly m = new Float64Array(9);
  private readonly r = new Float64Array(9);
  private readonly tmp = new Float64Array(9);

  constructor(
    private readonly fit: VolumeFitInput,
    private readonly rest: Pose,
    private readonly restSkin: Float64Array,
  ) {
    this.pose = createPose(fit.skeleton, fit.units);
    this.dq = new Float32Array(DQ_STRIDE * fit.skeleton.boneCount);
  }

  /** Least-squares coefficients of joint c's model (TERMS, zero for the axes it cannot turn about). */
  fitJoint(c: number, inside: Uint8Array, side: Float64Array): Float64Array {
    const { skeleton } = this.fit;
    const channels = skeleton.dofs[c].map((d, k) => ({ axis: AXIS[d] ?? -1, limit: skeleton.limits[c][k] }));
    const rotations = channels.filter((ch) => ch.axis >= 0);
    const axes = new Set(rotations.map((ch) => ch.axis));
    const used = TERM_AXES.map((t, k) => (t.every((a) => axes.has(a)) ? k : -1)).filter((k) => k >= 0);
    const band = new Band(this.fit, inside, side, this.restSkin);
    const count = SAMPLES[rotations.length];
    const rows = new Float64Array(count * used.length);
    const values = new Float64Array(count);
    const angles = new Float64Array(rotations.length);
    for (let s = 0; s < count; s++) {
      rotations.forEach((ch, k) => {
        const [lo, hi] = channelRange(ch.limit);
        const u = rotations.length === 1 ? s / (count - 1) : radicalInverse(s + 1, PRIMES[k]);
        angles[k] = lo + u * (hi - lo);
      });
      values[s] = this.sample(c, rotations, angles, band);
      used.forEach((t, k) => (rows[s * used.length + k] = terms[t]));
    }
    const solved = leastSquares(rows, values, count, used.length);
    const out = new Float64Array(TERMS);
    used.forEach((t, k) => (out[t] = solved[k]));
    return out;
  }

  /** Volume change with joint c turned by the channel angles (others at rest); leaves the terms of M in `terms`. */
  private sample(c: number, rotations: { axis: number }[], angles: Float64Array, band: Band): number {
    const { skeleton } = this.fit;
    const { m, r, tmp, pose, rest } = this;
    setIdentity(m, 0);
    rotations.forEach((ch, k) => rotateLeft(m, 0, ch.axis, angles[k]));
    rotationTerms(m);
    // R = C M C^T, about c's rest start s: x -> R (x - s) + s.
    mul3(skeleton.axes, 9 * c, m, 0, tmp, 0);
    for (let i = 0; i < 3; i++)
      for (let k = 0; k < 3; k++)
        r[3 * i + k] =
          tmp[3 * i] * skeleton.axes[9 * c + 3 * k] +
          tmp[3 * i + 1] * skeleton.axes[9 * c + 3 * k + 1] +
          tmp[3 * i + 2] * skeleton.axes[9 * c + 3 * k + 2];
    pose.world.set(rest.world);
    const sx = rest.starts[3 * c],
      sy = rest.starts[3 * c + 1],
      sz = rest.starts[3 * c + 2];
    for (let b = 0; b < skeleton.boneCount; b++) {
      if (!band.inside[b]) continue;
      const o = 16 * b;
      for (let i = 0; i < 3; i++) for (let k = 0; k < 3; k++) pose.world[o + 4 * k + i] = r[3 * i + k];
      const dx = rest.starts[3 * b] - sx,
        dy = rest.starts[3 * b + 1] - sy,
        dz = rest.starts[3 * b + 2] - sz;
      pose.world[o + 12] = sx + r[0] * dx + r[1] * dy + r[2] * dz;
      pose.world[o + 13] = sy + r[3] * dx + r[4] * dy + r[5] * dz;
      pose.world[o + 14] = sz + r[6] * dx + r[7] * dy + r[8] * dz;
    }
    poseDualQuats(pose, this.fit.bindRotations, this.fit.bindOffsets, skeleton.boneCount, this.dq);
    return band.volumeChange(
      this.dq,
      r,
      sx - (r[0] * sx + r[1] * sy + r[2] * sz),
      sy - (r[3] * sx + r[4] * sy + r[5] * sz),
      sz - (r[6] * sx + r[7] * sy + r[8] * sz),
    );
  }
}

const PRIMES = [2, 3, 5];

/** Van der Corput radical inverse of i in base b (the Halton sequence's coordinates). */
function radicalInverse(i: number, b: number): number {
  let f = 1,
    x = 0;
  for (let k = i; k > 0; k = Math.floor(k / b)) {
    f /= b;
    x += f * (k % b);
  }
  return x;
}

function channelRange(limit: [number, number] | undefined): [number, number] {
  const clamp = (a: number) => Math.min(Math.PI, Math.max(-Math.PI, a));
  if (!limit || !(limit[0] < limit[1])) return [-DEFAULT_LIMIT, DEFAULT_LIMIT];
  return [clamp(limit[0]), clamp(limit[1])];
}

/**
 * The blended band round one joint: the triangles not moved rigidly by one side (skinned exactly per
 * sample), and the rigidly turning side's cross-product sum S (its change is the closed form above).
 */
class Band {
  private readonly triangles: Int32Array;
  private readonly restDet: number;
  private readonly sum = new Float64Array(3);
  /** Region vertices: their kind (0 still, 1 turning rigidly, 2 blended) and rest position. */
  private readonly kind: Uint8Array;
  private readonly restPos: Float64Array;
  private readonly posed: Float64Array;
  /** Blended vertices: their region index and what skinPoints needs. */
  private readonly blended: Int32Array;
  private readonly blendBind: Float32Array;
  private readonly blendBones: Uint8Array;
  private readonly blendWeights: Float32Array;
  private readonly blendOut: Float64Array;

  constructor(
    fit: VolumeFitInput,
    readonly inside: Uint8Array,
    side: Float64Array,
    restSkin: Float64Array,
  ) {
    const N = fit.vertexCount;
    const kindOf = new Uint8Array(N);
    for (let v = 0; v < N; v++) kindOf[v] = side[v] === 0 ? 0 : side[v] === 1 ? 1 : 2;
    const local = new Int32Array(N).fill(-1);
    const t = fit.triangles;
    const tris = new Int32Array(t.length);
    const verts = new Int32Array(N);
    let nt = 0,
      nv = 0,
      nb = 0;
    for (let i = 0; i < t.length; i += 3) {
      const ka = kindOf[t[i]],
        kb = kindOf[t[i + 1]],
        kc = kindOf[t[i + 2]];
      if (ka === kb && kb === kc && ka !== 2) {
        if (ka === 1) crossSum(restSkin, t[i], t[i + 1], t[i + 2], this.sum);
        continue;
      }
      for (let k = 0; k < 3; k++) {
        const v = t[i + k];
        if (local[v] < 0) {
          local[v] = nv;
          verts[nv++] = v;
          if (kindOf[v] === 2) nb++;
        }
        tris[nt++] = local[v];
      }
    }
    this.triangles = tris.slice(0, nt);
    this.kind = new Uint8Array(nv);
    this.restPos = new Float64Array(3 * nv);
    this.posed = new Float64Array(3 * nv);
    const K = SKIN_INFLUENCES;
    this.blended = new Int32Array(nb);
    this.blendBind = new Float32Array(3 * nb);
    this.blendBones = new Uint8Array(K * nb);
    this.blendWeights = new Float32Array(K * nb);
    this.blendOut = new Float64Array(3 * nb);
    for (let i = 0, b = 0; i < nv; i++) {
      const v = verts[i];
      this.kind[i] = kindOf[v];
      this.restPos.set(restSkin.subarray(3 * v, 3 * v + 3), 3 * i);
      if (kindOf[v] !== 2) continue;
      this.blended[b] = i;
      this.blendBind.set(fit.bind.subarray(3 * v, 3 * v + 3), 3 * b);
      this.blendBones.set(fit.bones.subarray(K * v, K * v + K), K * b);
      this.blendWeights.set(fit.weights.subarray(K * v, K * v + K), K * b);
      b++;
    }
    this.restDet = 6 * closedMeshVolume(this.restPos, this.triangles);
  }

  /** Volume change with the bones' motions dq, the turning side moving by x -> R x + t. */
  volumeChange(dq: Float32Array, r: Float64Array, tx: number, ty: number, tz: number): number {
    const { kind, restPos: p, posed, blended, blendOut } = this;
    skinPoints(this.blendBind, this.blendBones, this.blendWeights, dq, blended.length, blendOut);
    for (let i = 0; i < kind.length; i++) {
      const o = 3 * i;
      if (kind[i] === 1) {
        posed[o] = r[0] * p[o] + r[1] * p[o + 1] + r[2] * p[o + 2] + tx;
        posed[o + 1] = r[3] * p[o] + r[4] * p[o + 1] + r[5] * p[o + 2] + ty;
        posed[o + 2] = r[6] * p[o] + r[7] * p[o + 1] + r[8] * p[o + 2] + tz;
      } else {
        posed[o] = p[o];
        posed[o + 1] = p[o + 1];
        posed[o + 2] = p[o + 2];
      }
    }
    for (let k = 0; k < blended.length; k++) {
      const o = 3 * blended[k];
      posed[o] = blendOut[3 * k];
      posed[o + 1] = blendOut[3 * k + 1];
      posed[o + 2] = blendOut[3 * k + 2];
    }
    const det = 6 * closedMeshVolume(posed, this.triangles);
    const s = this.sum;
    const rigid =
      tx * (r[0] * s[0] + r[1] * s[1] + r[2] * s[2]) +
      ty * (r[3] * s[0] + r[4] * s[1] + r[5] * s[2]) +
      tz * (r[6] * s[0] + r[7] * s[1] + r[8] * s[2]);
    return (det - this.restDet + rigid) / 6;
  }
}

/** out += a x b + b x c + c x a for three points of p. */
function crossSum(p: ArrayLike<number>, a: number, b: number, c: number, out: Float64Array): void {
  const pts = [a, b, c];
  for (let k = 0; k < 3; k++) {
    const u = 3 * pts[k],
      w = 3 * pts[(k + 1) % 3];
    out[0] += p[u + 1] * p[w + 2] - p[u + 2] * p[w + 1];
    out[1] += p[u + 2] * p[w] - p[u] * p[w + 2];
    out[2] += p[u] * p[w + 1] - p[u + 1] * p[w];
  }
}

/** Least squares: x minimising |A x - y| (A: rows x cols, row-major), by the normal equations and Cholesky. */
function leastSquares(a: Float64Array, y: Float64Array, rows: number, cols: number): Float64Array {
  const m = new Float64Array(cols * cols);
  const b = new Float64Array(cols);
  for (let s = 0; s < rows; s++)
    for (let i = 0; i < cols; i++) {
      b[i] += a[s * cols + i] * y[s];
      for (let k = 0; k < cols; k++) m[i * cols + k] += a[s * cols + i] * a[s * cols + k];
    }
  // A whisper of ridge keeps a rank-deficient sample set solvable; it changes nothing measurable otherwise.
  let trace = 0;
  for (let i = 0; i < cols; i++) trace += m[i * cols + i];
  for (let i = 0; i < cols; i++) m[i * cols + i] += 1e-12 * trace + 1e-300;
  for (let i = 0; i < cols; i++) {
    for (let k = 0; k < i; k++) m[i * cols + i] -= m[i * cols + k] ** 2;
    m[i * cols + i] = Math.sqrt(m[i * cols + i]);
    for (let j = i + 1; j < cols; j++) {
      for (let k = 0; k < i; k++) m[j * cols + i] -= m[j * cols + k] * m[i * cols + k];
      m[j * cols + i] /= m[i * cols + i];
    }
  }
  for (let i = 0; i < cols; i++) {
    for (let k = 0; k < i; k++) b[i] -= m[i * cols + k] * b[k];
    b[i] /= m[i * cols + i];
  }
  for (let i = cols - 1; i >= 0; i--) {
    for (let k = i + 1; k < cols; k++) b[i] -= m[k * cols + i] * b[k];
    b[i] /= m[i * cols + i];
  }
  return b;
}
