// The muscles of one figure: every muscle of the MyoSuite body model, drawn from the per-frame ring
// buffer (src/muscles/shape-layout.ts) that the muscle worker (or its main-thread fallback) computes
// from the figure's body pose. The surfaces are generated on the GPU (muscle-tubes.ts): per frame the
// main thread uploads one float texture of rings, nothing per vertex. While the worker is busy the
// last finished frame stays on screen.
//
// Colour by state: off (anatomical red), length relative to rest (strain), shortening velocity
// (concentric / eccentric); see muscle-colors.ts. Filters (side, region, group, single muscles) pick
// the instances drawn. Picking runs on the CPU against the same rings (src/muscles/tube-pick.ts).
//
// Units: metres (the player's), like every Pose the layer sees.
import { Group, type Intersection, Matrix4, Ray, type Raycaster, Vector3 } from 'three';

import type { Pose } from '../kinematics/types.ts';
import {
  createMuscleEvaluator,
  createMuscleFrame,
  type MuscleEvaluator,
  type MuscleFrame,
} from '../muscles/evaluate.ts';
import type { MuscleInfo } from '../muscles/muscle-set.ts';
import type { MuscleSystem } from '../muscles/muscle-system.ts';
import { METRIC, METRIC_STRIDE } from '../muscles/shape-layout.ts';
import { pickRings, type TubeHit } from '../muscles/tube-pick.ts';
import { MuscleClient, type MuscleClientOptions } from '../workers/muscle-client.ts';
import type { FigureLayer } from './layers.ts';
import {
  hexToLinear,
  LENGTH_SCALE,
  MUSCLE_RED,
  type MuscleColorMode,
  muscleStateColor,
  scaleStops,
  VELOCITY_SCALE,
} from './muscle-colors.ts';
import { muscleLabel } from './muscle-names.ts';
import type { MuscleTrack } from './muscle-series.ts';
import { MuscleTubes } from './muscle-tubes.ts';

/** Writes the figure's body pose for a pose: the body matrices (system.inputLength floats), metres. */
export type BodyPlacer = (pose: Pose, out: Float32Array) => void;

export interface MuscleLayerOptions {
  system: MuscleSystem;
  place: BodyPlacer;
  /** The figure's rest pose (metres): the first frame shown. */
  rest: Pose;
  colorMode?: MuscleColorMode;
  /** Worker options (default: the page's muscle worker with main-thread fallback). */
  client?: MuscleClientOptions;
}

/** pick()'s answer (also the shape the player's picking feature takes: kind, name, label, point). */
export interface MusclePick {
  kind: 'muscle';
  /** Muscle index in the system. */
  element: number;
  /** Sinew name, e.g. BIClong_r (what highlight() takes). */
  name: string;
  /** Tooltip: "Biceps brachii, long head (right) · 31.4 cm" (", tendon" when the ray hit a cord). */
  label: string;
  /** "Biceps brachii, long head (right)". */
  title: string;
  muscle: string;
  group: string;
  side: 'r' | 'l';
  region: MuscleInfo['region'];
  /** Current path length (metres) and strain relative to rest (L / L_rest - 1). */
  length: number;
  strain: number;
  restLength: number;
  tendon: boolean;
  point: Intersection['point'];
  distance: number;
}

export interface MuscleFilter {
  left?: boolean;
  right?: boolean;
  upper?: boolean;
  lower?: boolean;
  trunk?: boolean;
  /** Optional per-muscle test, e.g. (name) => name.startsWith('BIC'). */
  only?: (name: string) => boolean;
}

/**
 * The tag of the rest frame the layer asks for when it is built: no clip time is -Infinity, and as a
 * non-finite time it gives no velocity (updateVelocity).
 */
const REST_TAG = Number.NEGATIVE_INFINITY;
/** Velocities between results further apart than this (s) or going back in time are not computed. */
const MAX_VELOCITY_DT = 0.25;
/** Highlight strength (texel alpha) of the hovered / picked muscle and of the other selected ones. */
const PICKED_GLOW = 1;
const SELECTED_GLOW = 0.55;

export class MuscleLayer implements FigureLayer {
  readonly object = new Group();
  readonly system: MuscleSystem;
  readonly client: MuscleClient;
  private readonly tubes: MuscleTubes;
  private readonly world: Float32Array;
  private readonly place: BodyPlacer;
  private mode: MuscleColorMode;
  private readonly wanted: Float32Array;
  private readonly velocity: Float32Array;
  private readonly lastLength: Float32Array;
  private lastTime = Number.NaN;
  private readonly red = new Float32Array(3);
  private readonly lengthStops = scaleStops(LENGTH_SCALE);
  private readonly velocityStops = scaleStops(VELOCITY_SCALE);
  private readonly visible: Uint8Array;
  private readonly left: Uint8Array;
  private readonly selected: Uint8Array;
  private picked = -1;
  private readonly nameToElement = new Map<string, number>();
  private frameCount = 0;
  /** update() has asked for a pose: the rest frame, if it comes later, is not shown. */
  private posed = false;
  private disposed = false;
  private readonly hit: TubeHit = { muscle: -1, distance: 0, ring: 0, tendon: false };
  private readonly toLocal = new Matrix4();
  private readonly ray = new Ray();
  private readonly origin = new Float64Array(3);
  private readonly direction = new Float64Array(3);
  /** Clip time (s) of the pose passed to update() when the caller gives none (the player's media clock). */
  timeSource: (() => number) | null = null;
  /** The whole clip's lengths (muscle-series.ts): when it covers a frame, velocities come from it. */
  track: MuscleTrack | null = null;
  /** Rebuild on the main thread inside update(), so the next render shows this very pose (recording). */
  synchronous = false;
  private syncEvaluator: MuscleEvaluator | null = null;
  private syncFrame: MuscleFrame | null = null;
  private shown: MuscleFrame | null = null;

  constructor(options: MuscleLayerOptions) {
    this.system = options.system;
    this.place = options.place;
    const n = this.system.elements.length;
    this.system.elements.forEach((e, i) => this.nameToElement.set(e.name.toLowerCase(), i));
    this.world = new Float32Array(this.system.inputLength);
    this.wanted = new Float32Array(n * 4);
    this.velocity = new Float32Array(n);
    this.lastLength = new Float32Array(n).fill(Number.NaN);
    this.visible = new Uint8Array(n).fill(1);
    this.left = Uint8Array.from(this.system.elements, (e) => (e.side === 'l' ? 1 : 0));
    this.selected = new Uint8Array(n);
    hexToLinear(MUSCLE_RED, this.red, 0);
    this.mode = options.colorMode ?? 'off';
    this.tubes = new MuscleTubes(n);
    this.tubes.object.visible = false; // until the first frame arrives
    this.object.add(this.tubes.object);
    this.object.name = 'muscle-layer';
    this.tubes.setShown(this.visible, this.left);
    this.setColorMode(this.mode);

    this.client = new MuscleClient(this.system, options.client);
    this.client.onframe = (frame, _id, tag) => this.attach(frame, tag);
    const restWorld = new Float32Array(this.system.inputLength);
    options.place(options.rest, restWorld);
    this.client.generate(restWorld, REST_TAG);
  }

  /** Places the bodies for `pose` and asks for the muscles; never waits for the worker. */
  update(pose: Pose, timeSeconds?: number): void {
    if (this.disposed) return;
    this.posed = true;
    this.place(pose, this.world);
    const time =
      timeSeconds ??
      (this.timeSource
        ? this.timeSource()
        : typeof performance !== 'undefined'
          ? performance.now() / 1000
          : Number.NaN);
    if (this.synchronous) {
      this.syncEvaluator ??= createMuscleEvaluator(this.system);
      this.syncFrame ??= createMuscleFrame(this.system);
      this.attach(this.syncEvaluator.evaluate(this.world, this.syncFrame), time);
      return;
    }
    this.client.generate(this.world, time);
  }

  /** The body matrices for `pose` (the muscle input, system.inputLength floats), into out. */
  placeInput(pose: Pose, out: Float32Array): Float32Array {
    this.place(pose, out);
    return out;
  }

  get colorMode(): MuscleColorMode {
    return this.mode;
  }

  /**
   * Frames finished so far, the rest frame included (also when it came after a pose was asked for
   * and so was not shown): above 1 once a frame of a pose has landed.
   */
  get framesShown(): number {
    return this.frameCount;
  }

  get isDisposed(): boolean {
    return this.disposed;
  }

  setColorMode(mode: MuscleColorMode): void {
    this.mode = mode;
    // Striations and pale ends belong to the anatomical look; on a state scale they would read as values.
    this.tubes.detail.value = mode === 'off' ? 1 : 0.3;
    this.refreshColors();
  }

  /** Shows only the muscles the filter accepts (missing sides/regions default to shown). */
  setFilter(filter: MuscleFilter): void {
    this.system.elements.forEach((e, i) => {
      const sideOk = e.side === 'r' ? filter.right !== false : filter.left !== false;
      const regionOk = filter[e.region] !== false;
      this.visible[i] = sideOk && regionOk && (filter.only ? filter.only(e.name) : true) ? 1 : 0;
    });
    this.tubes.setShown(this.visible, this.left);
  }

  isVisible(element: number): boolean {
    return this.visible[element] === 1;
  }

  /** Index of a muscle by name (case-insensitive: 'BIClong_r' or 'biclong_r'), or -1. */
  elementIndex(name: string): number {
    return this.nameToElement.get(name.toLowerCase()) ?? -1;
  }

  /** "Biceps brachii, long head (right)". */
  elementLabel(element: number): string {
    return muscleLabel(this.system.elements[element]);
  }

  /** Rest length of muscle e (metres): the path length at optimal fibre length. */
  restLength(element: number): number {
    return this.system.restLengths[element];
  }

  /** The picking feature's highlight: the hovered or clicked muscle (null = none). */
  highlight(name: string | null): void {
    const e = name === null ? -1 : this.elementIndex(name);
    if (e === this.picked) return;
    this.picked = e;
    this.refreshColors();
  }

  /** The selected muscles (e.g. those in the plot), lit softly; replaces the previous selection. */
  setSelection(elements: Iterable<number>): void {
    this.selected.fill(0);
    for (const e of elements) if (e >= 0 && e < this.selected.length) this.selected[e] = 1;
    this.refreshColors();
  }

  /** Linear RGB of muscle e as shown, into out[o..o+2]. */
  elementColor(e: number, out: Float32Array | number[], o = 0): void {
    const data = this.tubes.colors.image.data as Float32Array;
    out[o] = data[4 * e]!;
    out[o + 1] = data[4 * e + 1]!;
    out[o + 2] = data[4 * e + 2]!;
  }

  /** Highlight strength of muscle e as shown (0 none, 1 picked). */
  elementGlow(e: number): number {
    return (this.tubes.colors.image.data as Float32Array)[4 * e + 3];
  }

  /** The latest metrics (METRIC_STRIDE floats per muscle, src/muscles/shape-layout.ts), or null. */
  get metrics(): Float32Array | null {
    return this.shown?.metrics ?? null;
  }

  /** The latest rings (the shape buffer on screen), or null. */
  get rings(): Float32Array | null {
    return this.shown?.rings ?? null;
  }

  currentLength(element: number): number {
    const m = this.metrics;
    return m ? m[element * METRIC_STRIDE + METRIC.length] : Number.NaN;
  }

  /** Shortening velocity of muscle e in rest lengths per second (0 until two timed frames). */
  shorteningVelocity(element: number): number {
    return this.velocity[element];
  }

  /** The visible muscle under the ray, or null (CPU test against the rings on screen). */
  pick(raycaster: Raycaster): MusclePick | null {
    const shown = this.shown;
    if (!shown || !this.object.visible || !this.tubes.object.visible) return null;
    this.object.updateWorldMatrix(true, false);
    this.toLocal.copy(this.object.matrixWorld).invert();
    this.ray.copy(raycaster.ray).applyMatrix4(this.toLocal);
    const scale = this.ray.direction.length();
    this.ray.direction.normalize();
    this.ray.origin.toArray(this.origin);
    this.ray.direction.toArray(this.direction);
    const hit = pickRings(
      shown.rings,
      this.visible,
      this.origin,
      this.direction,
      raycaster.near * scale,
      raycaster.far * scale,
      this.hit,
    );
    if (!hit) return null;
    return this.describe(
      hit,
      shown.metrics,
      this.ray.at(hit.distance, new Vector3()).applyMatrix4(this.object.matrixWorld),
      hit.distance / scale,
    );
  }

  private describe(hit: TubeHit, metrics: Float32Array, point: Vector3, distance: number): MusclePick {
    const e = hit.muscle;
    const info = this.system.elements[e];
    const length = metrics[e * METRIC_STRIDE + METRIC.length];
    const title = muscleLabel(info);
    return {
      kind: 'muscle',
      element: e,
      name: info.name,
      label: `${title}${hit.tendon ? ', tendon' : ''} · ${(length * 100).toFixed(1)} cm`,
      title,
      muscle: info.muscle,
      group: info.group,
      side: info.side,
      region: info.region,
      length,
      strain: metrics[e * METRIC_STRIDE + METRIC.strain],
      restLength: this.restLength(e),
      tendon: hit.tendon,
      point,
      distance,
    };
  }

  dispose(): void {
    this.disposed = true;
    this.client.dispose();
    this.tubes.dispose();
  }

  /**
   * A finished frame: its rings become the texture's data (no copy), state colours follow. The rest
   * frame is dropped once a pose was asked for: the rest pose stands at the figure's origin, not where
   * the bones are, so showing it would draw (and let a click pick) muscles the next frame moves away.
   */
  attach(frame: MuscleFrame, time: number): void {
    if (this.disposed) return;
    this.frameCount++;
    if (time === REST_TAG && this.posed) return;
    this.shown = frame;
    this.tubes.setRings(frame.rings);
    this.updateVelocity(frame.metrics, time);
    this.recolor(frame.metrics);
    this.tubes.object.visible = true;
  }

  private updateVelocity(metrics: Float32Array, time: number): void {
    const n = this.system.elements.length;
    const track = this.track;
    if (track && Number.isFinite(time) && track.covers(time)) {
      // The whole clip is known: a centred difference over neighbouring frames, at any playback rate.
      for (let e = 0; e < n; e++) {
        this.velocity[e] = track.velocityAt(e, time);
        this.lastLength[e] = metrics[e * METRIC_STRIDE + METRIC.length]!;
      }
      this.lastTime = time;
      return;
    }
    const dt = time - this.lastTime;
    const ok = Number.isFinite(dt) && dt > 0 && dt <= MAX_VELOCITY_DT;
    for (let e = 0; e < n; e++) {
      const L = metrics[e * METRIC_STRIDE + METRIC.length];
      if (ok && Number.isFinite(this.lastLength[e]))
        this.velocity[e] = -(L - this.lastLength[e]) / (this.system.restLengths[e] * dt);
      else if (!Number.isFinite(time) || dt !== 0) this.velocity[e] = 0; // no neighbour in time: unknown, shown as none
      this.lastLength[e] = L;
    }
    if (Number.isFinite(time)) this.lastTime = time;
  }

  private refreshColors(): void {
    if (this.shown) this.recolor(this.shown.metrics);
  }

  private recolor(metrics: Float32Array): void {
    const n = this.system.elements.length;
    const c = this.wanted;
    for (let e = 0; e < n; e++) {
      const o = 4 * e;
      if (this.mode === 'length')
        muscleStateColor(LENGTH_SCALE, this.lengthStops, metrics[e * METRIC_STRIDE + METRIC.strain], c, o);
      else if (this.mode === 'velocity') muscleStateColor(VELOCITY_SCALE, this.velocityStops, this.velocity[e], c, o);
      else {
        c[o] = this.red[0]!;
        c[o + 1] = this.red[1]!;
        c[o + 2] = this.red[2]!;
      }
      c[o + 3] = e === this.picked ? PICKED_GLOW : this.selected[e] ? SELECTED_GLOW : 0;
    }
    const data = this.tubes.colors.image.data as Float32Array;
    let changed = false;
    for (let i = 0; i < 4 * n; i++) {
      if (data[i] !== c[i]) {
        data[i] = c[i]!;
        changed = true;
      }
    }
    if (changed) this.tubes.colors.needsUpdate = true;
  }
}

/** Builds the muscle layer of one figure (see MuscleLayerOptions). */
export function createMuscleLayer(options: MuscleLayerOptions): MuscleLayer {
  return new MuscleLayer(options);
}
