// A push along the vertex normals, as the muscle bulge (src/skin/bulge.ts) and the volume correction
// (src/skin/volume.ts) both store it: per vertex `influences` slots and weights, one value per slot.

/** sum_k weights[i] values[slots[i]] over vertex v's `influences` entries (the bulge's and the volume correction's push). */
export function slotPush(
  push: { slots: ArrayLike<number>; weights: ArrayLike<number>; values: ArrayLike<number> },
  influences: number,
  v: number,
): number {
  const { slots, weights, values } = push;
  let sum = 0;
  for (let k = 0; k < influences; k++) {
    const i = influences * v + k;
    sum += weights[i] * values[slots[i]];
  }
  return sum;
}
