// The skeleton model FK runs on, built once from a parsed ASF.

import type { AsfData, Dof } from '../formats/types.ts';
import { eulerToMatrix } from './rotation.ts';
import type { Skeleton } from './types.ts';

/**
 * Builds the skeleton: bone 0 is the root, then the ASF bones in ASF file order. If the file lists a
 * child before its parent, bones are reordered (stably) so parents always come first; `asfIndex`
 * maps back. Directions are normalised (the Acclaim definition says they are unit vectors; files
 * round them to 6 digits).
 */
export function buildSkeleton(asf: AsfData): Skeleton {
  const n = asf.bones.length + 1;
  const order = topologicalOrder(asf);
  const names: string[] = ['root'];
  for (const bi of order) names.push(asf.bones[bi]!.name);
  const index = new Map<string, number>();
  names.forEach((name, i) => index.set(name, i));

  const parents = new Int32Array(n);
  const children: number[][] = names.map(() => []);
  const directions = new Float64Array(3 * n);
  const lengths = new Float64Array(n);
  const axes = new Float64Array(9 * n);
  const dofs: Dof[][] = [asf.root.order.slice()];
  const asfIndex = new Int32Array(n);
  parents[0] = -1;
  asfIndex[0] = -1;
  eulerToMatrix(asf.root.axis, asf.root.orientation, axes, 0);

  for (let i = 1; i < n; i++) {
    const bi = order[i - 1]!;
    const bone = asf.bones[bi]!;
    const p = index.get(bone.parent);
    if (p === undefined) throw new Error(`buildSkeleton: bone '${bone.name}' has unknown parent '${bone.parent}'`);
    parents[i] = p;
    children[p]!.push(i);
    const [dx, dy, dz] = bone.direction;
    const norm = Math.hypot(dx, dy, dz);
    // A zero direction (some exporters write it for zero-length bones) stays zero: the bone has no extent.
    const k = norm > 0 ? 1 / norm : 0;
    directions[3 * i] = dx * k;
    directions[3 * i + 1] = dy * k;
    directions[3 * i + 2] = dz * k;
    lengths[i] = bone.length;
    eulerToMatrix(bone.axisOrder, bone.axis, axes, 9 * i);
    dofs.push(bone.dof.slice());
    asfIndex[i] = bi;
  }
  const rootPosition = new Float64Array(asf.root.position);
  const fallbackName = asf.fileName.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '');
  return {
    name: asf.name || fallbackName,
    boneCount: n,
    names,
    parents,
    children,
    directions,
    lengths,
    lengthUnit: asf.units.length,
    indexOf: (name: string) => index.get(name) ?? -1,
    axes,
    dofs,
    rootPosition,
    asfIndex,
  };
}

/** ASF bone indices, parents before children, otherwise in file order. */
function topologicalOrder(asf: AsfData): number[] {
  const bones = asf.bones;
  const placed = new Set<string>(['root']);
  const out: number[] = [];
  const done = new Uint8Array(bones.length);
  // Each pass places every bone whose parent is already placed; the parser has rejected cycles, so
  // this ends after at most depth-of-tree passes (one for files in CMU order).
  for (let progress = true; out.length < bones.length && progress; ) {
    progress = false;
    for (let i = 0; i < bones.length; i++) {
      if (done[i] || !placed.has(bones[i]!.parent)) continue;
      done[i] = 1;
      placed.add(bones[i]!.name);
      out.push(i);
      progress = true;
    }
  }
  if (out.length < bones.length) {
    const stuck = bones.filter((_, i) => !done[i]).map((b) => b.name);
    throw new Error(`buildSkeleton: bones not connected to the root: ${stuck.join(', ')}`);
  }
  return out;
}
