// The 'muscles' layer kind for the player's view modes (see layers.ts): per figure, fit the MyoSuite
// body model to its skeleton (every body placed per frame: src/anatomy/body-pose.ts), build the
// figure's muscle system and show a MuscleLayer whose rings the muscle worker computes every frame.
//
//   registerMuscleViews();   // 'muscles' (anatomical bones + muscles) and 'muscles-only' view modes
//   onMuscleLayer((layer, ctx) => ...)   // every muscle layer as it is built (the player's muscle
//                                        // feature wires colour mode, filter and the clip track here)
import type { AnatomyAsset } from '../anatomy/asset.ts';
import type { BodyFit } from '../anatomy/body-fit.ts';
import type { BodyModel } from '../anatomy/body-model.ts';
import { sharedBodyPose } from '../anatomy/body-pose.ts';
import type { BonesHeader } from '../anatomy/types.ts';
import type { Pose, Skeleton } from '../kinematics/types.ts';
import { boneFieldOfAsync } from '../muscles/bone-field.ts';
import { createMuscleSystem, type MuscleSystem } from '../muscles/muscle-system.ts';
import type { MuscleClientOptions } from '../workers/muscle-client.ts';
import { ANATOMY_LAYER_ID, bodyFitFor as anatomyBodyFitFor, loadBonesAsset } from './anatomy-layer.ts';
import { bodyModelAssets, DEFAULT_BODY_MODEL_URL } from './assets.ts';
import { type FigureLayerContext, type LayerKind, registerLayer, registerViewMode } from './layers.ts';
import type { MuscleColorMode } from './muscle-colors.ts';
import { type BodyPlacer, MuscleLayer, type MuscleLayerOptions } from './muscle-layer.ts';

export const MUSCLE_LAYER_ID = 'muscles';

export interface MuscleLayerKindOptions {
  /** URL of the body model (default DEFAULT_BODY_MODEL_URL). */
  modelUrl?: string;
  client?: MuscleClientOptions;
  colorMode?: MuscleColorMode;
  /** Called with each figure's layer once built (e.g. to wire colour-mode or filter controls). */
  onCreate?: (layer: MuscleLayer, ctx: FigureLayerContext) => void;
}

type MuscleLayerListener = (layer: MuscleLayer, ctx: FigureLayerContext) => void;
const listeners = new Set<MuscleLayerListener>();
/** Built layers by figure root (a disposed figure's entry goes with its root). */
const byRoot = new WeakMap<object, MuscleLayer>();

/** Called for every muscle layer built from now on (any player, any figure); returns an unsubscribe. */
export function onMuscleLayer(listener: MuscleLayerListener): () => void {
  listeners.add(listener);
  return () => listeners.delete(listener);
}

/** The muscle layer built for a figure (by its FigureView root), if any and not disposed. */
export function muscleLayerOf(root: object): MuscleLayer | null {
  const layer = byRoot.get(root);
  return layer && !layer.isDisposed ? layer : null;
}

/** Fetches and checks the body model once per URL per page (a failed fetch may be retried later). */
export function loadBodyModelAsset(url: string = DEFAULT_BODY_MODEL_URL): Promise<BodyModel> {
  return bodyModelAssets.load(url);
}

/** The body fit of a skeleton to the model (the bone layer's, made once per pair, metres). */
export function bodyFitFor(skeleton: Skeleton, model: BodyModel): BodyFit {
  const fit = anatomyBodyFitFor(skeleton, model);
  if (!fit.supported) throw new Error(fit.reason);
  return fit;
}

/** The layer's placer: the figure's body pose for a pose (shared with its bones), copied into the muscle input. */
export function bodyPlacer(fit: BodyFit): BodyPlacer {
  return (pose, out) => out.set(sharedBodyPose(fit, pose).matrices);
}

/**
 * The bone meshes the muscles lie on (the bone layer's asset, fetched once per page), or null when
 * they cannot be had: the muscles are then drawn round, through the bones.
 */
export function loadMuscleBones(url?: string): Promise<AnatomyAsset<BonesHeader> | null> {
  return loadBonesAsset(url).catch(() => null);
}

/** One turn of the event loop (a message task, so the page can draw and take input in between). */
function nextTask(): Promise<void> {
  return new Promise((resolve) => {
    const channel = new MessageChannel();
    channel.port1.onmessage = () => {
      channel.port1.close();
      resolve();
    };
    channel.port2.postMessage(null);
  });
}

/**
 * Work between two yields to the page: under the 50 ms that makes a task a "long task" (W3C Long
 * Tasks API), the point at which input feels delayed.
 */
const SLICE_MS = 40;

/**
 * A pause for boneFieldOfAsync that yields only once SLICE_MS of work has run since the last yield.
 * Yielding after every body let the page draw between each of them: with three players on a
 * software-rendered page a drawn frame costs more than a body's grid, and their muscles came tens of
 * seconds late.
 */
function slicedPause(): () => Promise<void> {
  let since = performance.now();
  return async () => {
    if (performance.now() - since < SLICE_MS) return;
    await nextTask();
    since = performance.now();
  };
}

/** The systems built: per body fit, rest pose and bones asset (NO_BONES: without), a figure's one. */
const systems = new WeakMap<BodyFit, WeakMap<Pose, WeakMap<object, Promise<MuscleSystem>>>>();
const NO_BONES = {};

/**
 * The system of a fitted figure, sized by its rest body pose; with the bones, its bellies lie on them.
 * Built once per figure (fit, rest pose and bones) and shared by the muscle and skin layers (neither
 * changes nor frees it; it goes with the figure's rest pose). The bones' field (0.6 to 1 s of work
 * once per page) is built a few bodies per task, so the page never freezes for it (its longest step,
 * the torso, about 0.16 s on the 2-core test machine).
 */
export function muscleSystemFor(
  fit: BodyFit,
  rest: Pose,
  bones?: AnatomyAsset<BonesHeader> | null,
): Promise<MuscleSystem> {
  let byRest = systems.get(fit);
  if (!byRest) systems.set(fit, (byRest = new WeakMap()));
  let byBones = byRest.get(rest);
  if (!byBones) byRest.set(rest, (byBones = new WeakMap()));
  const key = bones ?? NO_BONES;
  let system = byBones.get(key);
  if (!system) {
    system = buildMuscleSystem(fit, rest, bones);
    byBones.set(key, system);
    // A failed build is not kept: the next layer tries again.
    system.catch(() => byBones.delete(key));
  }
  return system;
}

async function buildMuscleSystem(
  fit: BodyFit,
  rest: Pose,
  bones: AnatomyAsset<BonesHeader> | null | undefined,
): Promise<MuscleSystem> {
  const field = bones ? await boneFieldOfAsync(fit.model, bones, slicedPause()) : undefined;
  return createMuscleSystem(fit.model, sharedBodyPose(fit, rest).scales, field);
}

export function muscleLayerKind(options: MuscleLayerKindOptions = {}): LayerKind {
  return {
    id: MUSCLE_LAYER_ID,
    async create(ctx) {
      const [model, bones] = await Promise.all([loadBodyModelAsset(options.modelUrl), loadMuscleBones()]);
      const fit = bodyFitFor(ctx.skeleton, model);
      const layerOptions: MuscleLayerOptions = {
        system: await muscleSystemFor(fit, ctx.rest, bones),
        place: bodyPlacer(fit),
        rest: ctx.rest,
      };
      if (options.client) layerOptions.client = options.client;
      if (options.colorMode) layerOptions.colorMode = options.colorMode;
      const layer = new MuscleLayer(layerOptions);
      // The worker answers asynchronously: draw again when a frame lands.
      const onframe = layer.client.onframe;
      layer.client.onframe = (frame, id, tag) => {
        onframe?.(frame, id, tag);
        ctx.invalidate();
      };
      byRoot.set(ctx.root, layer);
      options.onCreate?.(layer, ctx);
      for (const listener of listeners) listener(layer, ctx);
      return layer;
    },
  };
}

/** Registers the 'muscles' layer kind and its two view modes. */
export function registerMuscleViews(options: MuscleLayerKindOptions = {}): void {
  registerLayer(muscleLayerKind(options));
  registerViewMode({
    id: 'muscles',
    label: 'Skeleton + muscles',
    layers: [ANATOMY_LAYER_ID, MUSCLE_LAYER_ID],
    order: 40,
  });
  registerViewMode({ id: 'muscles-only', label: 'Muscles', layers: [MUSCLE_LAYER_ID], order: 41 });
}
