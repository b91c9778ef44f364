// 3x3 rotation and quaternion helpers over flat Float64Arrays (row-major 3x3 at an offset), so the
// per-frame FK loop allocates nothing. Column vectors, right-handed, angles in radians.

import type { AxisOrder } from '../formats/types.ts';

/** Axis index 0 = x, 1 = y, 2 = z. */
export type AxisIndex = 0 | 1 | 2;

/** Writes the identity at m[o..o+9). */
export function setIdentity(m: Float64Array, o: number): void {
  m[o] = 1;
  m[o + 1] = 0;
  m[o + 2] = 0;
  m[o + 3] = 0;
  m[o + 4] = 1;
  m[o + 5] = 0;
  m[o + 6] = 0;
  m[o + 7] = 0;
  m[o + 8] = 1;
}

/**
 * m <- R(axis, angle) * m, in place: applies a rotation about a fixed world axis after m. Only the two
 * rows the rotation mixes change, which is cheaper than a full product.
 */
export function rotateLeft(m: Float64Array, o: number, axis: number, angle: number): void {
  if (angle === 0) return;
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  // Rows (a, b) mixed by the rotation: x -> (y, z), y -> (z, x), z -> (x, y).
  const a = o + ((axis + 1) % 3) * 3;
  const b = o + ((axis + 2) % 3) * 3;
  for (let k = 0; k < 3; k++) {
    const ra = m[a + k];
    const rb = m[b + k];
    m[a + k] = c * ra - s * rb;
    m[b + k] = s * ra + c * rb;
  }
}

/** Axis indices of an order token in evaluation order: 'ZXY' -> [2, 0, 1]. */
export function orderAxes(order: AxisOrder): [AxisIndex, AxisIndex, AxisIndex] {
  return [order.charCodeAt(0) - 88, order.charCodeAt(1) - 88, order.charCodeAt(2) - 88] as [
    AxisIndex,
    AxisIndex,
    AxisIndex,
  ];
}

/**
 * Rotation from angles about fixed axes (ax, ay, az), evaluated in `order`: the first letter is applied
 * first, so 'XYZ' gives Rz(az) Ry(ay) Rx(ax) (the Acclaim `axis` convention).
 */
export function eulerToMatrix(order: AxisOrder, angles: readonly number[], out: Float64Array, o: number): void {
  setIdentity(out, o);
  for (const axis of orderAxes(order)) rotateLeft(out, o, axis, angles[axis]);
}

/** out[oo..] <- a[ao..] * b[bo..]. out must not alias a or b. */
export function mul3(a: Float64Array, ao: number, b: Float64Array, bo: number, out: Float64Array, oo: number): void {
  for (let r = 0; r < 3; r++) {
    const a0 = a[ao + r * 3],
      a1 = a[ao + r * 3 + 1],
      a2 = a[ao + r * 3 + 2];
    out[oo + r * 3] = a0 * b[bo] + a1 * b[bo + 3] + a2 * b[bo + 6];
    out[oo + r * 3 + 1] = a0 * b[bo + 1] + a1 * b[bo + 4] + a2 * b[bo + 7];
    out[oo + r * 3 + 2] = a0 * b[bo + 2] + a1 * b[bo + 5] + a2 * b[bo + 8];
  }
}

/** out[oo..] <- a[ao..] * b[bo..]^T (i.e. a * b^-1 for a rotation b). out must not alias a or b. */
export function mul3T(a: Float64Array, ao: number, b: Float64Array, bo: number, out: Float64Array, oo: number): void {
  for (let r = 0; r < 3; r++) {
    const a0 = a[ao + r * 3],
      a1 = a[ao + r * 3 + 1],
      a2 = a[ao + r * 3 + 2];
    out[oo + r * 3] = a0 * b[bo] + a1 * b[bo + 1] + a2 * b[bo + 2];
    out[oo + r * 3 + 1] = a0 * b[bo + 3] + a1 * b[bo + 4] + a2 * b[bo + 5];
    out[oo + r * 3 + 2] = a0 * b[bo + 6] + a1 * b[bo + 7] + a2 * b[bo + 8];
  }
}

/** Unit quaternion (x, y, z, w) of the rotation matrix m[mo..] into q[qo..] (Shepperd's method). */
export function matrixToQuat(m: Float64Array, mo: number, q: Float64Array, qo: number): void {
  const m00 = m[mo],
    m01 = m[mo + 1],
    m02 = m[mo + 2];
  const m10 = m[mo + 3],
    m11 = m[mo + 4],
    m12 = m[mo + 5];
  const m20 = m[mo + 6],
    m21 = m[mo + 7],
    m22 = m[mo + 8];
  const trace = m00 + m11 + m22;
  let x: number, y: number, z: number, w: number;
  if (trace > 0) {
    const s = 0.5 / Math.sqrt(trace + 1);
    w = 0.25 / s;
    x = (m21 - m12) * s;
    y = (m02 - m20) * s;
    z = (m10 - m01) * s;
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    w = (m21 - m12) / s;
    x = 0.25 * s;
    y = (m01 + m10) / s;
    z = (m02 + m20) / s;
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    w = (m02 - m20) / s;
    x = (m01 + m10) / s;
    y = 0.25 * s;
    z = (m12 + m21) / s;
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    w = (m10 - m01) / s;
    x = (m02 + m20) / s;
    y = (m12 + m21) / s;
    z = 0.25 * s;
  }
  const inv = 1 / Math.sqrt(x * x + y * y + z * z + w * w);
  q[qo] = x * inv;
  q[qo + 1] = y * inv;
  q[qo + 2] = z * inv;
  q[qo + 3] = w * inv;
}

/** Rotation matrix of the unit quaternion q[qo..] into m[mo..]. */
export function quatToMatrix(q: Float64Array, qo: number, m: Float64Array, mo: number): void {
  const x = q[qo],
    y = q[qo + 1],
    z = q[qo + 2],
    w = q[qo + 3];
  const x2 = x + x,
    y2 = y + y,
    z2 = z + z;
  const xx = x * x2,
    xy = x * y2,
    xz = x * z2,
    yy = y * y2,
    yz = y * z2,
    zz = z * z2;
  const wx = w * x2,
    wy = w * y2,
    wz = w * z2;
  m[mo] = 1 - (yy + zz);
  m[mo + 1] = xy - wz;
  m[mo + 2] = xz + wy;
  m[mo + 3] = xy + wz;
  m[mo + 4] = 1 - (xx + zz);
  m[mo + 5] = yz - wx;
  m[mo + 6] = xz - wy;
  m[mo + 7] = yz + wx;
  m[mo + 8] = 1 - (xx + yy);
}

/** Above this cosine of the angle between two quaternions slerp uses normalised lerp (sin(theta) ~ 0). */
export const SLERP_LERP_COS = 0.9999995;

/**
 * Spherical interpolation along the shortest arc between unit quaternions a and b (q and -q are the
 * same rotation, so b is flipped when the two lie in opposite hemispheres). t = 0 gives a, t = 1 gives b.
 */
export function slerp(
  a: Float64Array,
  ao: number,
  b: Float64Array,
  bo: number,
  t: number,
  out: Float64Array,
  oo: number,
): void {
  const ax = a[ao],
    ay = a[ao + 1],
    az = a[ao + 2],
    aw = a[ao + 3];
  let bx = b[bo],
    by = b[bo + 1],
    bz = b[bo + 2],
    bw = b[bo + 3];
  let cos = ax * bx + ay * by + az * bz + aw * bw;
  if (cos < 0) {
    cos = -cos;
    bx = -bx;
    by = -by;
    bz = -bz;
    bw = -bw;
  }
  let wa: number, wb: number;
  if (cos > SLERP_LERP_COS) {
    // Nearly parallel: sin(theta) ~ 0, so normalised lerp is the accurate form.
    wa = 1 - t;
    wb = t;
  } else {
    const theta = Math.acos(cos);
    const sin = Math.sin(theta);
    wa = Math.sin((1 - t) * theta) / sin;
    wb = Math.sin(t * theta) / sin;
  }
  let x = wa * ax + wb * bx,
    y = wa * ay + wb * by,
    z = wa * az + wb * bz,
    w = wa * aw + wb * bw;
  const inv = 1 / Math.sqrt(x * x + y * y + z * z + w * w);
  x *= inv;
  y *= inv;
  z *= inv;
  w *= inv;
  out[oo] = x;
  out[oo + 1] = y;
  out[oo + 2] = z;
  out[oo + 3] = w;
}
