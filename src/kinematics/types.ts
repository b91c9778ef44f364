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
