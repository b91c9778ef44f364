// Measures of closed triangle meshes, shared by every surface the body has: bones (scripts/anatomy),
// the skin (src/skin) and the muscle tubes' triangle check (tests/unit/muscle-shapes.test.ts).

/**
 * Volume enclosed by a closed, consistently wound triangle mesh: the divergence theorem as a sum of
 * signed tetrahedra from the origin, V = 1/6 sum over triangles (a, b, c) of a . (b x c). Positive
 * when the triangles face outwards (counter-clockwise seen from outside).
 */
export function closedMeshVolume(positions: ArrayLike<number>, index: ArrayLike<number>): number {
  let v = 0;
  for (let t = 0; t < index.length; t += 3) {
    const a = 3 * index[t],
      b = 3 * index[t + 1],
      c = 3 * index[t + 2];
    const ax = positions[a],
      ay = positions[a + 1],
      az = positions[a + 2];
    const bx = positions[b],
      by = positions[b + 1],
      bz = positions[b + 2];
    const cx = positions[c],
      cy = positions[c + 1],
      cz = positions[c + 2];
    v += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  }
  return v / 6;
}
