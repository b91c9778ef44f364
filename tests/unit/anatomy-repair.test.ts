// The shipped radius, closed at build time (scripts/anatomy/mesh-repair.ts; its rules on a broken
// cube: anatomy-build.test.ts): the MyoSuite STL leaves it cracked (55 open edges, 15 on three
// triangles, 0.55 cm^3).
import { readFileSync } from 'node:fs';

import { describe, expect, it } from 'vitest';

import { edgeCounts, isClosed } from '../../scripts/anatomy/mesh-repair.ts';
import { decodeAnatomyAsset } from '../../src/anatomy/asset.ts';
import { closedMeshVolume } from '../../src/anatomy/closed-mesh.ts';
import type { BonesHeader } from '../../src/anatomy/types.ts';

describe('the shipped radius', () => {
  const asset = decodeAnatomyAsset<BonesHeader>(
    readFileSync(new URL('../../public/anatomy/myosuite-bones.bin', import.meta.url)),
  );
  const geometry = (name: string) => asset.geometry(asset.header.meshes.findIndex((m) => m.name === name));

  it('is closed and wound outward on both sides, about as big as the ulna', () => {
    const ulna = geometry('ulna_r');
    // Measured: 36.3 cm^3 (the ulna 39.6, open at 29 edges; the cracked radius 0.55).
    const ulnaVolume = closedMeshVolume(ulna.positions, ulna.indices);
    for (const name of ['radius_r', 'radius_l']) {
      const g = geometry(name);
      expect(edgeCounts(g.indices), name).toEqual({ open: 0, nonManifold: 0, misturned: 0 });
      const v = closedMeshVolume(g.positions, g.indices);
      expect(v, name).toBeGreaterThan(0.8 * ulnaVolume);
      expect(v, name).toBeLessThan(ulnaVolume);
    }
  });
});

describe('the shipped bone meshes', () => {
  const asset = decodeAnatomyAsset<BonesHeader>(
    readFileSync(new URL('../../public/anatomy/myosuite-bones.bin', import.meta.url)),
  );
  it('are closed but for 5, the mandible, pisiforms, distal phalanges and toes pinched along an edge', () => {
    const open: string[] = [];
    const pinched: string[] = [];
    asset.header.meshes.forEach((m, i) => {
      const g = asset.geometry(i);
      if (!isClosed(g.indices)) open.push(m.name);
      else if (edgeCounts(g.indices).nonManifold > 0) pinched.push(m.name);
      if (isClosed(g.indices)) expect(closedMeshVolume(g.positions, g.indices), m.name).toBeGreaterThan(0);
    });
    // Open before fins were dropped, triangles turned, holes touching at a vertex filled and pinched
    // surfaces counted closed (mesh-repair.ts): 19. Left: holes of 3 to 13 cm between the ribs, edges
    // on three triangles (scapula, cervical spine), holes over 3 cm and one-sided pieces (skull).
    expect(open).toEqual(['ribcage', 'cervical_spine', 'skull', 'scapula_r', 'scapula_l']);
    expect(pinched.sort()).toEqual([
      'little_distal_l',
      'little_distal_r',
      'mandible',
      'pisiform_l',
      'pisiform_r',
      'toes_l',
      'toes_r',
    ]);
  });
});
