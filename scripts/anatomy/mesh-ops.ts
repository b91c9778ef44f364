// Triangle-mesh operations the anatomy build needs: welding, smooth normals, connected pieces,
// mirroring and quadric-error decimation. Build time only (Node), double precision throughout.

import type { Vec3 } from '../../src/anatomy/types.ts';

export interface TriMesh {
  /** x y z per vertex, metres. */
  positions: Float64Array;
  /** Three vertex indices per triangle, counter-clockwise seen from outside. */
  triangles: Uint32Array;
}

/**
 * Merges vertices closer than `tolerance` (metres). Returns the welded mesh and, per input vertex, its
 * new index. Degenerate triangles (two corners on one welded vertex) are dropped.
 */
export function weld(mesh: TriMesh, tolerance = 1e-7): { mesh: TriMesh; remap: Uint32Array } {
  const n = mesh.positions.length / 3;
  const remap = new Uint32Array(n);
  const cell = tolerance > 0 ? tolerance * 4 : 1e-9;
  const grid = new Map<string, number[]>();
  const out: number[] = [];
  const p = mesh.positions;
  for (let i = 0; i < n; i++) {
    const x = p[3 * i];
    const y = p[3 * i + 1];
    const z = p[3 * i + 2];
    const gx = Math.floor(x / cell);
    const gy = Math.floor(y / cell);
    const gz = Math.floor(z / cell);
    let found = -1;
    for (let dx = -1; dx <= 1 && found < 0; dx++) {
      for (let dy = -1; dy <= 1 && found < 0; dy++) {
        for (let dz = -1; dz <= 1 && found < 0; dz++) {
          const bucket = grid.get(`${gx + dx},${gy + dy},${gz + dz}`);
          if (!bucket) continue;
          for (const j of bucket) {
            if (
              Math.abs(out[3 * j] - x) <= tolerance &&
              Math.abs(out[3 * j + 1] - y) <= tolerance &&
              Math.abs(out[3 * j + 2] - z) <= tolerance
            ) {
              found = j;
              break;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = out.length / 3;
      out.push(x, y, z);
      const key = `${gx},${gy},${gz}`;
      const bucket = grid.get(key);
      if (bucket) bucket.push(found);
      else grid.set(key, [found]);
    }
    remap[i] = found;
  }
  const tris: number[] = [];
  const t = mesh.triangles;
  for (let i = 0; i < t.length; i += 3) {
    const a = remap[t[i]];
    const b = remap[t[i + 1]];
    const c = remap[t[i + 2]];
    if (a !== b && b !== c && a !== c) tris.push(a, b, c);
  }
  return { mesh: { positions: Float64Array.from(out), triangles: Uint32Array.from(tris) }, remap };
}

/** Drops vertices no triangle uses and renumbers. */
export function compact(mesh: TriMesh): TriMesh {
  const n = mesh.positions.length / 3;
  const used = new Int32Array(n).fill(-1);
  const pos: number[] = [];
  const tris = new Uint32Array(mesh.triangles.length);
  for (let i = 0; i < mesh.triangles.length; i++) {
    const v = mesh.triangles[i];
    if (used[v] === -1) {
      used[v] = pos.length / 3;
      pos.push(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    }
    tris[i] = used[v]!;
  }
  return { positions: Float64Array.from(pos), triangles: tris };
}

/**
 * Angle-weighted vertex normals (each triangle adds its unit normal times its corner angle, which
 * does not depend on how a surface was cut into triangles). Vertices that share a position (seams in
 * the source files) get the same normal, so shading shows no cracks where the files split the surface.
 */
export function smoothNormals(mesh: TriMesh): Float64Array {
  const { mesh: welded, remap } = weld(mesh, 1e-9);
  const wn = new Float64Array(welded.positions.length);
  const p = welded.positions;
  const t = welded.triangles;
  const corner = (o: number, a: number, b: number): number => {
    const ux = p[a] - p[o];
    const uy = p[a + 1] - p[o + 1];
    const uz = p[a + 2] - p[o + 2];
    const vx = p[b] - p[o];
    const vy = p[b + 1] - p[o + 1];
    const vz = p[b + 2] - p[o + 2];
    const lu = Math.hypot(ux, uy, uz);
    const lv = Math.hypot(vx, vy, vz);
    if (lu === 0 || lv === 0) return 0;
    return Math.acos(Math.max(-1, Math.min(1, (ux * vx + uy * vy + uz * vz) / (lu * lv))));
  };
  for (let i = 0; i < t.length; i += 3) {
    const a = 3 * t[i];
    const b = 3 * t[i + 1];
    const c = 3 * t[i + 2];
    const ux = p[b] - p[a];
    const uy = p[b + 1] - p[a + 1];
    const uz = p[b + 2] - p[a + 2];
    const vx = p[c] - p[a];
    const vy = p[c + 1] - p[a + 1];
    const vz = p[c + 2] - p[a + 2];
    let nx = uy * vz - uz * vy;
    let ny = uz * vx - ux * vz;
    let nz = ux * vy - uy * vx;
    const len = Math.hypot(nx, ny, nz);
    if (len === 0) continue;
    nx /= len;
    ny /= len;
    nz /= len;
    const angles = [corner(a, b, c), corner(b, c, a), corner(c, a, b)];
    [a, b, c].forEach((k, j) => {
      wn[k] += angles[j] * nx;
      wn[k + 1] += angles[j] * ny;
      wn[k + 2] += angles[j] * nz;
    });
  }
  const n = mesh.positions.length / 3;
  const out = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) {
    const k = 3 * remap[i];
    const len = Math.hypot(wn[k], wn[k + 1], wn[k + 2]);
    if (len > 0) {
      out[3 * i] = wn[k] / len;
      out[3 * i + 1] = wn[k + 1] / len;
      out[3 * i + 2] = wn[k + 2] / len;
    } else {
      out[3 * i + 1] = 1; // isolated vertex: any unit vector keeps the shader finite
    }
  }
  return out;
}

/** Connected pieces (by shared vertices after welding), each as its own compact mesh. */
export function connectedPieces(mesh: TriMesh): TriMesh[] {
  const { mesh: m } = weld(mesh, 1e-9);
  const n = m.positions.length / 3;
  const parent = new Int32Array(n).map((_, i) => i);
  const find = (a: number): number => {
    while (parent[a] !== a) {
      parent[a] = parent[parent[a]]!;
      a = parent[a]!;
    }
    return a;
  };
  const t = m.triangles;
  for (let i = 0; i < t.length; i += 3) {
    const a = find(t[i]);
    const b = find(t[i + 1]);
    const c = find(t[i + 2]);
    parent[b] = a;
    parent[find(c)] = a;
  }
  const groups = new Map<number, number[]>();
  for (let i = 0; i < t.length; i += 3) {
    const r = find(t[i]);
    let g = groups.get(r);
    if (!g) groups.set(r, (g = []));
    g.push(t[i], t[i + 1], t[i + 2]);
  }
  return [...groups.values()].map((tris) => compact({ positions: m.positions, triangles: Uint32Array.from(tris) }));
}

/** Mirror image through the sagittal plane z = 0 (z -> -z), winding flipped so faces stay outward. */
export function mirrorZ(mesh: TriMesh): TriMesh {
  const p = Float64Array.from(mesh.positions);
  for (let i = 2; i < p.length; i += 3) p[i] = -p[i];
  const t = Uint32Array.from(mesh.triangles);
  for (let i = 0; i < t.length; i += 3) {
    const b = t[i + 1];
    t[i + 1] = t[i + 2]!;
    t[i + 2] = b;
  }
  return { positions: p, triangles: t };
}

export function centroid(positions: ArrayLike<number>): [number, number, number] {
  const n = positions.length / 3;
  let x = 0;
  let y = 0;
  let z = 0;
  for (let i = 0; i < positions.length; i += 3) {
    x += positions[i];
    y += positions[i + 1];
    z += positions[i + 2];
  }
  return [x / n, y / n, z / n];
}

// ---------------------------------------------------------------------------------------------
// Quadric error metric decimation (Garland & Heckbert 1997): repeatedly collapse the edge whose
// merged vertex moves the surface least, refusing collapses that fold a face over or pinch the
// surface into a non-manifold shape.

class MinHeap {
  private keys: number[] = [];
  private vals: number[] = [];
  get size(): number {
    return this.keys.length;
  }
  push(key: number, val: number): void {
    const k = this.keys;
    const v = this.vals;
    let i = k.length;
    k.push(key);
    v.push(val);
    while (i > 0) {
      const p = (i - 1) >> 1;
      if (k[p] <= key) break;
      k[i] = k[p]!;
      v[i] = v[p]!;
      i = p;
    }
    k[i] = key;
    v[i] = val;
  }
  pop(): number {
    const k = this.keys;
    const v = this.vals;
    const top = v[0];
    const lastK = k.pop()!;
    const lastV = v.pop()!;
    const n = k.length;
    if (n > 0) {
      let i = 0;
      for (;;) {
        const l = 2 * i + 1;
        if (l >= n) break;
        const r = l + 1;
        const c = r < n && k[r] < k[l] ? r : l;
        if (k[c] >= lastK) break;
        k[i] = k[c]!;
        v[i] = v[c]!;
        i = c;
      }
      k[i] = lastK;
      v[i] = lastV;
    }
    return top;
  }
}

function addPlane(q: Float64Array, o: number, a: number, b: number, c: number, d: number, w: number): void {
  q[o] += w * a * a;
  q[o + 1] += w * a * b;
  q[o + 2] += w * a * c;
  q[o + 3] += w * a * d;
  q[o + 4] += w * b * b;
  q[o + 5] += w * b * c;
  q[o + 6] += w * b * d;
  q[o + 7] += w * c * c;
  q[o + 8] += w * c * d;
  q[o + 9] += w * d * d;
}

function quadricError(q: ArrayLike<number>, x: number, y: number, z: number): number {
  return (
    q[0] * x * x +
    2 * q[1] * x * y +
    2 * q[2] * x * z +
    2 * q[3] * x +
    q[4] * y * y +
    2 * q[5] * y * z +
    2 * q[6] * y +
    q[7] * z * z +
    2 * q[8] * z +
    q[9]
  );
}

/**
 * Decimates to about `targetTriangles`. The result keeps the outline of thin parts (boundary edges
 * carry extra planes) and never flips a face normal by more than ~80 degrees.
 */
export function decimate(input: TriMesh, targetTriangles: number): TriMesh {
  const { mesh } = weld(input, 1e-9);
  const pos = Float64Array.from(mesh.positions);
  const nv = pos.length / 3;
  const tris = Int32Array.from(mesh.triangles);
  const nt = tris.length / 3;
  if (nt <= targetTriangles) return compact({ positions: pos, triangles: Uint32Array.from(tris) });

  const alive = new Uint8Array(nt).fill(1);
  const vAlive = new Uint8Array(nv).fill(1);
  const version = new Uint32Array(nv);
  const faces: Set<number>[] = Array.from({ length: nv }, () => new Set<number>());
  for (let f = 0; f < nt; f++) for (let k = 0; k < 3; k++) faces[tris[3 * f + k]].add(f);

  const Q = new Float64Array(10 * nv);
  const faceNormal = (f: number, out: number[]): number => {
    const a = 3 * tris[3 * f];
    const b = 3 * tris[3 * f + 1];
    const c = 3 * tris[3 * f + 2];
    const ux = pos[b] - pos[a];
    const uy = pos[b + 1] - pos[a + 1];
    const uz = pos[b + 2] - pos[a + 2];
    const vx = pos[c] - pos[a];
    const vy = pos[c + 1] - pos[a + 1];
    const vz = pos[c + 2] - pos[a + 2];
    out[0] = uy * vz - uz * vy;
    out[1] = uz * vx - ux * vz;
    out[2] = ux * vy - uy * vx;
    return Math.hypot(out[0], out[1], out[2]);
  };
  const nrm = [0, 0, 0];
  for (let f = 0; f < nt; f++) {
    const len = faceNormal(f, nrm);
    if (len === 0) continue;
    const a = nrm[0] / len;
    const b = nrm[1] / len;
    const c = nrm[2] / len;
    const v0 = 3 * tris[3 * f];
    const d = -(a * pos[v0] + b * pos[v0 + 1] + c * pos[v0 + 2]);
    const area = len / 2;
    for (let k = 0; k < 3; k++) addPlane(Q, 10 * tris[3 * f + k], a, b, c, d, area);
  }
  // Boundary edges: a plane through the edge, perpendicular to its face, weighted heavily.
  const edgeFaces = new Map<string, number[]>();
  const ekey = (a: number, b: number) => (a < b ? `${a},${b}` : `${b},${a}`);
  for (let f = 0; f < nt; f++) {
    for (let k = 0; k < 3; k++) {
      const key = ekey(tris[3 * f + k], tris[3 * f + ((k + 1) % 3)]);
      const list = edgeFaces.get(key);
      if (list) list.push(f);
      else edgeFaces.set(key, [f]);
    }
  }
  for (const [key, fl] of edgeFaces) {
    if (fl.length !== 1) continue;
    const [a, b] = key.split(',').map(Number) as [number, number];
    const len = faceNormal(fl[0], nrm);
    if (len === 0) continue;
    const ex = pos[3 * b] - pos[3 * a];
    const ey = pos[3 * b + 1] - pos[3 * a + 1];
    const ez = pos[3 * b + 2] - pos[3 * a + 2];
    let px = ey * nrm[2] - ez * nrm[1];
    let py = ez * nrm[0] - ex * nrm[2];
    let pz = ex * nrm[1] - ey * nrm[0];
    const pl = Math.hypot(px, py, pz);
    if (pl === 0) continue;
    px /= pl;
    py /= pl;
    pz /= pl;
    const d = -(px * pos[3 * a] + py * pos[3 * a + 1] + pz * pos[3 * a + 2]);
    const w = 1000 * Math.hypot(ex, ey, ez) ** 2;
    addPlane(Q, 10 * a, px, py, pz, d, w);
    addPlane(Q, 10 * b, px, py, pz, d, w);
  }

  // Edge candidates, keyed by the pair and the two vertices' versions at push time.
  const heap = new MinHeap();
  const cand: Array<{ a: number; b: number; va: number; vb: number; x: number; y: number; z: number }> = [];
  const qsum = new Float64Array(10);
  const pushEdge = (a: number, b: number) => {
    for (let k = 0; k < 10; k++) qsum[k] = Q[10 * a + k] + Q[10 * b + k];
    // Optimal point: solve the 3x3 system; fall back to the best of ends and midpoint.
    const A = [qsum[0], qsum[1], qsum[2], qsum[1], qsum[4], qsum[5], qsum[2], qsum[5], qsum[7]];
    const rhs = [-qsum[3], -qsum[6], -qsum[8]];
    const det =
      A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
    let best = { x: 0, y: 0, z: 0, e: Infinity };
    const scale = Math.abs(A[0]) + Math.abs(A[4]) + Math.abs(A[8]);
    if (Math.abs(det) > 1e-12 * scale * scale * scale && scale > 0) {
      const inv = 1 / det;
      const x =
        inv *
        (rhs[0] * (A[4] * A[8] - A[5] * A[7]) -
          A[1] * (rhs[1] * A[8] - A[5] * rhs[2]) +
          A[2] * (rhs[1] * A[7] - A[4] * rhs[2]));
      const y =
        inv *
        (A[0] * (rhs[1] * A[8] - A[5] * rhs[2]) -
          rhs[0] * (A[3] * A[8] - A[5] * A[6]) +
          A[2] * (A[3] * rhs[2] - rhs[1] * A[6]));
      const z =
        inv *
        (A[0] * (A[4] * rhs[2] - rhs[1] * A[7]) -
          A[1] * (A[3] * rhs[2] - rhs[1] * A[6]) +
          rhs[0] * (A[3] * A[7] - A[4] * A[6]));
      // Reject solutions far from the edge (near-singular systems): they make spikes.
      const mx = (pos[3 * a] + pos[3 * b]) / 2;
      const my = (pos[3 * a + 1] + pos[3 * b + 1]) / 2;
      const mz = (pos[3 * a + 2] + pos[3 * b + 2]) / 2;
      const elen = Math.hypot(
        pos[3 * a] - pos[3 * b],
        pos[3 * a + 1] - pos[3 * b + 1],
        pos[3 * a + 2] - pos[3 * b + 2],
      );
      if (Math.hypot(x - mx, y - my, z - mz) <= 2 * elen) best = { x, y, z, e: quadricError(qsum, x, y, z) };
    }
    for (const t of [0, 0.5, 1]) {
      const x = pos[3 * a] * (1 - t) + pos[3 * b] * t;
      const y = pos[3 * a + 1] * (1 - t) + pos[3 * b + 1] * t;
      const z = pos[3 * a + 2] * (1 - t) + pos[3 * b + 2] * t;
      const e = quadricError(qsum, x, y, z);
      if (e < best.e) best = { x, y, z, e };
    }
    cand.push({ a, b, va: version[a], vb: version[b], x: best.x, y: best.y, z: best.z });
    heap.push(Math.max(0, best.e), cand.length - 1);
  };
  for (const key of edgeFaces.keys()) {
    const [a, b] = key.split(',').map(Number) as [number, number];
    pushEdge(a, b);
  }

  const neighbours = (v: number): Set<number> => {
    const s = new Set<number>();
    for (const f of faces[v]) for (let k = 0; k < 3; k++) s.add(tris[3 * f + k]);
    s.delete(v);
    return s;
  };
  const before = [0, 0, 0];
  const after = [0, 0, 0];
  let liveFaces = nt;
  while (liveFaces > targetTriangles && heap.size > 0) {
    const c = cand[heap.pop()];
    const { a, b } = c;
    if (!vAlive[a] || !vAlive[b] || version[a] !== c.va || version[b] !== c.vb) continue;
    // Link condition: the edge's two end rings share exactly the vertices of its (one or two) faces.
    const na = neighbours(a);
    if (!na.has(b)) continue;
    const nb = neighbours(b);
    let shared = 0;
    for (const v of na) if (nb.has(v)) shared++;
    let edgeFaceCount = 0;
    for (const f of faces[a]) if (faces[b].has(f)) edgeFaceCount++;
    if (shared !== edgeFaceCount) continue;
    // Fold-over test on every face that survives and moves.
    let ok = true;
    for (const v of [a, b]) {
      for (const f of faces[v]) {
        if (faces[a].has(f) && faces[b].has(f)) continue;
        const l0 = faceNormal(f, before);
        const save = [pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]];
        pos[3 * v] = c.x;
        pos[3 * v + 1] = c.y;
        pos[3 * v + 2] = c.z;
        const l1 = faceNormal(f, after);
        pos[3 * v] = save[0]!;
        pos[3 * v + 1] = save[1]!;
        pos[3 * v + 2] = save[2]!;
        if (l1 === 0 || l0 === 0) {
          ok = false;
          break;
        }
        const cos = (before[0] * after[0] + before[1] * after[1] + before[2] * after[2]) / (l0 * l1);
        if (cos < 0.2) {
          ok = false;
          break;
        }
      }
      if (!ok) break;
    }
    if (!ok) continue;
    // Collapse b into a.
    for (const f of faces[b]) {
      if (faces[a].has(f)) {
        alive[f] = 0;
        liveFaces--;
        for (let k = 0; k < 3; k++) {
          const w = tris[3 * f + k];
          if (w !== a && w !== b) faces[w].delete(f);
        }
        faces[a].delete(f);
      } else {
        for (let k = 0; k < 3; k++) if (tris[3 * f + k] === b) tris[3 * f + k] = a;
        faces[a].add(f);
      }
    }
    faces[b].clear();
    vAlive[b] = 0;
    pos[3 * a] = c.x;
    pos[3 * a + 1] = c.y;
    pos[3 * a + 2] = c.z;
    for (let k = 0; k < 10; k++) Q[10 * a + k] += Q[10 * b + k];
    version[a]++;
    for (const w of neighbours(a)) pushEdge(a, w);
  }
  const out: number[] = [];
  for (let f = 0; f < nt; f++) if (alive[f]) out.push(tris[3 * f], tris[3 * f + 1], tris[3 * f + 2]);
  return compact({ positions: pos, triangles: Uint32Array.from(out) });
}

// Closest point on a mesh (brute force over its triangles; scalar arithmetic, no allocation per
// triangle). The closest point on a triangle: Ericson, Real-Time Collision Detection, 5.1.5.

/** Squared distance from p to triangle (a, b, c), the closest point written to out[0..2]. */
function closestOnTriangle(
  P: ArrayLike<number>,
  ia: number,
  ib: number,
  ic: number,
  px: number,
  py: number,
  pz: number,
  out: Float64Array,
): number {
  const ax = P[3 * ia],
    ay = P[3 * ia + 1],
    az = P[3 * ia + 2];
  const abx = P[3 * ib] - ax,
    aby = P[3 * ib + 1] - ay,
    abz = P[3 * ib + 2] - az;
  const acx = P[3 * ic] - ax,
    acy = P[3 * ic + 1] - ay,
    acz = P[3 * ic + 2] - az;
  const apx = px - ax,
    apy = py - ay,
    apz = pz - az;
  const d1 = abx * apx + aby * apy + abz * apz;
  const d2 = acx * apx + acy * apy + acz * apz;
  let u = 0; // closest = a + u ab + v ac
  let v = 0;
  const bpx = apx - abx,
    bpy = apy - aby,
    bpz = apz - abz;
  const d3 = abx * bpx + aby * bpy + abz * bpz;
  const d4 = acx * bpx + acy * bpy + acz * bpz;
  const cpx = apx - acx,
    cpy = apy - acy,
    cpz = apz - acz;
  const d5 = abx * cpx + aby * cpy + abz * cpz;
  const d6 = acx * cpx + acy * cpy + acz * cpz;
  const vc = d1 * d4 - d3 * d2;
  const vb = d5 * d2 - d1 * d6;
  const va = d3 * d6 - d5 * d4;
  if (d1 <= 0 && d2 <= 0) {
    // a
  } else if (d3 >= 0 && d4 <= d3) u = 1;
  else if (vc <= 0 && d1 >= 0 && d3 <= 0) u = d1 / (d1 - d3);
  else if (d6 >= 0 && d5 <= d6) v = 1;
  else if (vb <= 0 && d2 >= 0 && d6 <= 0) v = d2 / (d2 - d6);
  else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const w = (d4 - d3) / (d4 - d3 + (d5 - d6));
    u = 1 - w;
    v = w;
  } else {
    const den = 1 / (va + vb + vc);
    u = vb * den;
    v = vc * den;
  }
  out[0] = ax + u * abx + v * acx;
  out[1] = ay + u * aby + v * acy;
  out[2] = az + u * abz + v * acz;
  const dx = out[0] - px,
    dy = out[1] - py,
    dz = out[2] - pz;
  return dx * dx + dy * dy + dz * dz;
}

export function closestOnMesh(p: Vec3, mesh: TriMesh): { point: Vec3; distance: number } {
  const q = new Float64Array(3);
  let best: Vec3 = p;
  let bd = Infinity;
  const P = mesh.positions;
  const t = mesh.triangles;
  for (let i = 0; i < t.length; i += 3) {
    const d = closestOnTriangle(P, t[i], t[i + 1], t[i + 2], p[0], p[1], p[2], q);
    if (d < bd) {
      bd = d;
      best = [q[0], q[1], q[2]];
    }
  }
  return { point: best, distance: Math.sqrt(bd) };
}
