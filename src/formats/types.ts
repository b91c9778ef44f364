// Plain data produced by the Acclaim ASF/AMC parsers. No three.js here: this runs in Node, in
// workers and in the page alike.
//
// Conventions (Acclaim, as CMU's mocapPlayer reads them):
// - Lengths are in *file units* (CMU: `length 0.45`, i.e. 1 unit = (1/0.45) inch = 0.056444 m).
// - Angles are stored in RADIANS once parsed, whatever `:units angle` / `:DEGREES` said.
// - Vectors are in the ASF world frame of the rest pose (CMU: X subject's left, Y up, Z forward).

export type Vec3 = [number, number, number];

/** Evaluation order of rotations about fixed axes, e.g. 'XYZ' => C = Rz * Ry * Rx. */
export type AxisOrder = 'XYZ' | 'XZY' | 'YXZ' | 'YZX' | 'ZXY' | 'ZYX';

/** A degree of freedom of a bone: rotations rx ry rz, translations tx ty tz, and `l` (length). */
export type Dof = 'rx' | 'ry' | 'rz' | 'tx' | 'ty' | 'tz' | 'l';

export interface AsfUnits {
  mass: number;
  /** File length unit as written (CMU: 0.45). Metres = file units * (1/length) * 0.0254. */
  length: number;
  angle: 'deg' | 'rad';
}

export interface AsfRoot {
  /** Channel order of the root line in the AMC, any arrangement of TX TY TZ RX RY RZ (lower-cased). */
  order: Dof[];
  axis: AxisOrder;
  /** Rest position, file units. */
  position: Vec3;
  /** Rest orientation, radians, about fixed axes in `axis` order. */
  orientation: Vec3;
}

export interface AsfBone {
  id: number;
  name: string;
  /** Unit direction in world coordinates of the rest pose. */
  direction: Vec3;
  /** File units. */
  length: number;
  /** Orientation of the bone's local frame, radians, about fixed axes in `axisOrder`. */
  axis: Vec3;
  axisOrder: AxisOrder;
  /** Channels of this bone in the AMC, in file order. Empty for bones without motion. */
  dof: Dof[];
  /** One [min, max] per dof (radians for rotations, file units for translations); may be empty. */
  limits: Array<[number, number]>;
  bodymass?: number;
  cofmass?: number;
  /** Name of the parent ('root' or a bone name), from `:hierarchy`. */
  parent: string;
  /** 1-based line of the `begin` of this bone's block, for messages. */
  line: number;
}

export interface ParseWarning {
  file: string;
  line: number;
  code: string;
  message: string;
}

export interface AsfData {
  fileName: string;
  version: string;
  name: string;
  units: AsfUnits;
  documentation: string;
  root: AsfRoot;
  /** Bones in the order the file lists them in `:bonedata`. */
  bones: AsfBone[];
  warnings: ParseWarning[];
}

/** Where one bone's values sit in a motion frame. */
export interface ChannelGroup {
  /** 'root' or a bone name. */
  bone: string;
  /** Index into AsfData.bones, or -1 for the root. */
  boneIndex: number;
  dof: Dof[];
  /** Offset of the first value of this group within a frame. */
  offset: number;
}

export interface AmcData {
  fileName: string;
  /** Frames in file order. */
  frameCount: number;
  /** Values per frame (sum of all groups' dof counts). */
  channelCount: number;
  /**
   * frames x channels, row-major: frame f, channel c at data[f * channelCount + c].
   * Rotations in radians, translations in file units.
   */
  data: Float32Array;
  /** The frame number written in the file for each frame (CMU: index + 1). */
  frameNumbers: Int32Array;
  /** Root first, then bones in ASF order (bones without dofs are omitted). */
  layout: ChannelGroup[];
  /** Frames per second. Acclaim files do not store it; CMU captures at 120 Hz. */
  frameRate: number;
  warnings: ParseWarning[];
}
