// The anatomical bone layer ('anatomy-bones'): MyoSuite's bone meshes (public/anatomy/myosuite-bones.bin,
// each in its MyoSuite body's frame) placed every frame by the figure's body pose (src/anatomy/body-fit.ts,
// body-pose.ts: every body's world matrix from the fitted CMU skeleton).
//
// One three.js Mesh per bone (101 per figure): each is a raycast target carrying
// userData { mesh, label, asfBone, segment, side } so the UI can label, highlight and inspect a bone;
// their matrices are written from the body pose (matrixAutoUpdate off), nothing is allocated per
// frame. Those meshes are not drawn themselves: two BatchedMeshes per figure (watertight bones front
// faces only, bones with holes both faces) draw all of them in one call each, with the same matrices
// and a per-bone colour (tint, highlight). Geometries are decoded once per page and shared by all
// figures (never disposed by a layer). Skeletons without the CMU bone names get the stick skeleton
// instead, and the reason goes to the notice listeners (onAnatomyNotice), so the UI can say why.
//
// Units: metres, like every Pose the player passes.

import {
  BatchedMesh,
  BufferAttribute,
  BufferGeometry,
  Color,
  DoubleSide,
  FrontSide,
  Group,
  type Intersection,
  Mesh,
  MeshPhysicalMaterial,
  type Raycaster,
} from 'three';

import { type AnatomyAsset, decodeAnatomyAsset, type MeshAssetHeader } from '../anatomy/asset.ts';
import { bodyAsfBone, type BodyFit, fitBodies, type UnsupportedBodies } from '../anatomy/body-fit.ts';
import type { BodyModel, BodyPose } from '../anatomy/body-model.ts';
import { createBodyPose, sharedBodyPose } from '../anatomy/body-pose.ts';
import type { BonesHeader } from '../anatomy/types.ts';
import type { Pose, Skeleton } from '../kinematics/types.ts';
import { bodyModelAssets, DEFAULT_BODY_MODEL_URL, DEFAULT_BONES_URL, fetchOnce } from './assets.ts';
import {
  type FigureLayer,
  type FigureLayerContext,
  type LayerKind,
  registerLayer,
  registerViewMode,
} from './layers.ts';
import { sticksLayer } from './sticks-layer.ts';

export const ANATOMY_LAYER_ID = 'anatomy-bones';
/** Bone colour (sRGB): ivory, a little warm. */
export const BONE_COLOR = '#e8dcc2';
const BONE_SHEEN = '#f3d9c4';
const HIGHLIGHT_COLOR = '#ffb347';

/** What a bone mesh carries in userData (and what pick() returns). */
export interface BoneInfo {
  /** Asset mesh name, e.g. 'femur_r', 'L3', 'capitate_l'. */
  mesh: string;
  /** For people, e.g. 'Right femur'. */
  label: string;
  /** The ASF bone that moves it, e.g. 'rfemur' (bodies that follow the model's joints: the bone of the body they hang from). */
  asfBone: string;
  /** The MyoSuite body it belongs to ('femur_r', 'torso', 'lunate_l', ...). */
  segment: string;
  side: 'left' | 'right' | 'center';
  /** Index of the mesh in the asset. */
  index: number;
}

/** pick()'s answer, in the shape the player's picking feature expects (src/embed/features/picking.ts). */
export interface BonePick extends BoneInfo {
  kind: 'bone';
  /** = mesh (what highlight() takes). */
  name: string;
  point: Intersection['point'];
  distance: number;
}

// ------------------------------------------------------------------ shared assets, fits, geometry

const boneAssets = fetchOnce((b, url) => decodeAnatomyAsset<BonesHeader>(b, url));

/** The URLs the registered bone layer loads (registerAnatomyViews' options). */
let registered = { bones: DEFAULT_BONES_URL, model: DEFAULT_BODY_MODEL_URL };

/** The MyoSuite bone meshes, fetched and decoded once per URL. */
export const loadBonesAsset = (url: string = registered.bones): Promise<AnatomyAsset<BonesHeader>> =>
  boneAssets.load(url);
/** The body model (myofullbody.json), fetched and decoded once per URL. */
export const loadBodyModelAsset = (url: string = registered.model): Promise<BodyModel> => bodyModelAssets.load(url);

/**
 * Start fetching the registered bone meshes and body model now (e.g. while a clip downloads, so the
 * bones are there on its first frame). Failures are left to the layer, which fetches again.
 */
export function prefetchAnatomyAsset(): void {
  loadBonesAsset().catch(() => {});
  loadBodyModelAsset().catch(() => {});
}

const bodyFits = new WeakMap<Skeleton, WeakMap<BodyModel, BodyFit | UnsupportedBodies>>();

/** The skeleton's body fit (metres), computed once per skeleton and model: share it with the muscle layer. */
export function bodyFitFor(skeleton: Skeleton, model: BodyModel): BodyFit | UnsupportedBodies {
  let byModel = bodyFits.get(skeleton);
  if (!byModel) bodyFits.set(skeleton, (byModel = new WeakMap()));
  let fit = byModel.get(model);
  if (!fit) byModel.set(model, (fit = fitBodies(skeleton, model, 'meters')));
  return fit;
}

const geometries = new WeakMap<AnatomyAsset<MeshAssetHeader>, BufferGeometry[]>();

/** three.js geometry of every asset mesh (body frame, metres), built once per asset. */
export function anatomyGeometries(asset: AnatomyAsset<MeshAssetHeader>): BufferGeometry[] {
  let list = geometries.get(asset);
  if (!list) {
    list = asset.header.meshes.map((m, i) => {
      const g = asset.geometry(i);
      const geometry = new BufferGeometry();
      geometry.setAttribute('position', new BufferAttribute(g.positions, 3));
      geometry.setAttribute('normal', new BufferAttribute(g.normals, 3));
      geometry.setIndex(new BufferAttribute(g.indices, 1));
      geometry.computeBoundingSphere();
      geometry.computeBoundingBox();
      geometry.name = m.name;
      geometry.userData.closed = isClosedSurface(g.indices);
      return geometry;
    });
    geometries.set(asset, list);
  }
  return list;
}

/**
 * True when every edge of the triangle list is shared by exactly two triangles (a watertight
 * surface: its back faces can never be seen). The asset shares vertices along smooth surfaces, so
 * index pairs are edges.
 */
export function isClosedSurface(indices: ArrayLike<number>): boolean {
  const uses = new Map<number, number>();
  let n = 0;
  for (let i = 0; i < indices.length; i++) n = Math.max(n, indices[i] + 1);
  for (let t = 0; t + 2 < indices.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const a = indices[t + e];
      const b = indices[t + ((e + 1) % 3)];
      const key = a < b ? a * n + b : b * n + a;
      uses.set(key, (uses.get(key) ?? 0) + 1);
    }
  }
  for (const count of uses.values()) if (count !== 2) return false;
  return uses.size > 0;
}

type NoticeListener = (reason: string, ctx: FigureLayerContext) => void;
const noticeListeners = new Set<NoticeListener>();

/** Called when a figure cannot have anatomical bones (non-CMU skeleton); returns an unsubscribe. */
export function onAnatomyNotice(listener: NoticeListener): () => void {
  noticeListeners.add(listener);
  return () => noticeListeners.delete(listener);
}

// -------------------------------------------------------------------------------------- layer

/** The bone colour, a little toward `tint` (tells figures apart). */
export function boneColor(tint?: Color, target = new Color()): Color {
  target.set(BONE_COLOR);
  if (tint) target.lerp(tint, 0.12);
  return target;
}

/** A bone-like material: ivory, rough, with a soft warm sheen that reads as a little translucent. */
export function createBoneMaterial(tint?: Color): MeshPhysicalMaterial {
  return new MeshPhysicalMaterial({
    color: boneColor(tint),
    roughness: 0.62,
    metalness: 0,
    sheen: 0.6,
    sheenRoughness: 0.7,
    sheenColor: new Color(BONE_SHEEN),
    clearcoat: 0.08,
    clearcoatRoughness: 0.6,
    // Some source meshes are open: draw both faces. The layer uses a FrontSide copy for closed
    // meshes (no back faces flickering through thin edges, half the fill).
    side: DoubleSide,
  });
}

/** The same material drawing front faces only (for watertight meshes). */
function frontSided(material: MeshPhysicalMaterial): MeshPhysicalMaterial {
  const front = material.clone();
  front.side = FrontSide;
  return front;
}

export class AnatomyBoneLayer implements FigureLayer {
  readonly object = new Group();
  readonly meshes: Mesh[] = [];
  /** The bodies' world matrices of the last update (shared with the figure's other layers). */
  bodyPose: BodyPose;
  /** Per mesh: the index of its MyoSuite body. */
  readonly meshBody: Int32Array;
  /** [open meshes (both faces), closed meshes (front faces)]. */
  private readonly materials: [MeshPhysicalMaterial, MeshPhysicalMaterial];
  private readonly highlightMaterials: [MeshPhysicalMaterial, MeshPhysicalMaterial];
  private highlighted = -1;
  /** What is drawn: [open, closed] batches (null when a side has no mesh), white materials. */
  readonly batches: [BatchedMesh | null, BatchedMesh | null];
  private readonly drawMaterials: MeshPhysicalMaterial[] = [];
  /** Per mesh: its batch (0 open, 1 closed) and its instance id there. */
  private readonly batchOf: Uint8Array;
  private readonly instanceOf: Int32Array;
  private readonly baseColor: Color;
  private readonly highlightColor = new Color(HIGHLIGHT_COLOR);

  constructor(
    readonly fit: BodyFit,
    readonly asset: AnatomyAsset<BonesHeader>,
    geometry: readonly BufferGeometry[],
    tint?: Color,
  ) {
    this.object.name = 'anatomy-bones';
    this.object.matrixAutoUpdate = false;
    const material = createBoneMaterial(tint);
    const highlight = createBoneMaterial();
    highlight.color.set(HIGHLIGHT_COLOR);
    highlight.emissive.set(HIGHLIGHT_COLOR).multiplyScalar(0.25);
    this.materials = [material, frontSided(material)];
    this.highlightMaterials = [highlight, frontSided(highlight)];
    this.bodyPose = createBodyPose(fit);
    const infos = asset.header.meshes;
    const bodyIndex = new Map(fit.model.bodies.map((b, i) => [b.name, i]));
    this.meshBody = Int32Array.from(infos, (m) => {
      const b = bodyIndex.get(m.body);
      if (b === undefined) throw new Error(`${m.name}: the body model has no body '${m.body}'`);
      return b;
    });
    this.batchOf = new Uint8Array(infos.length);
    this.instanceOf = new Int32Array(infos.length);
    this.baseColor = boneColor(tint);
    infos.forEach((m, i) => {
      const closed = geometry[i].userData.closed ? 1 : 0;
      this.batchOf[i] = closed;
      const mesh = new Mesh(geometry[i], this.materials[closed]);
      mesh.name = m.name;
      mesh.matrixAutoUpdate = false;
      mesh.visible = false; // drawn by its batch; kept for picking (raycasts ignore visibility)
      const info: BoneInfo = {
        mesh: m.name,
        label: m.label,
        asfBone: bodyAsfBone(fit, this.meshBody[i]),
        segment: m.body,
        side: m.side,
        index: i,
      };
      mesh.userData = info;
      this.meshes.push(mesh);
      this.object.add(mesh);
    });
    this.batches = [this.buildBatch(0, geometry), this.buildBatch(1, geometry)];
  }

  /** Where bone mesh `i` is drawn: its batch and its instance id there. */
  drawSlot(i: number): { batch: BatchedMesh; instance: number } {
    return { batch: this.batches[this.batchOf[i]]!, instance: this.instanceOf[i] };
  }

  private buildBatch(closed: 0 | 1, geometry: readonly BufferGeometry[]): BatchedMesh | null {
    let instances = 0;
    let vertices = 0;
    let indices = 0;
    for (let i = 0; i < this.meshes.length; i++) {
      if (this.batchOf[i] !== closed) continue;
      instances++;
      vertices += geometry[i].getAttribute('position').count;
      indices += geometry[i].getIndex()!.count;
    }
    if (instances === 0) return null;
    // White: the per-instance colour is the bone's (batching multiplies the two).
    const material = closed ? frontSided(createBoneMaterial()) : createBoneMaterial();
    material.color.set('#ffffff');
    this.drawMaterials.push(material);
    const batch = new BatchedMesh(instances, vertices, indices, material);
    batch.name = closed ? 'anatomy-bones-closed' : 'anatomy-bones-open';
    batch.matrixAutoUpdate = false;
    batch.castShadow = true;
    // Its bounding volume is not kept up to date as the bones move: cull per bone instead.
    batch.frustumCulled = false;
    batch.perObjectFrustumCulled = true;
    batch.sortObjects = false;
    // Picking goes through the per-bone meshes (they carry the names).
    batch.raycast = () => {};
    for (let i = 0; i < this.meshes.length; i++) {
      if (this.batchOf[i] !== closed) continue;
      const id = batch.addInstance(batch.addGeometry(geometry[i]));
      this.instanceOf[i] = id;
      batch.setColorAt(id, this.baseColor);
    }
    this.object.add(batch);
    return batch;
  }

  update(pose: Pose): void {
    this.bodyPose = sharedBodyPose(this.fit, pose);
    const w = this.bodyPose.matrices;
    for (let i = 0; i < this.meshes.length; i++) {
      const mesh = this.meshes[i];
      mesh.matrix.fromArray(w, 16 * this.meshBody[i]);
      mesh.matrixWorldNeedsUpdate = true;
      this.batches[this.batchOf[i]]!.setMatrixAt(this.instanceOf[i], mesh.matrix);
    }
  }

  /** Highlights one bone (by asset mesh name or index), or none. */
  highlight(mesh: string | number | null): void {
    const i = mesh === null ? -1 : typeof mesh === 'number' ? mesh : (this.asset.meshIndex.get(mesh) ?? -1);
    if (i === this.highlighted) return;
    const closed = (k: number): 0 | 1 => (this.batchOf[k] ? 1 : 0);
    const paint = (k: number, color: Color) => this.batches[closed(k)]!.setColorAt(this.instanceOf[k], color);
    if (this.highlighted >= 0) {
      this.meshes[this.highlighted].material = this.materials[closed(this.highlighted)];
      paint(this.highlighted, this.baseColor);
    }
    this.highlighted = i;
    if (i >= 0) {
      this.meshes[i].material = this.highlightMaterials[closed(i)];
      paint(i, this.highlightColor);
    }
  }

  get highlightedBone(): BoneInfo | null {
    return this.highlighted >= 0 ? (this.meshes[this.highlighted].userData as BoneInfo) : null;
  }

  /** The nearest bone under the ray (world space), or null. */
  pick(raycaster: Raycaster): BonePick | null {
    if (!this.object.visible) return null;
    const hit = raycaster.intersectObjects(this.meshes, false)[0];
    if (!hit) return null;
    const info = hit.object.userData as BoneInfo;
    return { ...info, kind: 'bone', name: info.mesh, point: hit.point, distance: hit.distance };
  }

  dispose(): void {
    // Geometries are shared per page (anatomyGeometries); only the materials are this layer's.
    for (const m of [...this.materials, ...this.highlightMaterials, ...this.drawMaterials]) m.dispose();
    for (const b of this.batches) b?.dispose(); // the batches' own copies of the geometry
  }
}

export interface AnatomyLayerOptions {
  /** URL of the bone meshes (default DEFAULT_BONES_URL: anatomy/myosuite-bones.bin next to the app's files). */
  bonesUrl?: string;
  /** URL of the body model (default DEFAULT_BODY_MODEL_URL: anatomy/myofullbody.json). */
  modelUrl?: string;
  /** Tint each figure's bones a little toward its colour (tells figures apart). Default true. */
  tint?: boolean;
  onCreate?: (layer: AnatomyBoneLayer, ctx: FigureLayerContext) => void;
}

/** The layer kind: anatomical bones, or the stick skeleton (plus a notice) for non-CMU skeletons. */
export function anatomyLayerKind(options: AnatomyLayerOptions = {}): LayerKind {
  return {
    id: ANATOMY_LAYER_ID,
    create(ctx) {
      const bonesUrl = options.bonesUrl ?? DEFAULT_BONES_URL;
      const modelUrl = options.modelUrl ?? DEFAULT_BODY_MODEL_URL;
      const build = (asset: AnatomyAsset<BonesHeader>, model: BodyModel): FigureLayer | Promise<FigureLayer> => {
        const fit = bodyFitFor(ctx.skeleton, model);
        if (!fit.supported) {
          for (const listener of noticeListeners) listener(fit.reason, ctx);
          return sticksLayer.create(ctx);
        }
        const layer = new AnatomyBoneLayer(
          fit,
          asset,
          anatomyGeometries(asset),
          options.tint === false ? undefined : ctx.color,
        );
        options.onCreate?.(layer, ctx);
        return layer;
      };
      // Synchronous when both are already here, so a new figure is never drawn without its bones.
      const asset = boneAssets.loaded(bonesUrl);
      const model = bodyModelAssets.loaded(modelUrl);
      if (asset && model) return build(asset, model);
      return Promise.all([loadBonesAsset(bonesUrl), loadBodyModelAsset(modelUrl)]).then(([a, m]) => build(a, m));
    },
  };
}

/**
 * Registers the bone layer and the view modes: 'skeleton' = the anatomical bones, 'sticks' = the
 * lighter stick skeleton (the 'sticks' layer kind).
 */
export function registerAnatomyViews(options: AnatomyLayerOptions = {}): void {
  registered = { bones: options.bonesUrl ?? DEFAULT_BONES_URL, model: options.modelUrl ?? DEFAULT_BODY_MODEL_URL };
  registerLayer(anatomyLayerKind(options));
  registerViewMode({ id: 'skeleton', label: 'Skeleton', layers: [ANATOMY_LAYER_ID], order: 20 });
  registerViewMode({ id: 'sticks', label: 'Sticks', layers: ['sticks'], order: 25 });
}
