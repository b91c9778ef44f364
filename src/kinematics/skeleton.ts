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
  for (const bi of order) names.push(asf.bones[bi].name);
  const index = new Map<string, number>();
  names.forEach((name, i) => index.set(name, i));

  const parents = new Int32Array(n);
  const children: number[][] = names.map(() => []);
  const directions = new Float64Array(3 * n);
  const lengths = new Float64Array(n);
  const axes = new Float64Array(9 * n);
  const dofs: Dof[][] = [asf.root.order.slice()];
  const limits: Array<Array<[number, number]>> = [[]];
  const asfIndex = new Int32Array(n);
  parents[0] = -1;
  asfIndex[0] = -1;
  eulerToMatrix(asf.root.axis, asf.root.orientation, axes, 0);

  for (let i = 1; i < n; i++) {
    const bi = order[i - 1];
    const bone = asf.bones[bi];
    const p = index.get(bone.parent);
    if (p === undefined) throw new Error(`buildSkeleton: bone '${bone.name}' has unknown parent '${bone.parent}'`);
    parents[i] = p;
    children[p].push(i);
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
    limits.push(bone.limits.length === bone.dof.length ? bone.limits.map(([a, b]) => [a, b] as [number, number]) : []);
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
    limits,
    rootPosition,
    asfIndex,
  };
}

/**
 * ASF bone indices, parents before children, otherwise in file order: the order of repeated passes
 * over the file that each place every bone whose parent is placed, computed in linear time. A bone
 * lands in its parent's pass when the parent comes earlier in the file, and in the pass after it
 * when the parent comes later; bones are then sorted by pass, stably (a counting sort).
 */
function topologicalOrder(asf: AsfData): number[] {
  const bones = asf.bones;
  const n = bones.length;
  const byName = new Map<string, number>();
  bones.forEach((b, i) => byName.set(b.name, i));
  const parent = new Int32Array(n); // ASF index of the parent, -1 for the root, -2 unknown
  for (let i = 0; i < n; i++) parent[i] = bones[i].parent === 'root' ? -1 : (byName.get(bones[i].parent) ?? -2);
  const pass = new Int32Array(n); // 0: not yet known
  const path: number[] = [];
  for (let i = 0; i < n; i++) {
    // Walk up to a bone whose pass is known (or the root), then assign the passes on the way down.
    for (let j = i; j >= 0 && pass[j] === 0; j = parent[j]!) {
      if (parent[j] === -2 || path.length > n) return notConnected(asf, parent);
      path.push(j);
    }
    while (path.length > 0) {
      const j = path.pop()!;
      const p = parent[j];
      pass[j] = p < 0 ? 1 : pass[p] + (p > j ? 1 : 0);
    }
  }
  let passes = 0;
  for (let i = 0; i < n; i++) passes = Math.max(passes, pass[i]);
  const start = new Int32Array(passes + 2);
  for (let i = 0; i < n; i++) start[pass[i] + 1]++;
  for (let k = 1; k < start.length; k++) start[k] += start[k - 1];
  const out = new Array<number>(n);
  for (let i = 0; i < n; i++) out[start[pass[i]]++] = i;
  return out;
}

/** The error for bones that cannot reach the root (an unknown parent, or a cycle). */
function notConnected(asf: AsfData, parent: Int32Array): never {
  // Bones that reach the root: mark them by walking up from each one with a step bound.
  const n = asf.bones.length;
  const reaches = new Uint8Array(n); // 0 unknown, 1 reaches the root, 2 does not
  for (let i = 0; i < n; i++) {
    const path: number[] = [];
    let j = i;
    while (j >= 0 && reaches[j] === 0 && path.length <= n) {
      path.push(j);
      j = parent[j]!;
    }
    const verdict = j === -1 || (j >= 0 && reaches[j] === 1) ? 1 : 2;
    for (const k of path) reaches[k] = verdict;
  }
  const stuck = asf.bones.filter((_, i) => reaches[i] !== 1).map((b) => b.name);
  throw new Error(`buildSkeleton: bones not connected to the root: ${stuck.join(', ')}`);
}
