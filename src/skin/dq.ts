// Dual-quaternion skinning (Kavan, Collins, Zara, O'Sullivan 2008, "Geometric skinning with
// approximate dual quaternion blending", ACM TOG 27(4)): each bone's rigid motion as a unit dual
// quaternion, blended per vertex with its weights and normalised. Unlike blending matrices (linear
// blend skinning) the blend stays rigid, so a bent elbow or knee keeps its volume instead of
// collapsing, and a twisted forearm does not pinch into a candy wrapper.
//
// Layout (one fact, one place): DQ_STRIDE floats per bone, [rx, ry, rz, rw, dx, dy, dz, dw]: the real
// part r is the rotation quaternion, the dual part d = 1/2 (t, 0) r for the translation t. The vertex
// shader in src/render/skin-layer.ts reads the same layout as two vec4 per bone.
//
// Allocation-free: everything writes into caller-owned typed arrays.

import { matrixToQuat } from '../kinematics/rotation.ts';
import type { Pose } from '../kinematics/types.ts';
import { SKIN_INFLUENCES } from './asset.ts';

export const DQ_STRIDE = 8;

const quat = new Float64Array(4);

/** Dual quaternion of the rigid motion x -> R x + t, R a row-major 3x3 at m[mo..], into out[o..]. */
export function rigidToDq(
  m: Float64Array,
  mo: number,
  tx: number,
  ty: number,
  tz: number,
  out: Float32Array | Float64Array,
  o: number,
): void {
  matrixToQuat(m, mo, quat, 0); // unit (x, y, z, w)
  const x = quat[0],
    y = quat[1],
    z = quat[2],
    w = quat[3];
  out[o] = x;
  out[o + 1] = y;
  out[o + 2] = z;
  out[o + 3] = w;
  // d = 1/2 (t, 0) * r
  out[o + 4] = 0.5 * (tx * w + ty * z - tz * y);
  out[o + 5] = 0.5 * (-tx * z + ty * w + tz * x);
  out[o + 6] = 0.5 * (tx * y - ty * x + tz * w);
  out[o + 7] = -0.5 * (tx * x + ty * y + tz * z);
}

const rot = new Float64Array(9);

/**
 * Per skeleton bone, the dual quaternion of its motion from bind space (src/skin/fit.ts) to the pose:
 * x -> (G B) x + start + G c, with G the bone's pose rotation (pose.world), B its bind rotation
 * (row-major 3x3, 9 per bone) and c its bind offset (3 per bone), all in the pose's units.
 */
export function poseDualQuats(
  pose: Pose,
  bindRotations: ArrayLike<number>,
  bindOffsets: ArrayLike<number>,
  boneCount: number,
  out: Float32Array | Float64Array,
): void {
  const w = pose.world;
  for (let b = 0; b < boneCount; b++) {
    const o = 16 * b;
    const q = 9 * b;
    // G is column-major in pose.world: element (r, c) at w[o + 4c + r].
    for (let r = 0; r < 3; r++) {
      const g0 = w[o + r],
        g1 = w[o + 4 + r],
        g2 = w[o + 8 + r];
      for (let c = 0; c < 3; c++)
        rot[3 * r + c] = g0 * bindRotations[q + c] + g1 * bindRotations[q + 3 + c] + g2 * bindRotations[q + 6 + c];
    }
    const cx = bindOffsets[3 * b],
      cy = bindOffsets[3 * b + 1],
      cz = bindOffsets[3 * b + 2];
    const tx = w[o + 12] + w[o] * cx + w[o + 4] * cy + w[o + 8] * cz;
    const ty = w[o + 13] + w[o + 1] * cx + w[o + 5] * cy + w[o + 9] * cz;
    const tz = w[o + 14] + w[o + 2] * cx + w[o + 6] * cy + w[o + 10] * cz;
    rigidToDq(rot, 0, tx, ty, tz, out, DQ_STRIDE * b);
  }
}

/**
 * Skins `count` points: out = the weighted dual-quaternion blend of their bones' motions applied to
 * rest. bones/weights: SKIN_INFLUENCES per point (weights summing to 1). Writes 3 per point.
 */
export function skinPoints(
  rest: ArrayLike<number>,
  bones: ArrayLike<number>,
  weights: ArrayLike<number>,
  dq: ArrayLike<number>,
  count: number,
  out: Float32Array | Float64Array,
): void {
  for (let v = 0; v < count; v++) {
    const k0 = SKIN_INFLUENCES * v;
    const b0 = DQ_STRIDE * bones[k0];
    const px = dq[b0],
      py = dq[b0 + 1],
      pz = dq[b0 + 2],
      pw = dq[b0 + 3];
    let rx = 0,
      ry = 0,
      rz = 0,
      rw = 0,
      dx = 0,
      dy = 0,
      dz = 0,
      dw = 0;
    for (let k = 0; k < SKIN_INFLUENCES; k++) {
      const wt = weights[k0 + k];
      if (wt === 0) continue;
      const b = DQ_STRIDE * bones[k0 + k];
      // q and -q are the same rotation: blend in the hemisphere of the strongest bone.
      const s = dq[b] * px + dq[b + 1] * py + dq[b + 2] * pz + dq[b + 3] * pw < 0 ? -wt : wt;
      rx += s * dq[b];
      ry += s * dq[b + 1];
      rz += s * dq[b + 2];
      rw += s * dq[b + 3];
      dx += s * dq[b + 4];
      dy += s * dq[b + 5];
      dz += s * dq[b + 6];
      dw += s * dq[b + 7];
    }
    const inv = 1 / Math.sqrt(rx * rx + ry * ry + rz * rz + rw * rw); // (Math.hypot is several times slower)
    rx *= inv;
    ry *= inv;
    rz *= inv;
    rw *= inv;
    dx *= inv;
    dy *= inv;
    dz *= inv;
    dw *= inv;
    const x = rest[3 * v],
      y = rest[3 * v + 1],
      z = rest[3 * v + 2];
    // Rotation: p + 2 r_v x (r_v x p + r_w p); translation: 2 (r_w d_v - d_w r_v + r_v x d_v).
    const cx = ry * z - rz * y + rw * x,
      cy = rz * x - rx * z + rw * y,
      cz = rx * y - ry * x + rw * z;
    const tx = 2 * (rw * dx - dw * rx + ry * dz - rz * dy);
    const ty = 2 * (rw * dy - dw * ry + rz * dx - rx * dz);
    const tz = 2 * (rw * dz - dw * rz + rx * dy - ry * dx);
    out[3 * v] = x + 2 * (ry * cz - rz * cy) + tx;
    out[3 * v + 1] = y + 2 * (rz * cx - rx * cz) + ty;
    out[3 * v + 2] = z + 2 * (rx * cy - ry * cx) + tz;
  }
}
