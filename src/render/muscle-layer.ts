// The muscles of one figure as three.js objects over the packed muscle buffers (src/muscles/layout.ts):
// ONE BufferGeometry holding every belly, cone and tendon of the catalogue (both sides), drawn as two
// groups (bellies with a muscle material, tendons with a paler one), so the whole catalogue costs two
// draw calls. Per-muscle colours live in a one-row float texture (one texel per element) that the
// muscle material reads through a constant per-vertex element id: a colour change uploads a few
// hundred bytes, not a colour per vertex. The index buffer is constant; per frame the positions and
// normals come from the muscle worker (or its main-thread fallback) and are attached to the existing
// attributes without copying (the returned Float32Array becomes the attribute's array; three.js
// uploads it on the next render). While the worker is busy the last finished frame stays on screen.
//
// Colour by state: off (anatomical red), length relative to rest (strain), shortening velocity
// (concentric / eccentric); see muscle-colors.ts. Visibility filters (side, region, single muscles)
// rebuild the draw groups from runs of visible elements (only when the filter changes).
//
// Units: metres (the player's), like every Pose the layer sees.
import {
  BufferAttribute,
  BufferGeometry,
  DataTexture,
  FloatType,
  Group,
  LinearSRGBColorSpace,
  Mesh,
  MeshStandardMaterial,
  NearestFilter,
  RGBAFormat,
  type Intersection,
  type Raycaster,
} from 'three';
import type { Pose } from '../kinematics/types';
import { createMuscleSystem, landmarksOf, type MuscleSystemOptions } from '../muscles/system';
import { EF, ELEMENT_FLOAT_STRIDE, METRIC_STRIDE, MX, RANGE_STRIDE, RG, type MuscleFrame, type MuscleLandmark, type MuscleSystem } from '../muscles/types';
import { MuscleClient, type MuscleClientOptions } from '../workers/muscle-client';
import type { FigureLayer } from './layers';
import {
  LENGTH_SCALE,
  MUSCLE_RED,
  TENDON_COLOR,
  VELOCITY_SCALE,
  hexToLinear,
  muscleStateColor,
  scaleStops,
  type MuscleColorMode,
} from './muscle-colors';

/** Places the system's landmarks for a pose: 3 floats per landmark (system order), metres. */
export type LandmarkPlacer = (pose: Pose, out: Float32Array) => void;

export interface MuscleLayerOptions {
  /** The catalogue (parsed src/muscles/catalogue.json). */
  catalogue: unknown;
  /** A system already built from this catalogue for this subject (e.g. by bindMuscles); else built here. */
  system?: MuscleSystem;
  /** Landmarks in world space for a pose (the anatomy fit's landmark set). Gets `landmarksOf(catalogue)` order. */
  place: LandmarkPlacer;
  /** The figure's rest pose (metres): sizes the muscles to the subject. */
  rest: Pose;
  colorMode?: MuscleColorMode;
  /** Worker options (default: a module Worker with main-thread fallback). */
  client?: MuscleClientOptions;
  /** Catalogue sides to build (default both). */
  sides?: MuscleSystemOptions['sides'];
}

export interface MusclePick {
  /** Element index in the system. */
  element: number;
  /** Output name with side, e.g. biceps_brachii_long_r. */
  name: string;
  muscle: string;
  /** Current path length (metres) and strain relative to rest. */
  length: number;
  strain: number;
  tendon: boolean;
  point: Intersection['point'];
}

export interface MuscleFilter {
  left?: boolean;
  right?: boolean;
  upper?: boolean;
  lower?: boolean;
  /** Optional per-element override, e.g. (name) => name.startsWith('biceps'). */
  only?: (name: string) => boolean;
}

/** Velocities between results further apart than this (s) or going back in time are not computed. */
const MAX_VELOCITY_DT = 0.25;

/** Landmarks the layer's system will ask its placer for, in order (build the landmark set from these). */
export function muscleLandmarks(catalogue: unknown, sides?: MuscleSystemOptions['sides']): MuscleLandmark[] {
  return landmarksOf(catalogue, sides ? { sides } : {});
}

export class MuscleLayer implements FigureLayer {
  readonly object = new Group();
  readonly system: MuscleSystem;
  readonly client: MuscleClient;
  readonly mesh: Mesh;
  private readonly geometry = new BufferGeometry();
  private readonly position: BufferAttribute;
  private readonly normal: BufferAttribute;
  /** One texel per element: linear RGB of its belly (alpha unused). */
  readonly colorTexture: DataTexture;
  private readonly muscleMaterial: MeshStandardMaterial;
  private readonly tendonMaterial: MeshStandardMaterial;
  private readonly world: Float32Array;
  private readonly place: LandmarkPlacer;
  private mode: MuscleColorMode;
  /** Per element: wanted colour (linear RGB), current shortening velocity. */
  private readonly wanted: Float32Array;
  private readonly velocity: Float32Array;
  private readonly lastLength: Float32Array;
  private lastTime = Number.NaN;
  private readonly red = new Float32Array(3);
  private readonly lengthStops = scaleStops(LENGTH_SCALE);
  private readonly velocityStops = scaleStops(VELOCITY_SCALE);
  private readonly visible: Uint8Array;
  /** Triangle -> element, for picking. */
  private readonly triangleElement: Int32Array;
  private frameCount = 0;
  private disposed = false;

  constructor(options: MuscleLayerOptions) {
    this.place = options.place;
    const landmarks = options.system ? options.system.landmarks : muscleLandmarks(options.catalogue, options.sides);
    const restWorld = new Float32Array(landmarks.length * 3);
    options.place(options.rest, restWorld);
    this.system = options.system ?? createMuscleSystem(options.catalogue, { rest: restWorld, ...(options.sides ? { sides: options.sides } : {}) });
    const { layout } = this.system;
    const n = this.system.elements.length;
    this.world = new Float32Array(landmarks.length * 3);
    this.wanted = new Float32Array(n * 3);
    this.velocity = new Float32Array(n);
    this.lastLength = new Float32Array(n).fill(Number.NaN);
    this.visible = new Uint8Array(n).fill(1);
    hexToLinear(MUSCLE_RED, this.red, 0);
    this.mode = options.colorMode ?? 'off';

    this.position = new BufferAttribute(new Float32Array(layout.vertexCount * 3), 3);
    this.normal = new BufferAttribute(new Int16Array(layout.vertexCount * 3), 3, true);
    const elementId = new Float32Array(layout.vertexCount);
    for (let e = 0; e < n; e++) {
      const start = layout.ranges[e * RANGE_STRIDE + RG.bellyVertexStart];
      elementId.fill(e, start, start + layout.ranges[e * RANGE_STRIDE + RG.bellyVertexCount]);
    }
    this.geometry.setAttribute('position', this.position);
    this.geometry.setAttribute('normal', this.normal);
    this.geometry.setAttribute('muscleId', new BufferAttribute(elementId, 1));
    this.geometry.setIndex(new BufferAttribute(layout.indices, 1));
    this.colorTexture = new DataTexture(new Float32Array(n * 4).fill(1), n, 1, RGBAFormat, FloatType);
    this.colorTexture.minFilter = this.colorTexture.magFilter = NearestFilter;
    this.colorTexture.colorSpace = LinearSRGBColorSpace;
    this.colorTexture.needsUpdate = true;
    this.muscleMaterial = new MeshStandardMaterial({ color: 0xffffff, roughness: 0.62, metalness: 0 });
    const colors = this.colorTexture;
    this.muscleMaterial.onBeforeCompile = (shader) => {
      shader.uniforms.muscleColors = { value: colors };
      shader.vertexShader = shader.vertexShader
        .replace('#include <common>', `#include <common>\nattribute float muscleId;\nuniform sampler2D muscleColors;\nvarying vec3 vMuscleColor;`)
        .replace('#include <begin_vertex>', `#include <begin_vertex>\nvMuscleColor = texture2D(muscleColors, vec2((muscleId + 0.5) / ${n.toFixed(1)}, 0.5)).rgb;`);
      shader.fragmentShader = shader.fragmentShader
        .replace('#include <common>', `#include <common>\nvarying vec3 vMuscleColor;`)
        .replace('#include <color_fragment>', `#include <color_fragment>\ndiffuseColor.rgb *= vMuscleColor;`);
    };
    this.muscleMaterial.customProgramCacheKey = () => `sinew-muscle-${n}`;
    this.tendonMaterial = new MeshStandardMaterial({ color: TENDON_COLOR, roughness: 0.38, metalness: 0 });
    this.mesh = new Mesh(this.geometry, [this.muscleMaterial, this.tendonMaterial]);
    this.mesh.name = 'muscles';
    // The vertices move every frame: a bounding sphere computed once would be stale.
    this.mesh.frustumCulled = false;
    this.mesh.visible = false; // until the first frame arrives
    this.object.add(this.mesh);
    this.object.name = 'muscle-layer';

    this.triangleElement = new Int32Array(layout.indexCount / 3);
    for (let e = 0; e < n; e++) {
      const o = e * RANGE_STRIDE;
      this.triangleElement.fill(e, layout.ranges[o + RG.bellyIndexStart] / 3, (layout.ranges[o + RG.bellyIndexStart] + layout.ranges[o + RG.bellyIndexCount]) / 3);
      for (const k of [RG.tendon0IndexStart, RG.tendon1IndexStart]) {
        const s = layout.ranges[o + k];
        if (s >= 0) this.triangleElement.fill(e, s / 3, (s + layout.ranges[o + RG.tendonIndexCount]) / 3);
      }
    }
    this.rebuildGroups();

    this.client = new MuscleClient(this.system, options.client);
    this.client.onframe = (frame, _id, tag) => this.attach(frame, tag);
    // First frame: the rest pose, so something sensible shows before the first update.
    this.client.generate(restWorld, Number.NaN);
  }

  /**
   * Places the landmarks for `pose` and asks the worker for the muscles. Never waits for it.
   * `timeSeconds` (clip time) times the shortening velocity; without it the wall clock does.
   */
  update(pose: Pose, timeSeconds?: number): void {
    if (this.disposed) return;
    this.place(pose, this.world);
    this.client.generate(this.world, timeSeconds ?? (typeof performance !== 'undefined' ? performance.now() / 1000 : Number.NaN));
  }

  get colorMode(): MuscleColorMode {
    return this.mode;
  }

  setColorMode(mode: MuscleColorMode): void {
    this.mode = mode;
    const latest = this.client.latest;
    if (latest) this.recolor(latest);
  }

  /** Shows only the elements the filter accepts (missing sides/regions default to shown). */
  setFilter(filter: MuscleFilter): void {
    this.system.elements.forEach((e, i) => {
      const sideOk = e.side === 'r' ? filter.right !== false : filter.left !== false;
      const regionOk = e.region === 'upper' ? filter.upper !== false : filter.lower !== false;
      this.visible[i] = sideOk && regionOk && (filter.only ? filter.only(e.name) : true) ? 1 : 0;
    });
    this.rebuildGroups();
  }

  /** Linear RGB of element e's belly as currently shown, into out[o..o+2]. */
  elementColor(e: number, out: Float32Array | number[], o = 0): void {
    const data = this.colorTexture.image.data as Float32Array;
    out[o] = data[4 * e];
    out[o + 1] = data[4 * e + 1];
    out[o + 2] = data[4 * e + 2];
  }

  /** The latest metrics (METRIC_STRIDE floats per element, see src/muscles/types.ts MX), or null. */
  get metrics(): Float32Array | null {
    return this.client.latest?.metrics ?? null;
  }

  /** Shortening velocity of element e in rest lengths per second (0 until two timed frames). */
  shorteningVelocity(element: number): number {
    return this.velocity[element];
  }

  /** The visible muscle under the ray, or null. */
  pick(raycaster: Raycaster): MusclePick | null {
    if (!this.mesh.visible || !this.object.visible) return null;
    this.geometry.computeBoundingSphere();
    const hits = raycaster.intersectObject(this.mesh, false);
    for (const hit of hits) {
      if (hit.faceIndex === undefined || hit.faceIndex === null) continue;
      const e = this.triangleElement[hit.faceIndex];
      if (!this.visible[e]) continue;
      const m = this.client.latest!.metrics;
      const info = this.system.elements[e];
      return {
        element: e,
        name: info.name,
        muscle: info.muscle,
        length: m[e * METRIC_STRIDE + MX.pathLength],
        strain: m[e * METRIC_STRIDE + MX.strain],
        tendon: hit.faceIndex * 3 >= this.system.layout.muscleIndexCount,
        point: hit.point,
      };
    }
    return null;
  }

  dispose(): void {
    this.disposed = true;
    this.client.dispose();
    this.geometry.dispose();
    this.colorTexture.dispose();
    this.muscleMaterial.dispose();
    this.tendonMaterial.dispose();
  }

  /**
   * A finished frame: hand its arrays to the attributes (no copy) and update state colours. The
   * client's callback calls it; public so a custom driver (or a benchmark) can feed frames.
   */
  attach(frame: MuscleFrame, time: number): void {
    if (this.disposed) return;
    this.position.array = frame.positions;
    this.normal.array = frame.normals;
    this.position.needsUpdate = true;
    this.normal.needsUpdate = true;
    this.updateVelocity(frame.metrics, time);
    this.recolor(frame);
    this.mesh.visible = true;
    this.frameCount++;
  }

  private updateVelocity(metrics: Float32Array, time: number): void {
    const n = this.system.elements.length;
    const dt = time - this.lastTime;
    const ok = Number.isFinite(dt) && dt > 0 && dt <= MAX_VELOCITY_DT;
    for (let e = 0; e < n; e++) {
      const L = metrics[e * METRIC_STRIDE + MX.pathLength];
      const rest = this.system.elementFloats[e * ELEMENT_FLOAT_STRIDE + EF.restLength];
      if (ok && Number.isFinite(this.lastLength[e])) this.velocity[e] = -(L - this.lastLength[e]) / (rest * dt);
      else if (!Number.isFinite(time)) this.velocity[e] = 0;
      this.lastLength[e] = L;
    }
    if (Number.isFinite(time)) this.lastTime = time;
  }

  private recolor(frame: MuscleFrame): void {
    const n = this.system.elements.length;
    const c = this.wanted;
    for (let e = 0; e < n; e++) {
      if (this.mode === 'length') muscleStateColor(LENGTH_SCALE, this.lengthStops, frame.metrics[e * METRIC_STRIDE + MX.strain], c, 3 * e);
      else if (this.mode === 'velocity') muscleStateColor(VELOCITY_SCALE, this.velocityStops, this.velocity[e], c, 3 * e);
      else {
        c[3 * e] = this.red[0];
        c[3 * e + 1] = this.red[1];
        c[3 * e + 2] = this.red[2];
      }
    }
    const data = this.colorTexture.image.data as Float32Array;
    let changed = false;
    for (let e = 0; e < n; e++) {
      for (let k = 0; k < 3; k++) {
        if (data[4 * e + k] !== c[3 * e + k]) {
          data[4 * e + k] = c[3 * e + k];
          changed = true;
        }
      }
    }
    if (changed) this.colorTexture.needsUpdate = true;
  }

  /** Draw groups = runs of consecutive visible elements (bellies with material 0, tendons with 1). */
  private rebuildGroups(): void {
    const g = this.geometry;
    g.clearGroups();
    const { ranges } = this.system.layout;
    const n = this.system.elements.length;
    const addRuns = (startOf: (e: number) => number, countOf: (e: number) => number, material: number): void => {
      let runStart = -1;
      let runEnd = -1;
      for (let e = 0; e <= n; e++) {
        const start = e < n ? startOf(e) : -1;
        // a visible element without this part (a cone has no tendon) does not break a run
        if (e < n && this.visible[e] === 1 && (start < 0 || countOf(e) === 0)) continue;
        const has = e < n && this.visible[e] === 1;
        if (has && runEnd === start) {
          runEnd = start + countOf(e);
          continue;
        }
        if (runStart >= 0) g.addGroup(runStart, runEnd - runStart, material);
        runStart = has ? start : -1;
        runEnd = has ? start + countOf(e) : -1;
      }
    };
    const at = (e: number, field: number): number => ranges[e * RANGE_STRIDE + field];
    addRuns((e) => at(e, RG.bellyIndexStart), (e) => at(e, RG.bellyIndexCount), 0);
    // An element's cords are adjacent (origin then insertion), and elements follow each other.
    addRuns(
      (e) => (at(e, RG.tendon0IndexStart) >= 0 ? at(e, RG.tendon0IndexStart) : at(e, RG.tendon1IndexStart)),
      (e) => ((at(e, RG.tendon0IndexStart) >= 0 ? 1 : 0) + (at(e, RG.tendon1IndexStart) >= 0 ? 1 : 0)) * at(e, RG.tendonIndexCount),
      1,
    );
  }
}

/** Builds the muscle layer of one figure (see MuscleLayerOptions). */
export function createMuscleLayer(options: MuscleLayerOptions): MuscleLayer {
  return new MuscleLayer(options);
}
