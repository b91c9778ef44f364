// Test page for the skin views (tests/browser/skin.test.ts).
// - Player mode (default): a bare <sinew-player> showing `view` (skin | x-ray) from `cam`, on the
//   salsa lead 60_01 or, with rest=1, a two-frame motion of zeros (the ASF rest pose).
// - gpu=1&frame=N: no player. The same frame of 60_01 drawn twice with the same camera: the skin
//   layer's mesh skinned, volume-corrected and lifted by the muscles' bulge in the vertex shader, and
//   a plain mesh of the CPU reference's positions (src/skin/pose.ts, the same pushes), both as depth;
//   window.skinCompare gets the pixel statistics (and how far the bulge moved the skin).
import '../../../src/embed/sinew-player.ts';

import {
  BufferAttribute,
  BufferGeometry,
  Color,
  Group,
  Mesh,
  MeshDepthMaterial,
  PerspectiveCamera,
  Scene,
  WebGLRenderer,
} from 'three';

import { parseAmc, parseAsf } from '../../../src/formats/index.ts';
import { buildSkeleton, computePose, createPose, restPose } from '../../../src/kinematics/index.ts';
import { createMuscleEvaluator, createMuscleFrame } from '../../../src/muscles/evaluate.ts';
import { registerAnatomyViews } from '../../../src/render/anatomy-layer.ts';
import { registerMuscleViews } from '../../../src/render/muscle-layer-kind.ts';
import {
  injectSkinning,
  loadSkinAsset,
  loadSkinMuscles,
  registerSkinViews,
  skinBindingFor,
  skinFitFor,
  SkinLayer,
} from '../../../src/render/skin-layer.ts';
import { createSkinPose, NEUTRAL_SHAPE, updateSkinPose, volumePush } from '../../../src/skin/index.ts';
import { restMotion } from './rest-motion.ts';

registerAnatomyViews({ bonesUrl: '/anatomy/myosuite-bones.bin', modelUrl: '/anatomy/myofullbody.json' });
registerMuscleViews({ modelUrl: '/anatomy/myofullbody.json' });
registerSkinViews({ assetUrl: '/anatomy/sinew-skin.bin' });

export interface SkinCompare {
  gpu: number;
  cpu: number;
  /** Pixels covered by one drawing and not the other. */
  xor: number;
  /** Mean largest channel difference where both cover. */
  meanDiff: number;
  /** Largest distance (m) a CPU vertex moved with the bulge, and the muscles the skin follows. */
  bulgeMoved: number;
  bulgeMuscles: number;
  /** Largest push (m) of the volume correction at this frame (src/skin/volume.ts). */
  volumeMoved: number;
}

async function compareGpuCpu(frame: number): Promise<SkinCompare> {
  const [asfText, amcText, asset] = await Promise.all([
    fetch('/clips/60/60.asf').then((r) => r.text()),
    fetch('/clips/60/60_01.amc').then((r) => r.text()),
    loadSkinAsset('/anatomy/sinew-skin.bin'),
  ]);
  const asf = parseAsf(asfText, '60.asf');
  const skeleton = buildSkeleton(asf);
  const pose = computePose(skeleton, parseAmc(amcText, asf, '60_01.amc'), frame, createPose(skeleton));
  const fit = skinFitFor(skeleton, asset, NEUTRAL_SHAPE);
  if (!fit.supported) throw new Error(fit.reason);
  const ctx = {
    skeleton,
    rest: restPose(skeleton, createPose(skeleton)),
    root: new Group(),
    bones: [],
    color: new Color(),
    figureIndex: 0,
    invalidate() {},
  };
  const muscles = await loadSkinMuscles(ctx, '/anatomy/myofullbody.json');
  if (!muscles) throw new Error('no muscles for the skin');
  const layer = new SkinLayer(fit, 'opaque', asset, ctx, muscles, await skinBindingFor(fit, muscles));
  layer.update(pose);
  const world = new Float32Array(muscles.system.inputLength);
  muscles.place(pose, world);
  layer.showMuscles(createMuscleEvaluator(muscles.system).evaluate(world, createMuscleFrame(muscles.system)).metrics);
  // Depth as grey (the camera's near and far planes bracket the figure: 8 bits ~ 8 mm).
  const gpuMaterial = new MeshDepthMaterial();
  injectSkinning(gpuMaterial, skeleton.boneCount, layer.uniforms, false);
  const gpuMesh = new Mesh(layer.meshes[0].geometry, gpuMaterial);
  gpuMesh.frustumCulled = false;
  // The layer's fit carries its binding (the shared one stays unbound: boundFit).
  const bound = layer.fit;
  const cpu = updateSkinPose(bound, pose, createSkinPose(bound), layer.bulge!);
  const plain = updateSkinPose(bound, pose, createSkinPose(bound)).positions;
  let volumeMoved = 0;
  for (let v = 0; v < bound.vertexCount; v++)
    volumeMoved = Math.max(volumeMoved, Math.abs(volumePush(bound.volume, v)));
  let bulgeMoved = 0;
  for (let v = 0; v < plain.length; v += 3)
    bulgeMoved = Math.max(
      bulgeMoved,
      Math.hypot(cpu.positions[v] - plain[v], cpu.positions[v + 1] - plain[v + 1], cpu.positions[v + 2] - plain[v + 2]),
    );
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(cpu.positions, 3));
  g.setIndex(new BufferAttribute(fit.triangles, 1));
  g.computeVertexNormals();
  const cpuMesh = new Mesh(g, new MeshDepthMaterial());

  const W = 360,
    H = 540;
  const canvas = document.createElement('canvas');
  canvas.width = W;
  canvas.height = H;
  const renderer = new WebGLRenderer({ canvas, preserveDrawingBuffer: true });
  renderer.setSize(W, H, false);
  const camera = new PerspectiveCamera(30, W / H, 3, 5);
  const c = [pose.starts[0], pose.starts[1], pose.starts[2]];
  camera.position.set(c[0] + 1.2, c[1] + 0.3, c[2] + 3.6);
  camera.lookAt(c[0], c[1], c[2]);
  const draw = (mesh: Mesh) => {
    const scene = new Scene();
    scene.background = new Color('#000000');
    scene.add(mesh);
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const px = new Uint8Array(4 * W * H);
    gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return px;
  };
  const a = draw(gpuMesh);
  const b = draw(cpuMesh);
  let gpu = 0,
    cpuN = 0,
    xor = 0,
    both = 0,
    sum = 0;
  for (let i = 0; i < a.length; i += 4) {
    const ca = a[i] + a[i + 1] + a[i + 2] > 0;
    const cb = b[i] + b[i + 1] + b[i + 2] > 0;
    if (ca) gpu++;
    if (cb) cpuN++;
    if (ca !== cb) xor++;
    if (ca && cb) {
      both++;
      sum += Math.max(Math.abs(a[i] - b[i]), Math.abs(a[i + 1] - b[i + 1]), Math.abs(a[i + 2] - b[i + 2]));
    }
  }
  renderer.dispose();
  layer.dispose();
  return {
    gpu,
    cpu: cpuN,
    xor,
    meanDiff: both ? sum / both : 255,
    bulgeMoved,
    bulgeMuscles: layer.bulge!.muscles.length,
    volumeMoved,
  };
}

/** What the player's skin layers last showed of the muscles' bulge (the salsa checks read it). */
export interface SkinBulgeSeen {
  /** Muscle frames shown, and the largest push among the last one's (metres), per look. */
  frames: Record<string, number>;
  largest: Record<string, number>;
}
const seen: SkinBulgeSeen = { frames: {}, largest: {} };
(window as unknown as { skinBulge: SkinBulgeSeen }).skinBulge = seen;
const showMuscles = SkinLayer.prototype.showMuscles;
SkinLayer.prototype.showMuscles = function (this: SkinLayer, metrics: Float32Array) {
  showMuscles.call(this, metrics);
  let largest = 0;
  for (const v of this.uniforms.muscleBulge.value) largest = Math.max(largest, Math.abs(v));
  seen.frames[this.look] = (seen.frames[this.look] ?? 0) + 1;
  seen.largest[this.look] = largest;
};

export interface SkinSilhouette {
  /** Pixels of the lit skin tone (#d8a88e: warm, red over green over blue; floor and sky are grey-blue). */
  area: number;
  /** The widest run of them across the rows at 40-60 % of the figure's height (px). */
  waist: number;
}

/** The skin-tone pixels of the player's picture, or null before it has one. */
function skinSilhouette(): SkinSilhouette | null {
  const px = document.querySelector('sinew-player')?.capturePixels();
  if (!px) return null;
  const { width, height, data } = px;
  let area = 0,
    top = height,
    bottom = -1;
  const rows = new Int32Array(2 * height);
  for (let y = 0; y < height; y++) {
    let left = width,
      right = -1;
    for (let x = 0; x < width; x++) {
      const i = 4 * (y * width + x);
      const r = data[i],
        g = data[i + 1],
        b = data[i + 2];
      if (!(r > 90 && g < r * 0.9 && g > r * 0.5 && b < g && b > r * 0.3)) continue;
      area++;
      left = Math.min(left, x);
      right = Math.max(right, x);
    }
    rows[2 * y] = left;
    rows[2 * y + 1] = right;
    if (right >= 0) {
      top = Math.min(top, y);
      bottom = Math.max(bottom, y);
    }
  }
  let waist = 0;
  for (let y = Math.round(top + 0.4 * (bottom - top)); y <= top + 0.6 * (bottom - top); y++)
    waist = Math.max(waist, rows[2 * y + 1] - rows[2 * y] + 1);
  return { area, waist };
}
(window as unknown as { skinSilhouette: typeof skinSilhouette }).skinSilhouette = skinSilhouette;

const q = new URLSearchParams(location.search);
if (q.get('gpu')) {
  (window as unknown as { skinCompare: Promise<SkinCompare> }).skinCompare = compareGpuCpu(
    Number(q.get('frame') ?? '0'),
  );
} else {
  const player = document.createElement('sinew-player');
  player.setAttribute('view', q.get('view') ?? 'skin');
  player.setAttribute('camera', q.get('cam') ?? 'front');
  document.body.append(player);
  const asfUrl = '/clips/60/60.asf';
  if (q.get('rest')) {
    const text = await (await fetch(asfUrl)).text();
    void player.load({ asf: { name: 'rest.asf', text }, amc: { name: 'rest.amc', text: restMotion(text) } });
  } else {
    void player.load({ asf: asfUrl, amc: '/clips/60/60_01.amc' });
  }
}
