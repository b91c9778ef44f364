// Test helper: which nodes of a bone field (src/muscles/bone-field.ts) have the wrong sign, judged
// independently of the field's own rule (rays' parity): by the generalized winding number of each
// mesh of the node's body (Jacobson, Kavan and Sorkine-Hornung 2013, "Robust inside-outside
// segmentation using generalized winding numbers": the sum over the triangles of the signed solid
// angles they subtend at the point, by Van Oosterom and Strackee's formula, over 4 pi; 1 inside a
// closed outward-wound surface, 0 outside it, and still near those where the surface has holes).
// Only nodes more than a cell from every triangle are judged (nearer, a hole's edge or a crack may
// make either sign right). The field's distance tells those apart: it is exact at the nodes within a
// cell of a triangle's box, which holds every node within a cell of a triangle, and an upper bound
// elsewhere.
import { closestOnMesh } from '../../scripts/anatomy/mesh-ops.ts';
import type { AnatomyAsset } from '../../src/anatomy/asset.ts';
import type { BodyModel } from '../../src/anatomy/body-model.ts';
import type { BonesHeader } from '../../src/anatomy/types.ts';
import { type BoneField, DIMS, DIMS_STRIDE, NODE_STRIDE } from '../../src/muscles/bone-field.ts';

type Point = [number, number, number];

/** The generalized winding number of a triangle mesh at p. */
export function windingNumber(positions: ArrayLike<number>, indices: ArrayLike<number>, p: Point): number {
  let sum = 0;
  const [x, y, z] = p;
  for (let t = 0; t < indices.length; t += 3) {
    const a = 3 * indices[t];
    const b = 3 * indices[t + 1];
    const c = 3 * indices[t + 2];
    const ax = positions[a] - x;
    const ay = positions[a + 1] - y;
    const az = positions[a + 2] - z;
    const bx = positions[b] - x;
    const by = positions[b + 1] - y;
    const bz = positions[b + 2] - z;
    const cx = positions[c] - x;
    const cy = positions[c + 1] - y;
    const cz = positions[c + 2] - z;
    const la = Math.sqrt(ax * ax + ay * ay + az * az);
    const lb = Math.sqrt(bx * bx + by * by + bz * bz);
    const lc = Math.sqrt(cx * cx + cy * cy + cz * cz);
    // tan(omega / 2) = a . (b x c) / (|a||b||c| + (a . b)|c| + (b . c)|a| + (c . a)|b|).
    const det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    const div = la * lb * lc + (ax * bx + ay * by + az * bz) * lc + (bx * cx + by * cy + bz * cz) * la;
    sum += 2 * Math.atan2(det, div + (cx * ax + cy * ay + cz * az) * lb);
  }
  return sum / (4 * Math.PI);
}

export interface SignErrors {
  /** The body's name. */
  body: string;
  /** Nodes marked inside (negative distance). */
  inside: number;
  /** Nodes judged: more than a cell from every triangle (outside ones within the meshes' box only). */
  judged: number;
  /** Of those, marked inside and outside every mesh by winding number. */
  falseInside: number;
  /** The farthest of those from the bone, metres. */
  farthest: number;
  /** Of those, marked outside and inside a mesh by winding number. */
  falseOutside: number;
}

/**
 * Per body with bones: its field's sign errors (see the header) at every `step`-th node along each
 * axis, the nodes marked outside judged in the bodies `outsideIn` keeps only, within its meshes' box
 * (beyond it no mesh wraps a node).
 */
export function signErrors(
  model: BodyModel,
  asset: AnatomyAsset<BonesHeader>,
  field: BoneField,
  step: number,
  outsideIn: (body: string) => boolean,
): SignErrors[] {
  const h = field.cell;
  return model.bodies.flatMap((b, body) => {
    const g = field.gridOf[body];
    if (g < 0) return [];
    const meshes = asset.header.meshes.flatMap((m, i) => (m.body === b.name ? [asset.geometry(i)] : []));
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (const { positions } of meshes)
      for (let v = 0; v < positions.length; v++) {
        lo[v % 3] = Math.min(lo[v % 3], positions[v]);
        hi[v % 3] = Math.max(hi[v % 3], positions[v]);
      }
    const inAny = (p: Point): boolean => meshes.some((m) => Math.abs(windingNumber(m.positions, m.indices, p)) >= 0.5);
    const row: SignErrors = { body: b.name, inside: 0, judged: 0, falseInside: 0, farthest: 0, falseOutside: 0 };
    const [nx, ny, nz, first] = [DIMS.nx, DIMS.ny, DIMS.nz, DIMS.first].map((k) => field.dims[g * DIMS_STRIDE + k]);
    for (let k = 0; k < nz; k += step)
      for (let j = 0; j < ny; j += step)
        for (let i = 0; i < nx; i += step) {
          const signed = field.nodes[(first + (k * ny + j) * nx + i) * NODE_STRIDE];
          const p: Point = [
            field.origins[3 * g] + i * h,
            field.origins[3 * g + 1] + j * h,
            field.origins[3 * g + 2] + k * h,
          ];
          if (signed < 0) row.inside++;
          if (Math.abs(signed) <= h) continue;
          if (signed > 0 && (!outsideIn(b.name) || p.some((x, c) => x < lo[c] || x > hi[c]))) continue;
          row.judged++;
          const wound = inAny(p);
          if (signed > 0 && wound) row.falseOutside++;
          if (signed > 0 || wound) continue;
          row.falseInside++;
          const exact = Math.min(
            ...meshes.map(
              (m) =>
                closestOnMesh(p, { positions: Float64Array.from(m.positions), triangles: Uint32Array.from(m.indices) })
                  .distance,
            ),
          );
          row.farthest = Math.max(row.farthest, exact);
        }
    return [row];
  });
}
