// The body model's own forward kinematics, with MuJoCo's semantics (mj_kinematics): joint values
// qpos -> every body's frame in the model's world (metres, Z up). Pure and allocation-free per call.
//
// Per body, in tree order (parents first):
//   x = x_parent + R(q_parent) pos,  q = q_parent * quat                  (the body's placement)
//   then each of its joints in order, with d = qpos - ref:
//   hinge: anchor a = x + R(q) p_j;  q = q * rot(axis, d);  x = a - R(q) p_j   (turn about the anchor)
//   slide: x = x + R(q) axis * d
// Couplings (MuJoCo joint equalities): q1 - ref1 = c0 + c1 d2 + c2 d2^2 + c3 d2^3 + c4 d2^4 with
// d2 = q2 - ref2 (or q1 - ref1 = c0 when there is no joint2). MuJoCo enforces them as constraints;
// here `applyCouplings` evaluates them exactly, in the listed order.
//
// Output: 16 floats per body, column-major 4x4 (three.js order), body-local metres -> model world.

import type { BodyModel } from './body-model.ts';

export interface ModelFk {
  model: BodyModel;
  /** Per body: index of its first joint and how many it has (a body's joints are contiguous). */
  jointStart: Int32Array;
  jointCount: Int32Array;
  /** Per body, world placement while solving: x, y, z and quaternion w, x, y, z. */
  pos: Float64Array;
  quat: Float64Array;
}

export function createModelFk(model: BodyModel): ModelFk {
  const n = model.bodies.length;
  const jointStart = new Int32Array(n).fill(-1);
  const jointCount = new Int32Array(n);
  model.joints.forEach((j, i) => {
    if (jointCount[j.body] > 0 && jointStart[j.body] + jointCount[j.body] !== i) {
      throw new Error(`model FK: the joints of body '${model.bodies[j.body].name}' are not listed together`);
    }
    if (jointCount[j.body] === 0) jointStart[j.body] = i;
    jointCount[j.body]++;
  });
  return { model, jointStart, jointCount, pos: new Float64Array(3 * n), quat: new Float64Array(4 * n) };
}

/** The rest pose qpos0 (every joint at its `ref`). */
export function restQpos(model: BodyModel): Float64Array {
  return Float64Array.from(model.joints, (j) => j.ref);
}

/** Sets every coupled joint from its driver (see the file comment), in place. */
export function applyCouplings(model: BodyModel, qpos: Float64Array): void {
  const J = model.joints;
  const C = model.couplings;
  for (let i = 0; i < C.length; i++) {
    const c = C[i];
    const p = c.polycoef;
    let v = p[0];
    if (c.joint2 >= 0) {
      const d = qpos[c.joint2] - J[c.joint2].ref;
      v += d * (p[1] + d * (p[2] + d * (p[3] + d * p[4])));
    }
    qpos[c.joint1] = J[c.joint1].ref + v;
  }
}

/** Every body's world matrix for `qpos` into out (16 per body, column-major). */
export function modelForwardKinematics(fk: ModelFk, qpos: Float64Array, out: Float64Array | Float32Array): void {
  const { model, pos: X, quat: Q } = fk;
  const bodies = model.bodies;
  for (let b = 0; b < bodies.length; b++) {
    // Placement: x = x_parent + R(q_parent) pos, q = q_parent * quat.
    const body = bodies[b];
    const p = body.parent;
    // Indexed reads, not destructuring (which goes through an iterator and allocates).
    const bq = body.quat;
    const bp = body.pos;
    const bw = bq[0],
      bx = bq[1],
      by = bq[2],
      bz = bq[3];
    const px = bp[0],
      py = bp[1],
      pz = bp[2];
    const xo = 3 * b;
    const qo = 4 * b;
    if (p < 0) {
      X[xo] = px;
      X[xo + 1] = py;
      X[xo + 2] = pz;
      Q[qo] = bw;
      Q[qo + 1] = bx;
      Q[qo + 2] = by;
      Q[qo + 3] = bz;
    } else {
      // Written out (no helper taking doubles: V8 boxes doubles passed to calls it does not inline).
      const pw = Q[4 * p],
        qx = Q[4 * p + 1],
        qy = Q[4 * p + 2],
        qz = Q[4 * p + 3];
      const cx = qy * pz - qz * py,
        cy = qz * px - qx * pz,
        cz = qx * py - qy * px;
      X[xo] = X[3 * p] + px + 2 * (pw * cx + qy * cz - qz * cy);
      X[xo + 1] = X[3 * p + 1] + py + 2 * (pw * cy + qz * cx - qx * cz);
      X[xo + 2] = X[3 * p + 2] + pz + 2 * (pw * cz + qx * cy - qy * cx);
      Q[qo] = pw * bw - qx * bx - qy * by - qz * bz;
      Q[qo + 1] = pw * bx + qx * bw + qy * bz - qz * by;
      Q[qo + 2] = pw * by - qx * bz + qy * bw + qz * bx;
      Q[qo + 3] = pw * bz + qx * by - qy * bx + qz * bw;
    }
    moveByJoints(fk, b, qpos);
    writeMatrix(Q, 4 * b, X, 3 * b, out, 16 * b);
  }
}

/**
 * Body b moved by each of its joints in order, with d = qpos - ref. Slide: x += R(q) axis d.
 * Hinge, a turn about its anchor: a = x + R(q) p_j; q = q * rot(axis, d); x = a - R(q) p_j.
 */
function moveByJoints(fk: ModelFk, b: number, qpos: Float64Array): void {
  const { pos: X, quat: Q } = fk;
  const J = fk.model.joints;
  const xo = 3 * b;
  const qo = 4 * b;
  const start = fk.jointStart[b];
  for (let k = 0; k < fk.jointCount[b]; k++) {
    const j = J[start + k];
    const d = qpos[start + k] - j.ref;
    const ja = j.axis;
    const ax = ja[0],
      ay = ja[1],
      az = ja[2];
    if (j.type === 'slide') {
      const w = Q[qo],
        x = Q[qo + 1],
        y = Q[qo + 2],
        z = Q[qo + 3];
      // Rotate inlined: no scratch needed for a sum.
      const vx = ax * d,
        vy = ay * d,
        vz = az * d;
      const cx = y * vz - z * vy,
        cy = z * vx - x * vz,
        cz = x * vy - y * vx;
      X[xo] += vx + 2 * (w * cx + y * cz - z * cy);
      X[xo + 1] += vy + 2 * (w * cy + z * cx - x * cz);
      X[xo + 2] += vz + 2 * (w * cz + x * cy - y * cx);
      continue;
    }
    const jp = j.pos;
    const jx = jp[0],
      jy = jp[1],
      jz = jp[2];
    const hasAnchor = jx !== 0 || jy !== 0 || jz !== 0;
    // anchor a = x + R(q) p_j
    let anx = X[xo],
      any = X[xo + 1],
      anz = X[xo + 2];
    if (hasAnchor) {
      const w = Q[qo],
        x = Q[qo + 1],
        y = Q[qo + 2],
        z = Q[qo + 3];
      const cx = y * jz - z * jy,
        cy = z * jx - x * jz,
        cz = x * jy - y * jx;
      anx += jx + 2 * (w * cx + y * cz - z * cy);
      any += jy + 2 * (w * cy + z * cx - x * cz);
      anz += jz + 2 * (w * cz + x * cy - y * cx);
    }
    const sn = Math.sin(0.5 * d);
    const hw = Math.cos(0.5 * d),
      hx = ax * sn,
      hy = ay * sn,
      hz = az * sn;
    const qw0 = Q[qo],
      qx0 = Q[qo + 1],
      qy0 = Q[qo + 2],
      qz0 = Q[qo + 3];
    Q[qo] = qw0 * hw - qx0 * hx - qy0 * hy - qz0 * hz;
    Q[qo + 1] = qw0 * hx + qx0 * hw + qy0 * hz - qz0 * hy;
    Q[qo + 2] = qw0 * hy - qx0 * hz + qy0 * hw + qz0 * hx;
    Q[qo + 3] = qw0 * hz + qx0 * hy - qy0 * hx + qz0 * hw;
    if (hasAnchor) {
      const w = Q[qo],
        x = Q[qo + 1],
        y = Q[qo + 2],
        z = Q[qo + 3];
      const cx = y * jz - z * jy,
        cy = z * jx - x * jz,
        cz = x * jy - y * jx;
      X[xo] = anx - (jx + 2 * (w * cx + y * cz - z * cy));
      X[xo + 1] = any - (jy + 2 * (w * cy + z * cx - x * cz));
      X[xo + 2] = anz - (jz + 2 * (w * cz + x * cy - y * cx));
    }
  }
}

/** Column-major 4x4 of the rigid transform (quaternion Q[qo], translation X[xo]) into out[o..o+15]. */
export function writeMatrix(
  Q: Float64Array,
  qo: number,
  X: Float64Array,
  xo: number,
  out: Float64Array | Float32Array,
  o: number,
): void {
  const w = Q[qo],
    x = Q[qo + 1],
    y = Q[qo + 2],
    z = Q[qo + 3];
  out[o] = 1 - 2 * (y * y + z * z);
  out[o + 1] = 2 * (x * y + z * w);
  out[o + 2] = 2 * (x * z - y * w);
  out[o + 3] = 0;
  out[o + 4] = 2 * (x * y - z * w);
  out[o + 5] = 1 - 2 * (x * x + z * z);
  out[o + 6] = 2 * (y * z + x * w);
  out[o + 7] = 0;
  out[o + 8] = 2 * (x * z + y * w);
  out[o + 9] = 2 * (y * z - x * w);
  out[o + 10] = 1 - 2 * (x * x + y * y);
  out[o + 11] = 0;
  out[o + 12] = X[xo]!;
  out[o + 13] = X[xo + 1]!;
  out[o + 14] = X[xo + 2]!;
  out[o + 15] = 1;
}

/** out[o..o+2] = M_b p for the body-local point (x, y, z), M the matrices FK (or a BodyPose) wrote. */
export function bodyPoint(
  matrices: ArrayLike<number>,
  b: number,
  x: number,
  y: number,
  z: number,
  out: Float64Array | Float32Array,
  o: number,
): void {
  const m = 16 * b;
  out[o] = matrices[m] * x + matrices[m + 4] * y + matrices[m + 8] * z + matrices[m + 12];
  out[o + 1] = matrices[m + 1] * x + matrices[m + 5] * y + matrices[m + 9] * z + matrices[m + 13];
  out[o + 2] = matrices[m + 2] * x + matrices[m + 6] * y + matrices[m + 10] * z + matrices[m + 14];
}
