// How the bone layer draws: meshes with holes (open edges) both faces, watertight ones front faces
// only (a back face of a watertight mesh is never visible and, drawn, shows through thin edges as
// speckles); all bones of a side in one BatchedMesh with the per-bone meshes' matrices and colours.
import { readFileSync } from 'node:fs';

import { Color, DoubleSide, FrontSide, type Material, Matrix4 } from 'three';
import { describe, expect, it } from 'vitest';

import { decodeAnatomyAsset } from '../../src/anatomy/asset.ts';
import { fitBodies } from '../../src/anatomy/body-fit.ts';
import { loadBodyModel } from '../../src/anatomy/body-model-io.ts';
import type { BonesHeader } from '../../src/anatomy/types.ts';
import { parseAsf } from '../../src/formats/index.ts';
import { parseAmc } from '../../src/formats/index.ts';
import { buildSkeleton, computePose, createPose } from '../../src/kinematics/index.ts';
import { AnatomyBoneLayer, anatomyGeometries, isClosedSurface } from '../../src/render/anatomy-layer.ts';

const asset = decodeAnatomyAsset<BonesHeader>(
  readFileSync(new URL('../../public/anatomy/myosuite-bones.bin', import.meta.url)),
);
const model = loadBodyModel(readFileSync(new URL('../../public/anatomy/myofullbody.json', import.meta.url), 'utf8'));

describe('closed and open bone meshes', () => {
  it('isClosedSurface: a tetrahedron is closed, without one face it is not, a doubled face is not', () => {
    const tetra = [0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2];
    expect(isClosedSurface(tetra)).toBe(true);
    expect(isClosedSurface(tetra.slice(3))).toBe(false);
    expect(isClosedSurface([...tetra, 0, 2, 1])).toBe(false);
    expect(isClosedSurface([])).toBe(false);
  });

  it('the asset: the skull, ribcage and scapulae are open, femurs, pelvis, vertebrae and most hand bones closed', () => {
    const geometry = anatomyGeometries(asset);
    const closed = new Map(geometry.map((g) => [g.name, g.userData.closed as boolean]));
    // Counted from the asset's indices (every edge used twice): 89 of 101 (the radii, clavicles, feet,
    // humeri, ulnae, tibiae and pelvis closed at build time: mesh-repair.ts; the toes, mandible, pisiforms and distal
    // little phalanges closed there too, but pinched, an edge on four triangles, so drawn two-sided).
    expect([...closed.values()].filter(Boolean)).toHaveLength(89);
    for (const name of ['skull', 'ribcage', 'scapula_r', 'scapula_l', 'toes_r']) expect(closed.get(name)).toBe(false);
    for (const name of [
      'femur_r',
      'femur_l',
      'patella_r',
      'capitate_r',
      'capitate_l',
      'T7',
      'L3',
      'sacrum',
      'pelvis',
      'humerus_l',
    ])
      expect(closed.get(name)).toBe(true);
  });

  it('the layer gives closed meshes a front-sided material, open ones a double-sided one, also when highlighted', () => {
    const fit = fitBodies(
      buildSkeleton(parseAsf(readFileSync('tests/fixtures/cmu/02/02.asf', 'utf8'), '02.asf')),
      model,
    );
    if (!fit.supported) throw new Error(fit.reason);
    const layer = new AnatomyBoneLayer(fit, asset, anatomyGeometries(asset), new Color('#e9b35a'));
    const side = (name: string) => (layer.meshes.find((m) => m.name === name)!.material as Material).side;
    expect(side('femur_r')).toBe(FrontSide);
    expect(side('skull')).toBe(DoubleSide);
    layer.highlight('femur_r');
    expect(side('femur_r')).toBe(FrontSide);
    layer.highlight('skull');
    expect(side('skull')).toBe(DoubleSide);
    expect(side('femur_r')).toBe(FrontSide);
    layer.dispose();
  });

  it("draws through two batches that carry each bone mesh's matrix and colour; the per-bone meshes are not drawn", () => {
    const asf = parseAsf(readFileSync('tests/fixtures/cmu/02/02.asf', 'utf8'), '02.asf');
    const skeleton = buildSkeleton(asf);
    const fit = fitBodies(skeleton, model, 'meters');
    if (!fit.supported) throw new Error(fit.reason);
    const tint = new Color('#5ab0e9');
    const layer = new AnatomyBoneLayer(fit, asset, anatomyGeometries(asset), tint);
    const [open, closed] = layer.batches;
    expect(open!.instanceCount + closed!.instanceCount).toBe(101);
    expect(closed!.instanceCount).toBe(89);
    expect(closed!.material.side).toBe(FrontSide);
    expect(open!.material.side).toBe(DoubleSide);
    expect(layer.meshes.every((m) => !m.visible)).toBe(true);
    const pose = createPose(skeleton, 'meters');
    computePose(
      skeleton,
      parseAmc(readFileSync('tests/fixtures/cmu/02/02_01.amc', 'utf8'), asf, '02_01.amc'),
      200,
      pose,
    );
    layer.update(pose);
    // Every bone mesh is one instance of one batch, with the mesh's matrix and the tinted ivory.
    const m = new Matrix4();
    const c = new Color();
    const ivory = new Color('#e8dcc2').lerp(tint, 0.12);
    const slots = new Set<string>();
    layer.meshes.forEach((mesh, i) => {
      const { batch, instance } = layer.drawSlot(i);
      expect(batch).toBe(mesh.geometry.userData.closed ? closed : open);
      slots.add(`${batch.name}:${instance}`);
      expect(batch.getMatrixAt(instance, m).equals(mesh.matrix)).toBe(true);
      expect(batch.getColorAt(instance, c).getHex()).toBe(ivory.getHex());
    });
    expect(slots.size).toBe(101);
    // Highlight recolours that instance only, and puts it back.
    const colourOf = (name: string): number => {
      const { batch, instance } = layer.drawSlot(layer.meshes.findIndex((x) => x.name === name));
      return batch.getColorAt(instance, c).getHex();
    };
    layer.highlight('femur_r');
    expect(colourOf('femur_r')).toBe(new Color('#ffb347').getHex());
    expect(colourOf('femur_l')).toBe(ivory.getHex());
    layer.highlight(null);
    expect(colourOf('femur_r')).toBe(ivory.getHex());
    layer.dispose();
  });
});
