// Build step of `npm run build:anatomy`: closing bone meshes that the source leaves cracked, so that
// inside / outside is defined for them (the bone field's sign, src/muscles/bone-field.ts; the tests'
// inside counts). Some MyoSuite STL files (the radius: 55 open edges, 15 edges on three triangles,
// a signed volume of 0.55 cm^3 against the ulna's 40) are closed surfaces cut by slits: two chains
// of boundary vertices a fraction of a millimetre to 1.6 mm apart that should be one, an extra wall
// across the bone, a hole left where the wall was meant to be. closeMesh:
// 1. zips the cracks: boundary vertices (on an edge of one triangle) closer than `gap` to another
//    boundary vertex, not already joined by an edge, are merged, nearest pairs first (the
//    representative keeps its position, the lowest index); triangles that collapse are dropped, and
//    two triangles on the same three corners turned opposite ways (a zero-volume fin) both;
// 2. drops inner walls: a piece (triangles joined across edges of exactly two) bordered only by
//    edges of three or more triangles, whose removal leaves those edges on two triangles turned
//    opposite ways (so the surface round it is closed and consistently wound), smallest first;
// 2b. drops fins: triangles hanging off the surface, none of their edges shared with exactly one
//    other triangle (dropFins: the humerus, pelvis);
// 2c. turns triangles wound against their neighbours, each piece the way most of it was wound
//    (orientPieces: the humerus);
// 3. fills the holes left: each loop of boundary edges no wider than `hole` (its vertices' box
//    diagonal), fanned from its centroid (a new vertex), turned against its edges; rims that touch
//    at a vertex are cut there into loops (boundaryLoops: the ulna, tibia).
// The result is used only when it is closed (every edge used as often each way: on two triangles
// turned opposite ways, or on four where two sheets meet, isClosed) and encloses a positive volume;
// otherwise the mesh is kept as it was. 5 of the 101 shipped meshes stay open; after the steps
// (open / on three or more triangles / used twice the same way): the ribcage 268 / 2 / 0 (holes of
// 3 to 13 cm between the ribs), the skull 48 / 0 / 7 (holes of 3.2 and 3.7 cm, slits of two edges,
// pieces that cannot be wound one way), the cervical spine 26 / 6 / 0 and the scapula 4 / 8 / 0
// (slits, edges on three triangles that are neither fins nor walls). The bone field's sign copes with open meshes
// (src/muscles/bone-field.ts).
import { closedMeshVolume } from '../../src/anatomy/closed-mesh.ts';
import { compact, type TriMesh } from './mesh-ops.ts';

/** How a mesh's edges are used: open (one triangle), on three or more, twice the same way. */
export interface EdgeCounts {
  open: number;
  nonManifold: number;
  misturned: number;
}

const edgeKey = (u: number, v: number): string => (u < v ? `${u},${v}` : `${v},${u}`);

/** Per undirected edge, the triangles using it with +1 / -1 for its direction in each. */
function edgeUses(triangles: ArrayLike<number>): Map<string, { faces: number[]; turn: number }> {
  const uses = new Map<string, { faces: number[]; turn: number }>();
  for (let t = 0; t < triangles.length / 3; t++) {
    for (let k = 0; k < 3; k++) {
      const u = triangles[3 * t + k];
      const v = triangles[3 * t + ((k + 1) % 3)];
      const key = edgeKey(u, v);
      let e = uses.get(key);
      if (!e) uses.set(key, (e = { faces: [], turn: 0 }));
      e.faces.push(t);
      e.turn += u < v ? 1 : -1;
    }
  }
  return uses;
}

export function edgeCounts(triangles: ArrayLike<number>): EdgeCounts {
  const counts: EdgeCounts = { open: 0, nonManifold: 0, misturned: 0 };
  for (const { faces, turn } of edgeUses(triangles).values()) {
    if (faces.length === 1) counts.open++;
    else if (faces.length > 2) counts.nonManifold++;
    else if (turn !== 0) counts.misturned++;
  }
  return counts;
}

/**
 * Closed: every edge used as often one way as the other (an open edge, an edge on three triangles or
 * one used twice the same way is not). Two sheets of the surface may share an edge (on four
 * triangles, two each way: the mandible, pisiform, little finger's distal phalanx and toes pinch so
 * once their holes are filled); the surface still bounds a solid, its winding number whole
 * everywhere, so inside and outside are defined.
 */
export function isClosed(triangles: ArrayLike<number>): boolean {
  for (const { turn } of edgeUses(triangles).values()) if (turn !== 0) return false;
  return true;
}

/** Step 1: boundary vertices within `gap` merged, nearest first; collapsed triangles and fins dropped. */
export function zipCracks(mesh: TriMesh, gap: number): Uint32Array {
  const p = mesh.positions;
  const uses = edgeUses(mesh.triangles);
  const boundary = new Set<number>();
  for (const [key, { faces }] of uses) if (faces.length === 1) for (const v of key.split(',')) boundary.add(Number(v));
  const b = [...boundary].sort((x, y) => x - y);
  const pairs: Array<[number, number, number]> = [];
  for (let i = 0; i < b.length; i++) {
    for (let j = i + 1; j < b.length; j++) {
      const d = Math.hypot(
        p[3 * b[i]] - p[3 * b[j]],
        p[3 * b[i] + 1] - p[3 * b[j] + 1],
        p[3 * b[i] + 2] - p[3 * b[j] + 2],
      );
      if (d <= gap && !uses.has(edgeKey(b[i], b[j]))) pairs.push([d, b[i], b[j]]);
    }
  }
  pairs.sort((x, y) => x[0] - y[0] || x[1] - y[1] || x[2] - y[2]);
  const parent = Int32Array.from({ length: p.length / 3 }, (_, i) => i);
  const find = (a: number): number => {
    while (parent[a] !== a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const [, u, v] of pairs) {
    const ru = find(u);
    const rv = find(v);
    if (ru !== rv) parent[Math.max(ru, rv)] = Math.min(ru, rv);
  }
  const kept: number[][] = [];
  const t = mesh.triangles;
  for (let i = 0; i < t.length; i += 3) {
    const tri = [find(t[i]), find(t[i + 1]), find(t[i + 2])];
    if (tri[0] !== tri[1] && tri[1] !== tri[2] && tri[0] !== tri[2]) kept.push(tri);
  }
  const corners = (tri: number[]): string => [...tri].sort((x, y) => x - y).join(',');
  const byCorners = new Map<string, number>();
  for (const tri of kept) byCorners.set(corners(tri), (byCorners.get(corners(tri)) ?? 0) + 1);
  // An even number of triangles on the same corners cancels (fins); of an odd number one stays.
  const out: number[] = [];
  for (const tri of kept) {
    const key = corners(tri);
    const left = byCorners.get(key)!;
    if (left % 2 === 1) {
      out.push(...tri);
      byCorners.set(key, 0);
    }
  }
  return Uint32Array.from(out);
}

/** Step 2: inner walls dropped (see the header). */
export function dropWalls(triangles: Uint32Array): Uint32Array {
  const uses = edgeUses(triangles);
  const n = triangles.length / 3;
  const piece = new Int32Array(n).fill(-1);
  const pieces: number[][] = [];
  for (let s = 0; s < n; s++) {
    if (piece[s] >= 0) continue;
    const members = [s];
    piece[s] = pieces.length;
    for (let i = 0; i < members.length; i++) {
      const t = members[i];
      for (let k = 0; k < 3; k++) {
        const e = uses.get(edgeKey(triangles[3 * t + k], triangles[3 * t + ((k + 1) % 3)]))!;
        if (e.faces.length !== 2) continue;
        for (const o of e.faces) {
          if (piece[o] >= 0) continue;
          piece[o] = pieces.length;
          members.push(o);
        }
      }
    }
    pieces.push(members);
  }
  const dropped = new Uint8Array(n);
  // Smallest first: a wall is the piece that can go, not the bone round it.
  for (const members of [...pieces].sort((a, b) => a.length - b.length)) {
    const rim = new Set<string>();
    let walled = true;
    for (const t of members) {
      for (let k = 0; k < 3; k++) {
        const key = edgeKey(triangles[3 * t + k], triangles[3 * t + ((k + 1) % 3)]);
        const count = uses.get(key)!.faces.filter((f) => !dropped[f]).length;
        if (count === 1) walled = false;
        if (count > 2) rim.add(key);
      }
    }
    if (!walled || rim.size === 0) continue;
    const inPiece = new Set(members);
    const closes = [...rim].every((key) => {
      const rest = uses.get(key)!.faces.filter((f) => !inPiece.has(f) && !dropped[f]);
      if (rest.length !== 2) return false;
      const [u, v] = key.split(',').map(Number);
      const turn = rest.reduce((sum, f) => sum + directionIn(triangles, f, u, v), 0);
      return turn === 0;
    });
    if (closes) for (const t of members) dropped[t] = 1;
  }
  return Uint32Array.from([...triangles].filter((_, i) => !dropped[(i / 3) | 0]));
}

/** +1 when triangle f runs u -> v, -1 when v -> u. */
function directionIn(triangles: ArrayLike<number>, f: number, u: number, v: number): number {
  for (let k = 0; k < 3; k++) {
    const a = triangles[3 * f + k];
    const b = triangles[3 * f + ((k + 1) % 3)];
    if (a === u && b === v) return 1;
    if (a === v && b === u) return -1;
  }
  return 0;
}

/**
 * Step 2b: fins dropped: triangles none of whose edges joins them to exactly one other (each open or
 * on three or more triangles, one at least on three), over again while there are such.
 */
export function dropFins(triangles: Uint32Array): Uint32Array {
  let kept = triangles;
  for (;;) {
    const uses = edgeUses(kept);
    const fin = (t: number): boolean => {
      let shared = false;
      for (let k = 0; k < 3; k++) {
        const n = uses.get(edgeKey(kept[3 * t + k], kept[3 * t + ((k + 1) % 3)]))!.faces.length;
        if (n === 2) return false;
        if (n > 2) shared = true;
      }
      return shared;
    };
    const next = Uint32Array.from([...kept].filter((_, i) => !fin((i / 3) | 0)));
    if (next.length === kept.length) return kept;
    kept = next;
  }
}

/**
 * Step 2c: triangles wound against their neighbours turned: per piece (triangles joined across
 * edges of exactly two), each triangle's winding relative to the first's by the edges it shares
 * (neighbours run a shared edge opposite ways), then the whole piece turned the way most of its
 * triangles already were. A piece that cannot be wound so (a one-sided surface) is left as it was.
 */
export function orientPieces(triangles: Uint32Array): Uint32Array {
  const uses = edgeUses(triangles);
  const n = triangles.length / 3;
  // Per triangle: -1 not reached, 0 kept, 1 turned (relative to its piece's first triangle).
  const turned = new Int8Array(n).fill(-1);
  const out = Uint32Array.from(triangles);
  for (let s = 0; s < n; s++) {
    if (turned[s] >= 0) continue;
    turned[s] = 0;
    const members = [s];
    let consistent = true;
    for (let i = 0; i < members.length; i++) {
      const t = members[i];
      for (let k = 0; k < 3; k++) {
        const u = triangles[3 * t + k];
        const v = triangles[3 * t + ((k + 1) % 3)];
        const e = uses.get(edgeKey(u, v))!;
        if (e.faces.length !== 2) continue;
        const o = e.faces[0] === t ? e.faces[1] : e.faces[0];
        // Runs o the edge the same way as t? Then one of the two is turned.
        const same = directionIn(triangles, o, u, v) === 1;
        const want = (turned[t] ^ (same ? 1 : 0)) as 0 | 1;
        if (turned[o] < 0) {
          turned[o] = want;
          members.push(o);
        } else if (turned[o] !== want) consistent = false;
      }
    }
    if (!consistent) continue;
    const flips = members.filter((t) => turned[t] === 1).length;
    const flip = flips > members.length / 2 ? 0 : 1;
    for (const t of members) {
      if (turned[t] !== flip) continue;
      [out[3 * t + 1], out[3 * t + 2]] = [out[3 * t + 2], out[3 * t + 1]];
    }
  }
  return out;
}

/**
 * The boundary edges (on one triangle) as simple loops, each in its edges' direction: walks along
 * them, a loop cut off wherever the walk comes back to a vertex it passed (two holes touching at a
 * vertex, or one rim touching itself, become two loops). A walk that ends on a vertex no boundary
 * edge leaves (edges turned the wrong way) gives no loop.
 */
export function boundaryLoops(triangles: Uint32Array): number[][] {
  const uses = edgeUses(triangles);
  const out = new Map<number, number[]>();
  for (let t = 0; t < triangles.length / 3; t++) {
    for (let k = 0; k < 3; k++) {
      const u = triangles[3 * t + k];
      const v = triangles[3 * t + ((k + 1) % 3)];
      if (uses.get(edgeKey(u, v))!.faces.length !== 1) continue;
      const list = out.get(u);
      if (list) list.push(v);
      else out.set(u, [v]);
    }
  }
  const loops: number[][] = [];
  for (const start of [...out.keys()].sort((a, b) => a - b)) {
    const path = [start];
    const at = new Map([[start, 0]]);
    for (;;) {
      const v = out.get(path[path.length - 1])?.pop();
      if (v === undefined) break;
      const seen = at.get(v);
      if (seen === undefined) {
        at.set(v, path.length);
        path.push(v);
        continue;
      }
      const loop = path.splice(seen + 1);
      loop.unshift(v);
      for (const w of loop.slice(1)) at.delete(w);
      loops.push(loop);
    }
  }
  return loops;
}

/** Step 3: loops of boundary edges no wider than `hole` fanned from their centroid (a new vertex). */
export function fillHoles(positions: Float64Array, triangles: Uint32Array, hole: number): TriMesh {
  const pos = [...positions];
  const tris = [...triangles];
  for (const loop of boundaryLoops(triangles)) {
    if (loop.length < 3) continue;
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    const c = [0, 0, 0];
    for (const v of loop) {
      for (let i = 0; i < 3; i++) {
        lo[i] = Math.min(lo[i], positions[3 * v + i]);
        hi[i] = Math.max(hi[i], positions[3 * v + i]);
        c[i] += positions[3 * v + i] / loop.length;
      }
    }
    if (Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) > hole) continue;
    const centre = pos.length / 3;
    pos.push(...c);
    // The hole's edge runs u -> v in its triangle; the filling runs v -> u.
    for (let i = 0; i < loop.length; i++) tris.push(loop[(i + 1) % loop.length], loop[i], centre);
  }
  return { positions: Float64Array.from(pos), triangles: Uint32Array.from(tris) };
}

/**
 * The mesh closed (see the header): cracks up to `gap` zipped, inner walls and fins dropped,
 * triangles turned to their neighbours' winding, holes up to `hole` filled; the mesh itself when
 * that does not close it.
 */
export function closeMesh(mesh: TriMesh, gap: number, hole: number): { mesh: TriMesh; repaired: boolean } {
  if (isClosed(mesh.triangles)) return { mesh, repaired: false };
  const zipped = orientPieces(dropFins(dropWalls(zipCracks(mesh, gap))));
  const filled = compact(fillHoles(mesh.positions, zipped, hole));
  const closed = isClosed(filled.triangles) && closedMeshVolume(filled.positions, filled.triangles) > 0;
  return closed ? { mesh: filled, repaired: true } : { mesh, repaired: false };
}
