// The library entry, built to dist/sinew-player.js (vite.config.ts). A page anywhere imports it:
//
//   <script type="module" src="https://your.host/sinew/sinew-player.js"></script>
//   <sinew-player asf="..." amc="..." controls loop autoplay></sinew-player>
//
// Importing defines <sinew-player>. Everything heavy it needs later (the anatomy asset, the muscle
// worker, ffmpeg.wasm for recordings) is fetched relative to this module's URL, on first use, so
// host dist/ as a whole (sinew-player.js with assets/ and anatomy/ beside it). Pages that script the
// element can import the class and its types from here too.

export { SinewPlayer, TAG_NAME } from './sinew-player';
// For pages that add a view mode of their own (src/render/layers.ts describes layers and modes).
export { registerLayer, registerViewMode, type LayerKind, type ViewMode, type FigureLayer, type FigureLayerContext } from '../render';
export type {
  ClipInput,
  SourceInput,
  SinewErrorDetail,
  FigureInfo,
  LoadOptions,
  LoadEventDetail,
  PlayerRecordOptions,
  RecordProgressDetail,
  LoopRange,
} from './sinew-player';
export type { LoadProgressDetail } from './features/loading';
