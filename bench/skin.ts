// The skin's costs on 60_01 (salsa, 2242 frames), after FK:
//   skin bone dual quaternions   poseDualQuats: what the main thread does per frame for a skin (the
//                                vertex shader does the rest), us/frame
//   skin deform CPU reference    skinPoints over the 13,380 vertices (the CLI's and the tests' path;
//                                the app deforms on the GPU), ms/frame
//   skin deform CPU with bulge   the same with the muscles' bulge (src/skin/bulge.ts displaceBind first)
//   skin bulge values            setBulge from a muscle frame's metrics: what the main thread adds per
//                                frame for the bulge (the vertex shader does the rest), us/frame
//   skin joint pushes            setSkinVolume: the volume correction's pushes from a pose (src/skin/volume.ts),
//                                what the main thread adds per frame for it, us/frame
//   skin fit                     fitSkin once per skeleton and body shape, with the volume binding (the
//                                CLI's and the tests' path), ms
//   skin fit main thread         fitSkin without the volume binding: what the app does on the main thread, ms
//   skin binding (worker)        bindSkin: the volume correction and the bulge, once per fit, in the
//                                skin-binding worker (src/workers/skin-bind-client.ts), ms
//   skin bulge binding           skinBulgeAtRest once per fit (part of the above), ms
//   skin ... heap growth         bytes allocated per frame by the per-frame path (0 = none)
//   frame update / update+render / render submit 2 skeletons (skin | x-ray)   the player in Chromium
//                                (bench/page-frame.ts with the skin view modes): 'x-ray' draws the
//                                skin with the anatomical bones and all muscles
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

import { decodeAnatomyAsset } from '../src/anatomy/asset.ts';
import { loadBodyModel } from '../src/anatomy/body-model-io.ts';
import type { BonesHeader } from '../src/anatomy/types.ts';
import { parseAmc, parseAsf } from '../src/formats/index.ts';
import { buildSkeleton, computePose, createPose } from '../src/kinematics/index.ts';
import {
  bindSkin,
  createSkinMuscles,
  createSkinPose,
  decodeSkinAsset,
  fitSkin,
  keepFrame,
  poseDualQuats,
  setBulge,
  setSkinVolume,
  skinBindInput,
  skinBulgeAtRest,
  updateSkinPose,
} from '../src/skin/index.ts';
import { bench, benchRecords, heapGrowth, timePerCall } from './harness.ts';
import { pageFrameSuite } from './page-frame.ts';

const ROOT = join(import.meta.dirname, '..');
const CMU = join(ROOT, 'tests', 'fixtures', 'cmu');
const asset = decodeSkinAsset(readFileSync(join(ROOT, 'public', 'anatomy', 'sinew-skin.bin')));
const asf = parseAsf(readFileSync(join(CMU, '60', '60.asf'), 'utf8'), '60.asf');
const motion = parseAmc(readFileSync(join(CMU, '60', '60_01.amc'), 'utf8'), asf, '60_01.amc');
const skeleton = buildSkeleton(asf);
const fitted = fitSkin(skeleton, asset);
if (!fitted.supported) throw new Error(fitted.reason);
const fit = fitted;
const n = motion.frameCount;
const poses = Array.from({ length: n }, (_, f) => computePose(skeleton, motion, f, createPose(skeleton)));
const skin = createSkinPose(fit);
const dq = new Float32Array(skin.dq.length);
const round = (x: number): number => Number(x.toFixed(3));

bench('skin bone dual quaternions', 'us/frame', () => {
  const t = timePerCall(() => {
    for (let f = 0; f < n; f++) poseDualQuats(poses[f], fit.bindRotations, fit.bindOffsets, skeleton.boneCount, dq);
    return dq;
  });
  return round((t / n) * 1e6);
});

bench('skin deform CPU reference', 'ms/frame', () => {
  const frames = 200;
  const t = timePerCall(() => {
    for (let f = 0; f < frames; f++) updateSkinPose(fit, poses[(f * 11) % n], skin);
    return skin.positions;
  });
  return round((t / frames) * 1e3);
});

const model = join(ROOT, 'public', 'anatomy', 'myofullbody.json');
const bonesFile = join(ROOT, 'public', 'anatomy', 'myosuite-bones.bin');
const bones = decodeAnatomyAsset<BonesHeader>(readFileSync(bonesFile), bonesFile);
const muscles = createSkinMuscles(skeleton, loadBodyModel(readFileSync(model, 'utf8'), model), bones)!;
const restFrame = keepFrame(muscles.evaluate(poses[0]));
const muscleCount = muscles.system.elements.length;
const bulge = skinBulgeAtRest(fit, restFrame, muscleCount);
/** Muscle metrics of a few frames (the worker's output), to feed setBulge. */
const frameMetrics = [0, 500, 1000, 1686].map((f) => muscles.evaluate(poses[f]).metrics.slice());

bench('skin deform CPU with bulge', 'ms/frame', () => {
  const frames = 200;
  const t = timePerCall(() => {
    for (let f = 0; f < frames; f++) {
      setBulge(bulge, frameMetrics[f % frameMetrics.length]);
      updateSkinPose(fit, poses[(f * 11) % n], skin, bulge);
    }
    return skin.positions;
  });
  return round((t / frames) * 1e3);
});

bench('skin bulge values', 'us/frame', () => {
  const frames = 2000;
  const t = timePerCall(() => {
    for (let f = 0; f < frames; f++) setBulge(bulge, frameMetrics[f % frameMetrics.length]);
    return bulge.values;
  });
  return round((t / frames) * 1e6);
});

bench('skin bulge binding', 'ms', () => round(timePerCall(() => skinBulgeAtRest(fit, restFrame, muscleCount)) * 1e3));

bench('skin bulge values heap growth', 'bytes/frame', () =>
  heapGrowth(n, (f) => setBulge(bulge, frameMetrics[f % frameMetrics.length])),
);

bench('skin joint pushes', 'us/frame', () => {
  const t = timePerCall(() => {
    for (let f = 0; f < n; f++) setSkinVolume(fit.volume, poses[f]);
    return fit.volume.values;
  });
  return round((t / n) * 1e6);
});

bench('skin joint pushes heap growth', 'bytes/frame', () =>
  heapGrowth(n, (f) => setSkinVolume(fit.volume, poses[f % n])),
);

bench('skin fit', 'ms', () => round(timePerCall(() => fitSkin(skeleton, asset)) * 1e3));

bench('skin fit main thread', 'ms', () =>
  round(timePerCall(() => fitSkin(skeleton, asset, 'meters', undefined, false)) * 1e3),
);

bench('skin binding (worker)', 'ms', () =>
  round(timePerCall(() => bindSkin(skinBindInput(fit, restFrame, muscleCount))) * 1e3),
);

bench('skin bone dual quaternions heap growth', 'bytes/frame', () =>
  heapGrowth(n, (f) => poseDualQuats(poses[f % n], fit.bindRotations, fit.bindOffsets, skeleton.boneCount, dq)),
);

benchRecords('frame update 2 skeletons, skin views (Chromium)', (log) => pageFrameSuite(log, ['skin', 'x-ray']));
