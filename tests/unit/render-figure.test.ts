// The renderer's posing, in Node (three.js scene objects need no WebGL): bone nodes carry the FK world
// matrices, the sticks layer's spindles run from each joint to the next, markers sit on the joints.
import { readFileSync } from 'node:fs';

import { InstancedMesh, Matrix4, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';

import { parseAmc, parseAsf } from '../../src/formats/index.ts';
import { buildSkeleton, computePoseAtTime, createPose, restPose } from '../../src/kinematics/index.ts';
import { FigureView, getViewMode, listViewModes, registerLayer, registerViewMode } from '../../src/render/index.ts';

const asfText = readFileSync('tests/fixtures/cmu/60/60.asf', 'utf8');
const amcText = readFileSync('tests/fixtures/cmu/60/60_01.amc', 'utf8');
const asf = parseAsf(asfText, '60.asf');
const amc = parseAmc(amcText, asf, '60_01.amc', { frameRate: 120 });
const skeleton = buildSkeleton(asf);

function figure() {
  const rest = restPose(skeleton, createPose(skeleton, 'meters'));
  const view = new FigureView(skeleton, rest, '#e9b35a', 0, () => {});
  const pose = createPose(skeleton, 'meters');
  return { view, pose, rest };
}

describe('FigureView', () => {
  it('poses a real Object3D hierarchy whose world matrices are the FK matrices', () => {
    const { view, pose } = figure();
    computePoseAtTime(skeleton, amc, 3.217, pose);
    view.setPose(pose);
    const expected = new Matrix4();
    for (let i = 0; i < skeleton.boneCount; i++) {
      const bone = view.bones[i];
      expect(bone.parent).toBe(i === 0 ? view.root : view.bones[skeleton.parents[i]]);
      expected.fromArray(pose.world, i * 16);
      for (let k = 0; k < 16; k++) expect(bone.matrixWorld.elements[k]).toBeCloseTo(expected.elements[k], 5);
    }
  });

  it("sticks layer ('sticks' mode): every spindle runs from its bone start to its bone end", () => {
    const { view, pose } = figure();
    view.setLayers(getViewMode('sticks')!.layers);
    computePoseAtTime(skeleton, amc, 7.5, pose);
    view.setPose(pose);
    const mesh = view.root.children.find((c) => c.name === 'sticks') as InstancedMesh;
    expect(mesh).toBeDefined();
    const m = new Matrix4();
    const start = new Vector3();
    const end = new Vector3();
    let checked = 0;
    for (let k = 0; k < mesh.count; k++) {
      mesh.getMatrixAt(k, m);
      start.set(0, 0, 0).applyMatrix4(m);
      end.set(0, 1, 0).applyMatrix4(m);
      // Find the bone whose start and end these are.
      let best = Infinity;
      for (let i = 1; i < skeleton.boneCount; i++) {
        const d =
          start.distanceTo(new Vector3().fromArray(pose.starts, i * 3)) +
          end.distanceTo(new Vector3().fromArray(pose.ends, i * 3));
        best = Math.min(best, d);
      }
      expect(best).toBeLessThan(1e-5);
      checked++;
    }
    // All CMU bones have a length except none: 30 spindles (31 bones minus the root).
    expect(checked).toBe(30);
  });

  it('markers layer: one sphere on every joint', () => {
    const { view, pose } = figure();
    view.setLayers(getViewMode('markers')!.layers);
    computePoseAtTime(skeleton, amc, 12.25, pose);
    view.setPose(pose);
    const mesh = view.root.children.find((c) => c.name === 'markers') as InstancedMesh;
    expect(mesh.count).toBe(31);
    const m = new Matrix4();
    const p = new Vector3();
    for (let i = 0; i < mesh.count; i++) {
      mesh.getMatrixAt(i, m);
      p.setFromMatrixPosition(m);
      expect(p.x).toBeCloseTo(pose.ends[i * 3], 6);
      expect(p.y).toBeCloseTo(pose.ends[i * 3 + 1], 6);
      expect(p.z).toBeCloseTo(pose.ends[i * 3 + 2], 6);
    }
  });

  it('creates layers lazily, hides unused ones, accepts async layers, and disposes them', async () => {
    const { view, pose } = figure();
    const log: string[] = [];
    let arrive = (): void => undefined;
    const arrived = new Promise<void>((resolve) => (arrive = resolve));
    registerLayer({
      id: 'test-async',
      create: async (ctx) => {
        await arrived; // the layer's asset arrives when the test says so
        const object = new InstancedMesh(undefined, undefined, 1);
        return {
          object,
          update: (p) => log.push(`update ${p.starts[1].toFixed(3)}`),
          dispose: () => log.push(`dispose ${ctx.figureIndex}`),
        };
      },
    });
    registerViewMode({ id: 'test-mode', label: 'Test', layers: ['sticks', 'test-async'], order: 99 });
    const order = listViewModes().map((m) => m.id);
    expect(order.indexOf('markers')).toBeLessThan(order.indexOf('skeleton'));
    expect(order.indexOf('skeleton')).toBeLessThan(order.indexOf('test-mode'));
    view.setLayers(['test-async']);
    expect(view.ready).toBe(false);
    await Promise.resolve();
    expect(view.ready).toBe(false); // still waiting for its asset
    arrive();
    await view.whenSettled();
    expect(view.ready).toBe(true);
    expect(log).toHaveLength(1); // posed once on arrival
    view.setLayers(['sticks']);
    computePoseAtTime(skeleton, amc, 1, pose);
    view.setPose(pose);
    expect(log).toHaveLength(1); // hidden layers are not updated
    view.setLayers(['sticks', 'test-async']);
    // Shown again: posed at once with the pose it missed, not left on the one it saw last.
    expect(log).toEqual([log[0], `update ${pose.starts[1].toFixed(3)}`]);
    expect(log[1]).not.toBe(log[0]);
    view.setLayers(['sticks', 'test-async']);
    expect(log).toHaveLength(2); // already shown: the next setPose poses it
    view.dispose();
    expect(log).toEqual([log[0], log[1], 'dispose 0']);
  });
});
