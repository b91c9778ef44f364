// Signed distance to the bones, per MyoSuite body, in the body's own frame: what lets a muscle's belly
// lie on its bones instead of through them (bone-contact.ts). Built once per body model from the
// shipped bone meshes (public/anatomy/myosuite-bones.bin, already in body frames: types.ts), then
// sampled per ring and frame. Plain typed arrays, so it goes to a worker by structured clone.
//
// The field of a body is a regular grid of nodes, BONE_FIELD_CELL apart, over the box of the body's
// meshes grown by BONE_FIELD_PAD cells and centred on the box's centre (so a left body's grid is the
// exact mirror of the right's: the left arm's meshes are the right's mirrored, z -> -z). Per node:
// - the distance to the surface: exact (closest point on each triangle, Ericson, Real-Time Collision
//   Detection 5.1.5) for the nodes within one cell of a triangle's box, and from there the shortest
//   path through the 26-neighbour node graph (edges h, h sqrt 2, h sqrt 3), iterated to its fixed
//   point (the same distances whatever the sweep order, so mirrored bodies stay mirror images);
// - its sign: negative inside any of the body's meshes (tibia and fibula overlap), inside one mesh
//   where most of the six rays from the node along -x, +x, -y, +y, -z, +z cross it an odd number of
//   times (the crossings counted per row of the grid, a running parity along it). 5 of the 101
//   shipped meshes are open (the ribcage between its ribs, the skull, cervical spine and scapulae:
//   scripts/anatomy/mesh-repair.ts) and some not consistently wound (the cervical spine: 96 open
//   edges, 35 used twice the same way), so neither one ray's parity nor the winding number will do:
//   a ray out through a hole flips the parity of its whole row, which along +x alone marked 90 nodes
//   up to 6.1 cm from any bone inside (72 in the torso; 136 while 19 meshes were open). The vote
//   marks none (against the generalized winding number, Jacobson et al. 2013, in
//   tests/unit/muscles-bone-field-sign.test.ts), and on a closed mesh it is the plain parity.
// - the gradient of the signed distance by central differences (one-sided at the grid's faces), the
//   surface's outward normal near it.
// Sampling interpolates all four trilinearly, so distance and normal are continuous in space. Outside
// the grid, the distance at the nearest grid point plus the way to it (a bound that is exact along
// the grid's faces' normals; the grid reaches BONE_FIELD_PAD cells beyond the bone).
//
// Cell size: BONE_FIELD_CELL = 1 cm against bellies 0.5 to 4.5 cm in radius. Trilinear interpolation
// of a distance field is exact for a plane and errs by about h^2 / (8 R) at a surface of radius R;
// measured at the meshes' own vertices: worst / mean |d| femur 3.7 / 1.2 mm, ulna 4.5 / 1.9 mm (thin
// crests). Build time on the 2-core test machine: 0.6 s at 1 cm (0.18 M nodes, 2.9 MB), 1.1 to 1.7 s
// at 5 mm (0.82 M nodes, 13 MB), which brought the share of belly vertices inside bones from 6.3 to
// 5.7 %, so 1 cm, built once per page.

import type { AnatomyAsset } from '../anatomy/asset.ts';
import type { BodyModel } from '../anatomy/body-model.ts';
import type { BonesHeader } from '../anatomy/types.ts';

/** Grid spacing of the bone field, metres. */
export const BONE_FIELD_CELL = 0.01;
/** Nodes the grid reaches beyond its bones' box on every side. */
export const BONE_FIELD_PAD = 2;

/** Per grid: its first node's position in BoneField.origins (3 floats), counts and first node in BoneField.dims (4 ints). */
export const DIMS = { nx: 0, ny: 1, nz: 2, first: 3 } as const;
export const DIMS_STRIDE = 4;
/** Floats per node in BoneField.nodes: signed distance, gradient x y z. */
export const NODE_STRIDE = 4;
const NODE_STRIDE_ = NODE_STRIDE;
const DIMS_STRIDE_ = DIMS_STRIDE;

export interface BoneField {
  /** Per body of the model: its grid's index, -1 for a body without bones. */
  gridOf: Int32Array;
  /** Per grid: x, y, z of its first node (body frame, metres). */
  origins: Float64Array;
  /** Per grid DIMS_STRIDE ints (see DIMS): node counts along x, y, z, its first node in `nodes`. */
  dims: Int32Array;
  /** NODE_STRIDE floats per node, x fastest, then y, then z. */
  nodes: Float32Array;
  /** Grid spacing, metres (BONE_FIELD_CELL). */
  cell: number;
}

/** One bone mesh in its body's frame (metres), wound outward (closed or not: the sign, above). */
export interface BoneMesh {
  body: number;
  positions: ArrayLike<number>;
  indices: ArrayLike<number>;
}

/** The field of every body that has bones among `meshes` (bodyCount: the model's bodies). */
export function buildBoneField(bodyCount: number, meshes: readonly BoneMesh[]): BoneField {
  const steps = boneFieldSteps(bodyCount, meshes);
  for (;;) {
    const step = steps.next();
    if (step.done) return step.value;
  }
}

/**
 * buildBoneField one body at a time: each next() builds one body's grid (tens of ms; the torso's,
 * the largest, about 0.16 s on the test machine), the last returns the field. Lets a page build it
 * between frames instead of in one long task (boneFieldOfAsync).
 */
export function* boneFieldSteps(bodyCount: number, meshes: readonly BoneMesh[]): Generator<void, BoneField, void> {
  const h = BONE_FIELD_CELL;
  const byBody = new Map<number, BoneMesh[]>();
  for (const { body, positions, indices } of meshes) {
    const list = byBody.get(body) ?? [];
    // One array type each, so the build's loops see one shape.
    list.push({ body, positions: Float64Array.from(positions), indices: Uint32Array.from(indices) });
    byBody.set(body, list);
  }
  const gridOf = new Int32Array(bodyCount).fill(-1);
  const origins = new Float64Array(byBody.size * 3);
  const dims = new Int32Array(byBody.size * DIMS_STRIDE);
  const parts: Float32Array[] = [];
  let offset = 0;
  let g = 0;
  for (const [body, list] of [...byBody].sort((a, b) => a[0] - b[0])) {
    if (g > 0) yield;
    const values = bodyGrid(list, h, origins, dims, g);
    dims[g * DIMS_STRIDE + DIMS.first] = offset;
    offset += values.length / NODE_STRIDE;
    parts.push(values);
    gridOf[body] = g++;
  }
  const nodes = new Float32Array(offset * NODE_STRIDE);
  let at = 0;
  for (const p of parts) {
    nodes.set(p, at);
    at += p.length;
  }
  return { gridOf, origins, dims, nodes, cell: h };
}

const built = new WeakMap<AnatomyAsset<BonesHeader>, WeakMap<BodyModel, BoneField>>();
const building = new WeakMap<AnatomyAsset<BonesHeader>, WeakMap<BodyModel, Promise<BoneField>>>();

/** The bone asset's meshes on the model's bodies (bodies the model lacks left out). */
function bodyMeshes(model: BodyModel, asset: AnatomyAsset<BonesHeader>): BoneMesh[] {
  const index = new Map(model.bodies.map((b, i) => [b.name, i]));
  const meshes: BoneMesh[] = [];
  asset.header.meshes.forEach((info, i) => {
    const body = index.get(info.body);
    if (body === undefined) return;
    const g = asset.geometry(i);
    meshes.push({ body, positions: g.positions, indices: g.indices });
  });
  return meshes;
}

/** The field of the bone asset's meshes on the model's bodies, built once per asset and model. */
export function boneFieldOf(model: BodyModel, asset: AnatomyAsset<BonesHeader>): BoneField {
  let byModel = built.get(asset);
  if (!byModel) built.set(asset, (byModel = new WeakMap()));
  let field = byModel.get(model);
  if (!field) byModel.set(model, (field = buildBoneField(model.bodies.length, bodyMeshes(model, asset))));
  return field;
}

/**
 * boneFieldOf without one long task: one body's grid per step, `pause()` awaited between steps (a
 * page passes a yield to its event loop, so the build never freezes it). Built once per asset and
 * model (with boneFieldOf); callers at the same time share the one build.
 */
export function boneFieldOfAsync(
  model: BodyModel,
  asset: AnatomyAsset<BonesHeader>,
  pause: () => Promise<void>,
): Promise<BoneField> {
  const done = built.get(asset)?.get(model);
  if (done) return Promise.resolve(done);
  let byModel = building.get(asset);
  if (!byModel) building.set(asset, (byModel = new WeakMap()));
  let field = byModel.get(model);
  if (!field) {
    field = (async () => {
      const steps = boneFieldSteps(model.bodies.length, bodyMeshes(model, asset));
      for (;;) {
        const step = steps.next();
        if (step.done) {
          if (!built.has(asset)) built.set(asset, new WeakMap());
          built.get(asset)?.set(model, step.value);
          return step.value;
        }
        await pause();
      }
    })();
    byModel.set(model, field);
  }
  return field;
}

/** One body's grid g: its placement into origins and dims, its nodes' values returned. */
function bodyGrid(
  meshes: readonly BoneMesh[],
  h: number,
  origins: Float64Array,
  dims: Int32Array,
  g: number,
): Float32Array {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const { positions } of meshes) {
    for (let i = 0; i < positions.length; i += 3) {
      for (let c = 0; c < 3; c++) {
        lo[c] = Math.min(lo[c], positions[i + c]);
        hi[c] = Math.max(hi[c], positions[i + c]);
      }
    }
  }
  const n = [0, 0, 0];
  for (let c = 0; c < 3; c++) {
    n[c] = Math.ceil((hi[c] - lo[c]) / h) + 1 + 2 * BONE_FIELD_PAD;
    origins[3 * g + c] = (lo[c] + hi[c]) / 2 - ((n[c] - 1) / 2) * h;
    dims[g * DIMS_STRIDE + c] = n[c];
  }
  const [x0, y0, z0] = origins.subarray(3 * g, 3 * g + 3);
  const grid: Lattice = { x0, y0, z0, nx: n[0], ny: n[1], nz: n[2], h };
  const dist = new Float64Array(n[0] * n[1] * n[2]).fill(Infinity);
  for (const mesh of meshes) nearDistances(mesh, grid, dist);
  graphDistances(grid, dist);
  const inside = new Uint8Array(dist.length);
  const crossings = new Uint8Array(dist.length);
  const votes = new Uint8Array(dist.length);
  for (const mesh of meshes) markInside(mesh, grid, crossings, votes, inside);
  for (let i = 0; i < dist.length; i++) if (inside[i]) dist[i] = -dist[i];
  return withGradients(grid, dist);
}

interface Lattice {
  x0: number;
  y0: number;
  z0: number;
  nx: number;
  ny: number;
  nz: number;
  h: number;
}

/** Inside takes more than half of the six rays' votes. */
const VOTES_TIE = 3;

const closest = new Float64Array(3);

/** Exact distances from the nodes within a cell of each triangle's box to the triangle. */
function nearDistances(mesh: BoneMesh, g: Lattice, dist: Float64Array): void {
  const { positions: p, indices } = mesh;
  for (let t = 0; t < indices.length; t += 3) {
    const a = 3 * indices[t];
    const b = 3 * indices[t + 1];
    const c = 3 * indices[t + 2];
    const i0 = Math.max(0, Math.floor((Math.min(p[a], p[b], p[c]) - g.x0) / g.h) - 1);
    const i1 = Math.min(g.nx - 1, Math.ceil((Math.max(p[a], p[b], p[c]) - g.x0) / g.h) + 1);
    const j0 = Math.max(0, Math.floor((Math.min(p[a + 1], p[b + 1], p[c + 1]) - g.y0) / g.h) - 1);
    const j1 = Math.min(g.ny - 1, Math.ceil((Math.max(p[a + 1], p[b + 1], p[c + 1]) - g.y0) / g.h) + 1);
    const k0 = Math.max(0, Math.floor((Math.min(p[a + 2], p[b + 2], p[c + 2]) - g.z0) / g.h) - 1);
    const k1 = Math.min(g.nz - 1, Math.ceil((Math.max(p[a + 2], p[b + 2], p[c + 2]) - g.z0) / g.h) + 1);
    for (let k = k0; k <= k1; k++) {
      for (let j = j0; j <= j1; j++) {
        for (let i = i0; i <= i1; i++) {
          const x = g.x0 + i * g.h;
          const y = g.y0 + j * g.h;
          const z = g.z0 + k * g.h;
          closestOnTriangle(p, a, b, c, x, y, z, closest);
          const dx = closest[0] - x;
          const dy = closest[1] - y;
          const dz = closest[2] - z;
          const d = Math.sqrt(dx * dx + dy * dy + dz * dz);
          const at = (k * g.ny + j) * g.nx + i;
          if (d < dist[at]) dist[at] = d;
        }
      }
    }
  }
}

/**
 * Closest point of triangle (a, b, c) (offsets into p) to point x into out: Ericson's region test
 * (Real-Time Collision Detection, 5.1.5), vertex and edge regions by barycentric signs.
 */
function closestOnTriangle(
  p: ArrayLike<number>,
  a: number,
  b: number,
  c: number,
  x: number,
  y: number,
  z: number,
  out: Float64Array,
): void {
  const abx = p[b] - p[a],
    aby = p[b + 1] - p[a + 1],
    abz = p[b + 2] - p[a + 2];
  const acx = p[c] - p[a],
    acy = p[c + 1] - p[a + 1],
    acz = p[c + 2] - p[a + 2];
  vertexDots(p, a, x, y, z, abx, aby, abz, acx, acy, acz, dots);
  const d1 = dots[0];
  const d2 = dots[1];
  if (d1 <= 0 && d2 <= 0) return point(out, p, a, 0, 0, 0, 0, 0, 0, 0, 0);
  vertexDots(p, b, x, y, z, abx, aby, abz, acx, acy, acz, dots);
  const d3 = dots[0];
  const d4 = dots[1];
  if (d3 >= 0 && d4 <= d3) return point(out, p, b, 0, 0, 0, 0, 0, 0, 0, 0);
  const vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return point(out, p, a, d1 / (d1 - d3), abx, aby, abz, 0, 0, 0, 0);
  vertexDots(p, c, x, y, z, abx, aby, abz, acx, acy, acz, dots);
  const d5 = dots[0];
  const d6 = dots[1];
  if (d6 >= 0 && d5 <= d6) return point(out, p, c, 0, 0, 0, 0, 0, 0, 0, 0);
  const vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return point(out, p, a, 0, 0, 0, 0, d2 / (d2 - d6), acx, acy, acz);
  const va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const f = (d4 - d3) / (d4 - d3 + (d5 - d6));
    return point(out, p, b, f, p[c] - p[b], p[c + 1] - p[b + 1], p[c + 2] - p[b + 2], 0, 0, 0, 0);
  }
  const denom = 1 / (va + vb + vc);
  return point(out, p, a, vb * denom, abx, aby, abz, vc * denom, acx, acy, acz);
}

const dots = new Float64Array(2);

/** ((x, y, z) - p[v]) . ab and . ac into out[0], out[1] (Ericson's d1 .. d6, one vertex's pair). */
function vertexDots(
  p: ArrayLike<number>,
  v: number,
  x: number,
  y: number,
  z: number,
  abx: number,
  aby: number,
  abz: number,
  acx: number,
  acy: number,
  acz: number,
  out: Float64Array,
): void {
  const px = x - p[v];
  const py = y - p[v + 1];
  const pz = z - p[v + 2];
  out[0] = abx * px + aby * py + abz * pz;
  out[1] = acx * px + acy * py + acz * pz;
}

/** out := p[o] + s e + t f. */
function point(
  out: Float64Array,
  p: ArrayLike<number>,
  o: number,
  s: number,
  ex: number,
  ey: number,
  ez: number,
  t: number,
  fx: number,
  fy: number,
  fz: number,
): void {
  out[0] = p[o] + s * ex + t * fx;
  out[1] = p[o + 1] + s * ey + t * fy;
  out[2] = p[o + 2] + s * ez + t * fz;
}

/** Shortest paths through the 26-neighbour graph from the exact nodes, sweeps until nothing changes. */
function graphDistances(g: Lattice, dist: Float64Array): void {
  const { nx, ny, nz, h } = g;
  const steps: number[] = [];
  for (let dk = -1; dk <= 1; dk++)
    for (let dj = -1; dj <= 1; dj++)
      for (let di = -1; di <= 1; di++) {
        if (di === 0 && dj === 0 && dk === 0) continue;
        steps.push(di, dj, dk, h * Math.sqrt(di * di + dj * dj + dk * dk));
      }
  let changed = true;
  for (let sweep = 0; changed; sweep++) {
    changed = false;
    const forward = sweep % 2 === 0;
    for (let kk = 0; kk < nz; kk++) {
      const k = forward ? kk : nz - 1 - kk;
      for (let jj = 0; jj < ny; jj++) {
        const j = forward ? jj : ny - 1 - jj;
        for (let ii = 0; ii < nx; ii++) {
          const i = forward ? ii : nx - 1 - ii;
          const at = (k * ny + j) * nx + i;
          let best = dist[at];
          for (let s = 0; s < steps.length; s += 4) {
            const a = i + steps[s];
            const b = j + steps[s + 1];
            const c = k + steps[s + 2];
            if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
            const d = dist[(c * ny + b) * nx + a] + steps[s + 3];
            if (d < best) best = d;
          }
          if (best < dist[at]) {
            dist[at] = best;
            changed = true;
          }
        }
      }
    }
  }
}

/**
 * The nodes inside one mesh marked in `inside`: those where most of the six rays along -x, +x, -y,
 * +y, -z, +z cross it an odd number of times. A ray's crossings are counted along the node's row,
 * those before the node for one direction, those from it on for the other (the row's total parity
 * against the one before: the two agree on a row that crosses the mesh an even number of times, and
 * on a row through a hole, odd, they disagree). Only the nodes of the mesh's box are looked at: one
 * outside it along an axis has no crossings on its rows along the other two, so at most one vote.
 */
function markInside(mesh: BoneMesh, g: Lattice, crossings: Uint8Array, votes: Uint8Array, inside: Uint8Array): void {
  const { nx, ny } = g;
  const [i0, i1, j0, j1, k0, k1] = meshBox(mesh, g);
  const first = [i0, j0, k0];
  const last = [i1, j1, k1];
  const stride = [1, nx, nx * ny];
  const row = (j: number, k: number): number => (k * ny + j) * nx;
  for (let k = k0; k <= k1; k++) for (let j = j0; j <= j1; j++) votes.fill(0, row(j, k) + i0, row(j, k) + i1 + 1);
  for (let u = 0; u < 3; u++) {
    for (let k = k0; k <= k1; k++) for (let j = j0; j <= j1; j++) crossings.fill(0, row(j, k) + i0, row(j, k) + i1 + 1);
    rowCrossings(mesh, g, u, crossings);
    const s = stride[u];
    // The parity of the crossings up to each node along its row, in memory order (the node one
    // step back along u comes first).
    for (let k = k0; k <= k1; k++)
      for (let j = j0; j <= j1; j++)
        for (let i = i0, at = row(j, k) + i0; i <= i1; i++, at++) {
          const c = u === 0 ? i : u === 1 ? j : k;
          crossings[at] = c > first[u] ? (crossings[at] & 1) ^ crossings[at - s] : crossings[at] & 1;
        }
    for (let k = k0; k <= k1; k++)
      for (let j = j0; j <= j1; j++)
        for (let i = i0, at = row(j, k) + i0; i <= i1; i++, at++) {
          const c = u === 0 ? i : u === 1 ? j : k;
          const before = crossings[at];
          votes[at] += before + (before ^ crossings[at + (last[u] - c) * s]);
        }
  }
  for (let k = k0; k <= k1; k++)
    for (let j = j0; j <= j1; j++)
      for (let at = row(j, k) + i0; at <= row(j, k) + i1; at++) if (votes[at] > VOTES_TIE) inside[at] = 1;
}

/** The nodes round a mesh (first and last along x, y, z), those its crossings are counted at. */
function meshBox(mesh: BoneMesh, g: Lattice): number[] {
  const p = mesh.positions;
  const o = [g.x0, g.y0, g.z0];
  const n = [g.nx, g.ny, g.nz];
  const box: number[] = [];
  for (let c = 0; c < 3; c++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let v = c; v < p.length; v += 3) {
      lo = Math.min(lo, p[v]);
      hi = Math.max(hi, p[v]);
    }
    box.push(Math.max(0, Math.floor((lo - o[c]) / g.h)), Math.min(n[c] - 1, Math.ceil((hi - o[c]) / g.h)));
  }
  return box;
}

/**
 * Every triangle's crossings of the grid's rows along axis u (0 x, 1 y, 2 z), counted at the first
 * node past each.
 */
function rowCrossings(mesh: BoneMesh, g: Lattice, u: number, crossings: Uint8Array): void {
  const { positions: p, indices } = mesh;
  const o = [g.x0, g.y0, g.z0];
  const n = [g.nx, g.ny, g.nz];
  const stride = [1, g.nx, g.nx * g.ny];
  const v = (u + 1) % 3;
  const w = (u + 2) % 3;
  for (let t = 0; t < indices.length; t += 3) {
    const a = 3 * indices[t];
    const b = 3 * indices[t + 1];
    const c = 3 * indices[t + 2];
    const av = p[a + v],
      aw = p[a + w],
      bv = p[b + v],
      bw = p[b + w],
      cv = p[c + v],
      cw = p[c + w];
    // Twice the signed area in (v, w): its sign is the outward normal's u.
    const area = (bv - av) * (cw - aw) - (bw - aw) * (cv - av);
    if (area === 0) continue;
    const j0 = Math.max(0, Math.ceil((Math.min(av, bv, cv) - o[v]) / g.h));
    const j1 = Math.min(n[v] - 1, Math.floor((Math.max(av, bv, cv) - o[v]) / g.h));
    const k0 = Math.max(0, Math.ceil((Math.min(aw, bw, cw) - o[w]) / g.h));
    const k1 = Math.min(n[w] - 1, Math.floor((Math.max(aw, bw, cw) - o[w]) / g.h));
    for (let k = k0; k <= k1; k++) {
      for (let j = j0; j <= j1; j++) {
        const y = o[v] + j * g.h;
        const z = o[w] + k * g.h;
        // Barycentric weights of (v, w) in the projected triangle; half-open edges so a row through
        // an edge shared by two triangles counts once.
        const wa = edge(bv, bw, cv, cw, y, z, area);
        const wb = edge(cv, cw, av, aw, y, z, area);
        const wc = edge(av, aw, bv, bw, y, z, area);
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const x = (wa * p[a + u] + wb * p[b + u] + wc * p[c + u]) / (wa + wb + wc);
        const i = Math.max(0, Math.ceil((x - o[u]) / g.h));
        if (i < n[u]) crossings[i * stride[u] + j * stride[v] + k * stride[w]]++;
      }
    }
  }
}

/** Edge function of (y, z) against edge (p -> q), oriented so the triangle's inside is >= 0; ties broken half-open. */
function edge(py: number, pz: number, qy: number, qz: number, y: number, z: number, area: number): number {
  const e = ((qy - py) * (z - pz) - (qz - pz) * (y - py)) * Math.sign(area);
  if (e !== 0) return e;
  // On the edge: keep it for one of the two triangles sharing it (top-left rule on the edge direction).
  const dy = (qy - py) * Math.sign(area);
  const dz = (qz - pz) * Math.sign(area);
  return dz > 0 || (dz === 0 && dy < 0) ? 0 : -1;
}

/** Signed distances with their central-difference gradients, NODE_STRIDE floats per node. */
function withGradients(g: Lattice, dist: Float64Array): Float32Array {
  const { nx, ny, nz, h } = g;
  const out = new Float32Array(dist.length * NODE_STRIDE);
  const at = (i: number, j: number, k: number): number => dist[(k * ny + j) * nx + i];
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const o = ((k * ny + j) * nx + i) * NODE_STRIDE;
        out[o] = at(i, j, k);
        const i0 = Math.max(0, i - 1),
          i1 = Math.min(nx - 1, i + 1);
        const j0 = Math.max(0, j - 1),
          j1 = Math.min(ny - 1, j + 1);
        const k0 = Math.max(0, k - 1),
          k1 = Math.min(nz - 1, k + 1);
        out[o + 1] = (at(i1, j, k) - at(i0, j, k)) / ((i1 - i0) * h);
        out[o + 2] = (at(i, j1, k) - at(i, j0, k)) / ((j1 - j0) * h);
        out[o + 3] = (at(i, j, k1) - at(i, j, k0)) / ((k1 - k0) * h);
      }
    }
  }
  return out;
}

/** Where sampleBoneField writes the cell of the clamped point (i, j, k) in its io, after the gradient. */
export const SAMPLE_CELL = 4;
/** Floats of one sample in the caller's io (sampleBoneField): point and reach in, distance, gradient and cell out. */
export const SAMPLE_FLOATS = SAMPLE_CELL + 3;

/**
 * The field of grid g at a body-frame point: io[at..at + 2] the point and io[at + 3] a reach in,
 * io[at] the signed distance (metres, negative inside) and io[at + 1..at + 3] its gradient (body
 * frame, not normalised) out, trilinear in the grid's nodes, and io[at + SAMPLE_CELL..+ 2] the cell
 * (node indices i, j, k of its low corner) the clamped point lies in. A point at least the reach
 * away gets no gradient (zero), and one more than the reach outside the grid only its distance to
 * the grid (a lower bound). Floats through the slots, not arguments: a float passed to a call V8
 * does not inline is boxed (shape.ts).
 */
export function sampleBoneField(field: BoneField, g: number, io: Float64Array, at: number): void {
  const x = io[at];
  const y = io[at + 1];
  const z = io[at + 2];
  const reach = io[at + 3];
  const origins = field.origins;
  const dims = field.dims;
  const o = 3 * g;
  const d = g * DIMS_STRIDE_;
  const h = field.cell;
  const nx = dims[d];
  const ny = dims[d + 1];
  const nz = dims[d + 2];
  // Clamp into the grid (the way out of it is added to the distance).
  const fx = Math.min(nx - 1, Math.max(0, (x - origins[o]) / h));
  const fy = Math.min(ny - 1, Math.max(0, (y - origins[o + 1]) / h));
  const fz = Math.min(nz - 1, Math.max(0, (z - origins[o + 2]) / h));
  const i = Math.min(nx - 2, fx | 0);
  const j = Math.min(ny - 2, fy | 0);
  const k = Math.min(nz - 2, fz | 0);
  io[at + SAMPLE_CELL] = i;
  io[at + SAMPLE_CELL + 1] = j;
  io[at + SAMPLE_CELL + 2] = k;
  const ex = x - (origins[o] + fx * h);
  const ey = y - (origins[o + 1] + fy * h);
  const ez = z - (origins[o + 2] + fz * h);
  const away = Math.sqrt(ex * ex + ey * ey + ez * ez);
  io[at + 1] = io[at + 2] = io[at + 3] = 0;
  if (away > reach) {
    io[at] = away;
    return;
  }
  const tx = fx - i;
  const ty = fy - j;
  const tz = fz - k;
  const nodes = field.nodes;
  const sx = NODE_STRIDE_;
  const sy = nx * NODE_STRIDE_;
  const sz = nx * ny * NODE_STRIDE_;
  const p = (dims[d + 3] + (k * ny + j) * nx + i) * NODE_STRIDE_;
  // The distance first, the gradient only where the distance is within the reach (no helper: a float
  // returned from a call V8 does not inline is boxed).
  const x00 = nodes[p] + (nodes[p + sx] - nodes[p]) * tx;
  const x10 = nodes[p + sy] + (nodes[p + sy + sx] - nodes[p + sy]) * tx;
  const x01 = nodes[p + sz] + (nodes[p + sz + sx] - nodes[p + sz]) * tx;
  const x11 = nodes[p + sz + sy] + (nodes[p + sz + sy + sx] - nodes[p + sz + sy]) * tx;
  const y0 = x00 + (x10 - x00) * ty;
  const y1 = x01 + (x11 - x01) * ty;
  const distance = y0 + (y1 - y0) * tz + away;
  io[at] = distance;
  // (The gradient's floats stay 0 from above.)
  if (distance >= reach) return;
  for (let c = 1; c < NODE_STRIDE_; c++) {
    const q = p + c;
    const g00 = nodes[q] + (nodes[q + sx] - nodes[q]) * tx;
    const g10 = nodes[q + sy] + (nodes[q + sy + sx] - nodes[q + sy]) * tx;
    const g01 = nodes[q + sz] + (nodes[q + sz + sx] - nodes[q + sz]) * tx;
    const g11 = nodes[q + sz + sy] + (nodes[q + sz + sy + sx] - nodes[q + sz + sy]) * tx;
    const g0 = g00 + (g10 - g00) * ty;
    const g1 = g01 + (g11 - g01) * ty;
    io[at + c] = g0 + (g1 - g0) * tz;
  }
}
