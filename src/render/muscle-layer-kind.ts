// The 'muscles' layer kind for the player's view modes (see layers.ts): per figure, fit the anatomy
// to its skeleton, bind the muscle catalogue to the fit's landmarks and show a MuscleLayer whose
// meshes the muscle worker rebuilds every frame.
//
//   registerMuscleViews();   // 'muscles' (skeleton + muscles) and 'muscles-only' view modes
//
// The anatomy asset is fetched once per page (same file the bone layer uses) unless a `fit` source is
// given, e.g. one that shares the bone layer's fit of the figure.
import { decodeAnatomyAsset, type AnatomyAsset } from '../anatomy/asset';
import { fitAnatomy, type AnatomyFit } from '../anatomy/fit';
import catalogue from '../muscles/catalogue.json';
import { bindMuscles } from '../muscles/anatomy-binding';
import type { MuscleClientOptions } from '../workers/muscle-client';
import { registerLayer, registerViewMode, type FigureLayerContext, type LayerKind } from './layers';
import { MuscleLayer, type MuscleLayerOptions } from './muscle-layer';
import type { MuscleColorMode } from './muscle-colors';

export interface MuscleLayerKindOptions {
  /** The figure's anatomy fit; default: fit the bundled asset (fetched once) to ctx.skeleton. */
  fit?: (ctx: FigureLayerContext) => Promise<AnatomyFit>;
  /** URL of the anatomy asset for the default fit (relative to the page). */
  assetUrl?: string;
  client?: MuscleClientOptions;
  colorMode?: MuscleColorMode;
  /** Called with each figure's layer once built (e.g. to wire colour-mode or filter controls). */
  onCreate?: (layer: MuscleLayer, ctx: FigureLayerContext) => void;
}

let assetPromise: Promise<AnatomyAsset> | null = null;

function loadAsset(url: string): Promise<AnatomyAsset> {
  if (!assetPromise) {
    assetPromise = fetch(url)
      .then((r) => {
        if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
        return r.arrayBuffer();
      })
      .then((b) => decodeAnatomyAsset(b, url));
    assetPromise.catch(() => {
      assetPromise = null; // let a later figure try again
    });
  }
  return assetPromise;
}

export function muscleLayerKind(options: MuscleLayerKindOptions = {}): LayerKind {
  const assetUrl = options.assetUrl ?? 'anatomy/sinew-bones.bin';
  const getFit =
    options.fit ??
    (async (ctx: FigureLayerContext): Promise<AnatomyFit> => {
      const fit = fitAnatomy(ctx.skeleton, await loadAsset(assetUrl), 'meters');
      if (!fit.supported) throw new Error(fit.reason);
      return fit;
    });
  return {
    id: 'muscles',
    async create(ctx) {
      const fit = await getFit(ctx);
      const binding = bindMuscles(catalogue, fit, ctx.rest);
      const layerOptions: MuscleLayerOptions = { catalogue, system: binding.system, place: binding.place, rest: ctx.rest };
      if (options.client) layerOptions.client = options.client;
      if (options.colorMode) layerOptions.colorMode = options.colorMode;
      const layer = new MuscleLayer(layerOptions);
      // The worker answers asynchronously: draw again when a frame lands.
      const onframe = layer.client.onframe;
      layer.client.onframe = (frame, id, tag) => {
        onframe?.(frame, id, tag);
        ctx.invalidate();
      };
      options.onCreate?.(layer, ctx);
      return layer;
    },
  };
}

/** Registers the 'muscles' layer kind and its two view modes. */
export function registerMuscleViews(options: MuscleLayerKindOptions = {}): void {
  registerLayer(muscleLayerKind(options));
  registerViewMode({ id: 'muscles', label: 'Skeleton + muscles', layers: ['skeleton', 'muscles'], order: 40 });
  registerViewMode({ id: 'muscles-only', label: 'Muscles', layers: ['muscles'], order: 41 });
}
