// Shapes of the muscle catalogue (src/muscles/catalogue.json, written by scripts/build-muscles.ts) and of
// the resolved, both-sided system the evaluator runs on. Plain data and typed arrays only: a system
// goes to a worker by structured clone.
//
// Units: the catalogue is in metres and cm3. A system is in the units of the world points it is fed
// (the pose's units): `createMuscleSystem` measures the subject's size from a rest set of world points
// and scales lengths by k and volumes by k^3 (see system.ts).

export type MuscleModel = 'fusiform' | 'multiBelly' | 'multiAttachment';
export type Side = 'r' | 'l';
export type Region = 'upper' | 'lower';

/** A point fixed in an OpenSim body frame (metres; X anterior, Y superior, Z right). */
export interface CataloguePoint {
  /** arm26 or gait2392 body: base, r_humerus, r_ulna_radius_hand, pelvis, femur_r, tibia_r, calcn_r. */
  body: string;
  /** The bone the point rides on: thorax, clavicle, scapula, humerus, ulna, radius, pelvis, femur, tibia, calcaneus. */
  segment: string;
  at: [number, number, number];
  /** Where the number comes from (table and line). */
  src: string;
}

export interface CatalogueElement {
  /** snake_case without the side: biceps_brachii_long, deltoid_acromial_2. */
  name: string;
  source: string;
  /** Origin, via points, insertion (>= 2). Cone chains: origin, rib points, insertion. */
  path: CataloguePoint[];
  /** Fusiform: the joint of the first attachment's bone (x = z x (joint - first attachment)). */
  joint?: CataloguePoint;
  /** Fusiform: a point whose direction from the first attachment is its bone's anterior axis (fallback). */
  xHint?: CataloguePoint;
  /** Multi-attachment: the joint the muscle crosses and its parent joint; x = z x (b - a). */
  axisRef?: [CataloguePoint, CataloguePoint];
  volume_cm3: number;
  volumeSrc: string;
  /** a / b of the belly (fusiform, multi-belly). */
  ratio?: number;
  /** Free tendon lengths at the origin and insertion, metres (fusiform, multi-belly). */
  tendons_m?: [number, number];
  tendonSrc?: string;
  /** Path length in the source model's default pose, metres. */
  restLength_m: number;
}

export interface CatalogueMuscle {
  name: string;
  region: Region;
  model: MuscleModel;
  shape: string;
  /** Multi-belly: in fan order (each belly's neighbours are the adjacent entries). */
  elements: CatalogueElement[];
}

export interface CatalogueFile {
  format: 'sinew-muscle-catalogue';
  version: 1;
  units: { length: 'm'; volume: 'cm3' };
  muscles: CatalogueMuscle[];
  [extra: string]: unknown;
}

/** A landmark the caller must place in world space each frame (input order = this order). */
export interface MuscleLandmark {
  /** Body name for this side (left bodies: l_humerus, femur_l, ...; shared bodies keep their name). */
  body: string;
  segment: string;
  side: Side | 'mid';
  /** Metres, in the body frame of this side (left points mirrored: z -> -z). */
  x: number;
  y: number;
  z: number;
}

/** Integer codes so the per-frame loop switches on numbers. */
export const MODEL_CODE: Record<MuscleModel, number> = { fusiform: 0, multiBelly: 1, multiAttachment: 2 };

/**
 * Per-element integer fields, ELEMENT_INT_STRIDE per element in `MuscleSystem.elementInts`.
 * Landmark indices point into the world-point input (3 floats each).
 */
export const EI = {
  model: 0,
  /** Start of this element's path in `pathLandmarks`. */
  pathStart: 1,
  pathCount: 2,
  /** Fusiform: joint / anterior hint; multi-attachment: axis reference a / b; else -1. */
  ref0: 3,
  ref1: 4,
  /** Multi-belly neighbours (element indices), -1 at the ends of the fan. */
  prev: 5,
  next: 6,
  /** Index of the owning muscle in `muscles`. */
  muscle: 7,
} as const;
export const ELEMENT_INT_STRIDE = 8;

/** Per-element float fields, ELEMENT_FLOAT_STRIDE per element in `MuscleSystem.elementFloats`. */
export const EF = {
  /** Rest volume in system units^3. */
  volume: 0,
  ratio: 1,
  tendon0: 2,
  tendon1: 3,
  restLength: 4,
  /** Belly length at rest = restLength - tendons (or restLength for cone chains). */
  restBelly: 5,
  /** Tendon cord radius (constant). */
  tendonRadius: 6,
  /** Size scale k of the subject relative to the source model. */
  scale: 7,
} as const;
export const ELEMENT_FLOAT_STRIDE = 8;

/**
 * Per-element outputs of one evaluation, METRIC_STRIDE floats per element in `MuscleFrame.metrics`.
 * Radii: ellipsoid semi-axes [a, b, c] as in the paper (before the tessellation correction); cone
 * chains report [r, r, L/2] with r the base radius.
 */
export const MX = {
  pathLength: 0,
  bellyLength: 1,
  a: 2,
  b: 3,
  c: 4,
  /** Signed-tetrahedron volume of the generated belly mesh (only when measured, else NaN). */
  volume: 5,
  /** pathLength / restLength - 1. */
  strain: 6,
  /** 1 when the belly length hit the lower clamp this frame. */
  clamped: 7,
} as const;
export const METRIC_STRIDE = 8;

/** Vertex / index ranges of every element in the packed buffers (see layout.ts). */
export interface MuscleLayout {
  vertexCount: number;
  indexCount: number;
  /** Indices [0, muscleIndexCount) are bellies and cones; [muscleIndexCount, indexCount) tendons. */
  muscleIndexCount: number;
  /** RANGE_STRIDE ints per element: see RG. */
  ranges: Int32Array;
  /** Triangle list, constant for the life of the system (generated once). */
  indices: Uint32Array;
}

export const RG = {
  bellyVertexStart: 0,
  bellyVertexCount: 1,
  bellyIndexStart: 2,
  bellyIndexCount: 3,
  /** Tendon at the origin / insertion; count 0 when the element has none. */
  tendon0VertexStart: 4,
  tendon0VertexCount: 5,
  tendon1VertexStart: 6,
  tendon1VertexCount: 7,
  tendon0IndexStart: 8,
  tendon1IndexStart: 9,
  /** Triangle index count of one tendon cord (same for every cord). */
  tendonIndexCount: 10,
  /** Cone chains: number of rings (incl. the base ring, excl. the apex). */
  rings: 11,
} as const;
export const RANGE_STRIDE = 12;

export interface MuscleElementInfo {
  /** Output name with side: biceps_brachii_long_r. */
  name: string;
  muscle: string;
  side: Side;
  region: Region;
  model: MuscleModel;
}

/** The resolved, both-sided system: everything the evaluator needs, structured-cloneable. */
export interface MuscleSystem {
  elements: MuscleElementInfo[];
  muscles: Array<{ name: string; side: Side; region: Region; model: MuscleModel; elements: number[] }>;
  landmarks: MuscleLandmark[];
  elementInts: Int32Array;
  elementFloats: Float64Array;
  /** Landmark index of every path point, elements concatenated. */
  pathLandmarks: Int32Array;
  layout: MuscleLayout;
  /** Largest path point count of any element (sizes the evaluator's scratch). */
  maxPathPoints: number;
}

/**
 * Normals are stored as normalized int16 (value / NORMAL_SCALE), half the bytes of float32: the
 * buffers are uploaded to the GPU every frame, and a normal needs no more than 1/32767 precision.
 */
export const NORMAL_SCALE = 32767;

/** One evaluation's outputs. Allocate with createMuscleFrame(), reuse every frame. */
export interface MuscleFrame {
  /** 3 floats per vertex (the system's units). */
  positions: Float32Array;
  /** 3 normalized int16 per vertex (unit normal x NORMAL_SCALE). */
  normals: Int16Array;
  metrics: Float32Array;
}
