// The skeleton model and pose buffers shared by FK, anatomy, muscles, rendering and the CLI.
//
// Conventions:
// - Bone index 0 is the root; 1..n are the ASF bones in ASF file order (the `joints` order of the
//   reference vectors in tests/fixtures/fk).
// - World matrices are 4x4, COLUMN-MAJOR (three.js Matrix4.elements order), 16 floats per bone.
//   Rotation part = the bone's global rotation G (maps rest-pose world directions to current world
//   directions; identity in the rest pose). Translation part = the bone's START point (its proximal
//   joint, where it rotates; for the root, the root position).
//   So a point p given in rest-pose world space moves to  G * (p - restStart) + start.
// - Positions are in the pose's units (see Units), Y up, ASF world axes.

import type { Dof } from '../formats/types.ts';

export type Units = 'file' | 'meters' | 'inches';

export interface Skeleton {
  name: string;
  boneCount: number;
  /** names[0] === 'root'. */
  names: string[];
  /** parents[0] === -1. Parents always come before children (topological order). */
  parents: Int32Array;
  /** Children lists, for traversal by renderers. */
  children: number[][];
  /** Unit rest direction (world), 3 per bone; zero for the root. */
  directions: Float64Array;
  /** Rest length in file units, 1 per bone; 0 for the root. */
  lengths: Float64Array;
  /** File length unit (ASF `:units length`, CMU 0.45). */
  lengthUnit: number;
  /** Lookup of a bone index by name; -1 when absent. */
  indexOf(name: string): number;
  /**
   * The bone's local frame in the rest pose, C, row-major 3x3 (9 per bone): built from the ASF `axis`
   * (root: `orientation`) about fixed axes in the bone's order token, e.g. XYZ => C = Rz Ry Rx.
   * AMC rotations are expressed in this frame: local rotation L = C M C^-1 (C^-1 = C^T).
   */
  axes: Float64Array;
  /** Per bone, the AMC channels it reads, in file order (root: the :root `order`; empty: no motion). */
  dofs: Dof[][];
  /** Per bone, the ASF `limits`: one [min, max] per channel of `dofs` (radians for rotations); empty if none. */
  limits: Array<Array<[number, number]>>;
  /** Rest position of the root (ASF :root position), file units. */
  rootPosition: Float64Array;
  /** Index into AsfData.bones of each bone (-1 for the root): bone order may differ from ASF order
   *  only when the ASF lists a child before its parent. */
  asfIndex: Int32Array;
}

/** One FK result. Allocate once with createPose(), reuse for every frame. */
export interface Pose {
  units: Units;
  /** Scale from file units to `units`. */
  scale: number;
  /** 16 per bone, column-major (see above). */
  world: Float32Array;
  /** Start (proximal joint) position, 3 per bone. starts of root = root position. */
  starts: Float32Array;
  /** End position, 3 per bone. ends of root = root position. */
  ends: Float32Array;
}
