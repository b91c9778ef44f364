// The anatomy build's pieces: mesh operations, closing cracked meshes (mesh-repair.ts) and the asset format (the committed MyoSuite assets and
// their byte-identical rebuild: anatomy-model.test.ts).

import { describe, expect, it } from 'vitest';

import { decimate, mirrorZ, smoothNormals, weld } from '../../scripts/anatomy/mesh-ops.ts';
import {
  boundaryLoops,
  closeMesh,
  dropFins,
  edgeCounts,
  isClosed,
  orientPieces,
} from '../../scripts/anatomy/mesh-repair.ts';
import { decodeOctahedral, dequantizePosition, encodeOctahedral, quantizePosition } from '../../src/anatomy/asset.ts';
import { closedMeshVolume } from '../../src/anatomy/closed-mesh.ts';

// A unit cube: 8 corners, 6 outward quads, each split into two triangles.
const CUBE_QUADS = [
  [0, 3, 2, 1],
  [4, 5, 6, 7],
  [0, 1, 5, 4],
  [2, 3, 7, 6],
  [1, 2, 6, 5],
  [0, 4, 7, 3],
];
const CUBE_CORNERS = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1];

describe('mesh operations', () => {
  const cube = () => ({
    positions: Float64Array.from(CUBE_CORNERS),
    triangles: Uint32Array.from(CUBE_QUADS.flatMap(([a, b, c, d]) => [a, b, c, a, c, d])),
  });

  it('computes outward unit normals on a closed mesh', () => {
    const n = smoothNormals(cube());
    // Corner (1,1,1): three faces meet at right angles, so the angle-weighted normal is along (1,1,1)
    // whichever way each quad was split.
    const k = 3 * 6;
    expect(n[k]).toBeCloseTo(1 / Math.sqrt(3), 6);
    expect(n[k + 1]).toBeCloseTo(1 / Math.sqrt(3), 6);
    expect(n[k + 2]).toBeCloseTo(1 / Math.sqrt(3), 6);
  });

  it('mirrors through z = 0 keeping the volume positive', () => {
    const m = mirrorZ(cube());
    expect(Math.min(...Array.from(m.positions).filter((_, i) => i % 3 === 2))).toBe(-1);
    expect(closedMeshVolume(m.positions, m.triangles)).toBeCloseTo(1, 12);
  });

  it('decimates a finely tessellated sphere close to the surface', () => {
    // A UV sphere of radius 1 with 40x80 segments (about 6000 triangles), welded at the poles.
    const pos: number[] = [];
    const tri: number[] = [];
    const R = 40;
    const C = 80;
    for (let i = 0; i <= R; i++) {
      for (let j = 0; j < C; j++) {
        const th = (Math.PI * i) / R;
        const ph = (2 * Math.PI * j) / C;
        pos.push(Math.sin(th) * Math.cos(ph), Math.sin(th) * Math.sin(ph), Math.cos(th));
      }
    }
    for (let i = 0; i < R; i++) {
      for (let j = 0; j < C; j++) {
        const a = i * C + j;
        const b = i * C + ((j + 1) % C);
        const c = (i + 1) * C + j;
        const d = (i + 1) * C + ((j + 1) % C);
        tri.push(a, c, b, b, c, d);
      }
    }
    const sphere = weld({ positions: Float64Array.from(pos), triangles: Uint32Array.from(tri) }, 1e-9).mesh;
    const before = sphere.triangles.length / 3;
    const small = decimate(sphere, 600);
    expect(small.triangles.length / 3).toBeLessThanOrEqual(600);
    expect(small.triangles.length / 3).toBeGreaterThan(400);
    for (let i = 0; i < small.positions.length; i += 3) {
      const r = Math.hypot(small.positions[i], small.positions[i + 1], small.positions[i + 2]);
      expect(Math.abs(r - 1)).toBeLessThan(0.01);
    }
    // Volume of the decimated sphere within 3 % of the original polyhedron's.
    expect(
      closedMeshVolume(small.positions, small.triangles) / closedMeshVolume(sphere.positions, sphere.triangles),
    ).toBeGreaterThan(0.97);
    expect(before).toBeGreaterThan(6000);
  });
});

// closeMesh's cube: 5 cm across (its limits are absolute: cracks of 2 mm, holes of 3 cm).
const S = 0.05;
const SMALL_CORNERS = CUBE_CORNERS.map((c) => c * S);
const split = (quads: number[][]): number[] => quads.flatMap(([a, b, c, d]) => [a, b, c, a, c, d]);
const mesh = (positions: number[], triangles: number[]) => ({
  positions: Float64Array.from(positions),
  triangles: Uint32Array.from(triangles),
});
const closed = { open: 0, nonManifold: 0, misturned: 0 };

describe('closeMesh', () => {
  it('zips a crack: the face x = 1 on its own copies of two corners, 0.8 mm off', () => {
    // Corners 1 and 2 again as 8 and 9, moved 0.8 mm along -x: the face x = 1 uses them.
    const positions = [...SMALL_CORNERS, S - 0.0008, 0, 0, S - 0.0008, S, 0];
    const quads = CUBE_QUADS.map((q, i) => (i === 4 ? [8, 9, 6, 5] : q));
    const cracked = mesh(positions, split(quads));
    expect(edgeCounts(cracked.triangles).open).toBe(6);
    const { mesh: out, repaired } = closeMesh(cracked, 0.002, 0.03);
    expect(repaired).toBe(true);
    expect(edgeCounts(out.triangles)).toEqual(closed);
    expect(out.positions.length).toBe(24);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(S ** 3, 12);
    // A crack wider than the gap stays, and the mesh is returned as it was.
    expect(closeMesh(cracked, 0.0005, 0.03)).toEqual({ mesh: cracked, repaired: false });
  });

  it('drops an inner wall: the diagonal plane 0 2 6 4 across the cube', () => {
    const walled = mesh(SMALL_CORNERS, [...split(CUBE_QUADS), 0, 2, 6, 0, 6, 4]);
    expect(edgeCounts(walled.triangles).nonManifold).toBe(4);
    const { mesh: out, repaired } = closeMesh(walled, 0.002, 0.03);
    expect(repaired).toBe(true);
    expect(out.triangles.length).toBe(36);
    expect(edgeCounts(out.triangles)).toEqual(closed);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(S ** 3, 12);
  });

  it('fills a hole no wider than the limit, fanned from its centre, outward', () => {
    const holed = mesh(SMALL_CORNERS, split(CUBE_QUADS.filter((_, i) => i !== 1)));
    expect(edgeCounts(holed.triangles).open).toBe(4);
    // The top's rim is 7.1 cm across: not a hole for a 3 cm limit, one for 8 cm.
    expect(closeMesh(holed, 0.002, 0.03).repaired).toBe(false);
    const { mesh: out, repaired } = closeMesh(holed, 0.002, 0.08);
    expect(repaired).toBe(true);
    expect(out.positions.length).toBe(27);
    expect(Array.from(out.positions.subarray(24))).toEqual([S / 2, S / 2, S]);
    expect(edgeCounts(out.triangles)).toEqual(closed);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(S ** 3, 12);
  });

  it('closes a surface pinched along an edge: two cubes on one edge, the bottom of one open, the top of the other', () => {
    // The second cube moved by (S, S, 0): its edge 0 4 is the first's 2 6, welded into one.
    const moved = SMALL_CORNERS.map((c, i) => c + (i % 3 < 2 ? S : 0));
    const first = split(CUBE_QUADS.filter((_, i) => i !== 0));
    const second = split(CUBE_QUADS.filter((_, i) => i !== 1)).map((v) => v + 8);
    const pinched = weld(mesh([...SMALL_CORNERS, ...moved], [...first, ...second]), 1e-9).mesh;
    expect(edgeCounts(pinched.triangles)).toEqual({ open: 8, nonManifold: 1, misturned: 0 });
    expect(isClosed(pinched.triangles)).toBe(false);
    const { mesh: out, repaired } = closeMesh(pinched, 0.002, 0.08);
    expect(repaired).toBe(true);
    // The edge on four triangles, two each way: closed, the volume of the two cubes.
    expect(edgeCounts(out.triangles)).toEqual({ open: 0, nonManifold: 1, misturned: 0 });
    expect(isClosed(out.triangles)).toBe(true);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(2 * S ** 3, 12);
    // Used twice the same way, an edge is not closed.
    expect(isClosed([0, 1, 2, 0, 1, 3])).toBe(false);
  });

  it('drops a fin: a triangle hanging off the edge 2 6 of a cube', () => {
    // Corner 8 sticks out 2 cm beyond the face x = 1; the triangle 2 6 8 hangs on the edge 2 6.
    const finned = mesh([...SMALL_CORNERS, S + 0.02, S / 2, S / 2], [...split(CUBE_QUADS), 2, 6, 8]);
    expect(edgeCounts(finned.triangles)).toEqual({ open: 2, nonManifold: 1, misturned: 0 });
    expect(dropFins(finned.triangles)).toEqual(Uint32Array.from(split(CUBE_QUADS)));
    const { mesh: out, repaired } = closeMesh(finned, 0.002, 0.03);
    expect(repaired).toBe(true);
    expect(edgeCounts(out.triangles)).toEqual(closed);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(S ** 3, 12);
  });

  it('turns triangles wound against their neighbours, the way most of the piece is wound', () => {
    const cube = split(CUBE_QUADS);
    // The first two triangles (the face z = 0) turned inward.
    const turned = [...cube];
    for (const t of [0, 3]) [turned[t + 1], turned[t + 2]] = [turned[t + 2], turned[t + 1]];
    expect(edgeCounts(turned).misturned).toBe(4);
    expect(orientPieces(Uint32Array.from(turned))).toEqual(Uint32Array.from(cube));
    const { mesh: out, repaired } = closeMesh(mesh(SMALL_CORNERS, turned), 0.002, 0.03);
    expect(repaired).toBe(true);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(S ** 3, 12);
    // A Moebius strip of four quads (its two ends joined with a half turn) cannot be wound: left as it was.
    const strip = [0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 4, 0, 3, 0, 7];
    expect(edgeCounts(strip).misturned).toBe(1);
    expect(orientPieces(Uint32Array.from(strip))).toEqual(Uint32Array.from(strip));
  });

  it('fills two holes that touch at a vertex, one loop each', () => {
    // The triangles 0 3 2 (of the face z = 0) and 0 5 4 (of y = 0) taken out: two holes meeting at 0.
    const cube = split(CUBE_QUADS);
    const holed = mesh(
      SMALL_CORNERS,
      cube.filter((_, i) => ![0, 1, 2, 15, 16, 17].includes(i)),
    );
    expect(cube.slice(0, 3)).toEqual([0, 3, 2]);
    expect(cube.slice(15, 18)).toEqual([0, 5, 4]);
    const loops = boundaryLoops(holed.triangles).map((l) => [...l].sort((a, b) => a - b));
    expect(loops.sort()).toEqual([
      [0, 2, 3],
      [0, 4, 5],
    ]);
    const { mesh: out, repaired } = closeMesh(holed, 0.002, 0.08);
    expect(repaired).toBe(true);
    expect(edgeCounts(out.triangles)).toEqual(closed);
    expect(closedMeshVolume(out.positions, out.triangles)).toBeCloseTo(S ** 3, 12);
  });

  it('leaves a closed mesh as it is', () => {
    const cube = mesh(SMALL_CORNERS, split(CUBE_QUADS));
    expect(closeMesh(cube, 0.002, 0.03)).toEqual({ mesh: cube, repaired: false });
  });
});

describe('asset encoding', () => {
  it('quantizes positions to within half a step and normals to within 1.5 degrees', () => {
    for (const v of [-0.3, -0.1234567, 0, 0.05, 0.2999]) {
      const q = quantizePosition(v, -0.3, 0.3);
      expect(Math.abs(dequantizePosition(q, -0.3, 0.3) - v)).toBeLessThanOrEqual(0.6 / 65535 / 2 + 1e-12);
    }
    const oct = new Int8Array(2);
    const out = new Float32Array(3);
    let worst = 0;
    for (let i = 0; i < 2000; i++) {
      // Fibonacci sphere directions.
      const z = 1 - (2 * (i + 0.5)) / 2000;
      const r = Math.sqrt(1 - z * z);
      const ph = i * Math.PI * (3 - Math.sqrt(5));
      const n = [r * Math.cos(ph), r * Math.sin(ph), z] as const;
      encodeOctahedral(n[0], n[1], n[2], oct, 0);
      decodeOctahedral(oct[0], oct[1], out, 0);
      worst = Math.max(worst, Math.acos(Math.min(1, n[0] * out[0] + n[1] * out[1] + n[2] * out[2])));
    }
    expect((worst * 180) / Math.PI).toBeLessThan(1.5);
  });
});
