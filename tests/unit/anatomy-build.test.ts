// The anatomy build's pieces: mesh operations and the asset format (the committed MyoSuite assets and
// their byte-identical rebuild: anatomy-model.test.ts).

import { describe, expect, it } from 'vitest';

import { decimate, mirrorZ, smoothNormals, weld } from '../../scripts/anatomy/mesh-ops.ts';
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
