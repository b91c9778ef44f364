// Public face of the renderer. Importing it registers the built-in view modes.
// Others add modes from their own modules (src/render/anatomy-*.ts, src/render/muscle-*.ts):
//   registerLayer({ id: 'anatomy-bones', create: (ctx) => ... });
//   registerViewMode({ id: 'anatomy', label: 'Anatomy', layers: ['anatomy-bones'], order: 30 });

import { registerLayer, registerViewMode } from './layers';
import { markersLayer } from './markers-layer';
import { skeletonLayer } from './skeleton-layer';

registerLayer(markersLayer);
registerLayer(skeletonLayer);
registerViewMode({ id: 'markers', label: 'Markers', layers: ['markers'], order: 10 });
registerViewMode({ id: 'skeleton', label: 'Skeleton', layers: ['skeleton'], order: 20 });

export * from './layers';
export { FigureView } from './figure';
export { Stage, type StageOptions } from './stage';
export { CameraRig, FOLLOW_TAU, CAMERA_PRESETS, isCameraPreset, type CameraPreset, type Orbit, type Subject } from './camera-rig';
export { figureColor, FIGURE_COLORS, BACKGROUND } from './palette';
