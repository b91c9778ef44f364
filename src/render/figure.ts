// One loaded skeleton in the scene: a plain Object3D/Bone hierarchy mirroring the ASF hierarchy,
// posed from a Pose each frame, plus the layers (markers, skeleton, ...) of the current view mode.
//
// The bones are real parent/child nodes (bone.matrix = parentWorld^-1 * world), so anything attached to
// a bone, or a translation of the figure root, composes the usual three.js way. matrixAutoUpdate is
// off: matrices come from the Pose, never from position/quaternion.

import { Bone, Color, Matrix4, Object3D } from 'three';

import type { Pose, Skeleton } from '../kinematics/types.ts';
import { type FigureLayer, type FigureLayerContext, getLayerKind } from './layers.ts';

interface LayerSlot {
  layer: FigureLayer | null;
  /** Set while an async create() is pending. */
  pending: boolean;
  failed: boolean;
}

export class FigureView {
  readonly root = new Object3D();
  readonly bones: Bone[] = [];
  readonly color: Color;
  private readonly slots = new Map<string, LayerSlot>();
  private activeIds: readonly string[] = [];
  private readonly ctx: FigureLayerContext;
  private lastPose: Pose | null = null;
  private disposed = false;
  /** Resolved once no layer of the current mode is still being created (see whenSettled). */
  private settledWaiters: Array<() => void> = [];
  // Scratch matrices: posing runs every frame and must not allocate.
  private readonly parentInverse = new Matrix4();
  private readonly world = new Matrix4();

  constructor(
    readonly skeleton: Skeleton,
    rest: Pose,
    color: string,
    readonly figureIndex: number,
    private readonly invalidate: () => void,
    private readonly onLayerError: (layerId: string, error: unknown) => void = () => {},
  ) {
    this.color = new Color(color);
    this.root.name = `figure-${figureIndex}:${skeleton.name}`;
    this.root.matrixAutoUpdate = false;
    for (let i = 0; i < skeleton.boneCount; i++) {
      const bone = new Bone();
      bone.name = skeleton.names[i];
      bone.matrixAutoUpdate = false;
      this.bones.push(bone);
      const parent = skeleton.parents[i];
      (parent < 0 ? this.root : this.bones[parent]).add(bone);
    }
    this.ctx = {
      skeleton,
      rest,
      root: this.root,
      bones: this.bones,
      color: this.color,
      figureIndex,
      invalidate,
    };
    this.setPose(rest);
  }

  /** Pose the bones and the visible layers. No allocation. */
  setPose(pose: Pose): void {
    this.lastPose = pose;
    const world = pose.world;
    const parents = this.skeleton.parents;
    for (let i = 0; i < this.bones.length; i++) {
      const bone = this.bones[i];
      const p = parents[i];
      if (p < 0) {
        bone.matrix.fromArray(world, i * 16);
      } else {
        this.parentInverse.fromArray(world, p * 16).invert();
        this.world.fromArray(world, i * 16);
        bone.matrix.multiplyMatrices(this.parentInverse, this.world);
      }
      bone.matrixWorldNeedsUpdate = true;
    }
    // World matrices now, so layers (and projections) see this pose before the next render.
    this.root.updateMatrixWorld(true);
    for (const id of this.activeIds) {
      const layer = this.slots.get(id)?.layer;
      if (layer) layer.update(pose);
    }
  }

  /** Move the whole figure along world X (metres): its root node only, poses are untouched. */
  setOffset(x: number): void {
    this.root.matrix.makeTranslation(x, 0, 0);
    this.root.matrixWorldNeedsUpdate = true;
    this.root.updateMatrixWorld(true);
  }

  /** Show the layers of a view mode (creating them on first use), hide the others. */
  setLayers(ids: readonly string[]): void {
    this.activeIds = ids;
    for (const [id, slot] of this.slots) {
      const layer = slot.layer;
      if (!layer) continue;
      const shown = ids.includes(id);
      const wasHidden = !layer.object.visible;
      layer.object.visible = shown;
      // A hidden layer was not told of the poses since (update() runs only while visible): without
      // this it would show, and pick against, the pose it last saw until the figure moves again.
      if (shown && wasHidden && this.lastPose) layer.update(this.lastPose);
    }
    for (const id of ids) this.ensureLayer(id);
    this.notifySettled();
  }

  /** The built layers of the current mode, bottom to top (e.g. for picking). */
  activeLayers(): Array<{ id: string; layer: FigureLayer }> {
    const out: Array<{ id: string; layer: FigureLayer }> = [];
    for (const id of this.activeIds) {
      const layer = this.slots.get(id)?.layer;
      if (layer) out.push({ id, layer });
    }
    return out;
  }

  /** True when every layer of the current mode exists (async ones may still be loading). */
  get ready(): boolean {
    return this.activeIds.every((id) => this.slots.get(id)?.layer);
  }

  /** No layer of the current mode is still being created: each is built, or failed (and reported). */
  get settled(): boolean {
    return this.disposed || this.activeIds.every((id) => this.slots.get(id)?.pending !== true);
  }

  /** Resolves once `settled` (now, if it is): a recording waits for this before its first frame. */
  whenSettled(): Promise<void> {
    if (this.settled) return Promise.resolve();
    return new Promise((resolve) => this.settledWaiters.push(resolve));
  }

  private notifySettled(): void {
    if (!this.settled || this.settledWaiters.length === 0) return;
    const waiters = this.settledWaiters;
    this.settledWaiters = [];
    for (const resolve of waiters) resolve();
  }

  dispose(): void {
    this.disposed = true;
    this.notifySettled();
    this.root.removeFromParent();
    for (const slot of this.slots.values()) {
      if (slot.layer) {
        slot.layer.object.removeFromParent();
        slot.layer.dispose();
      }
    }
    this.slots.clear();
  }

  private ensureLayer(id: string): void {
    if (this.slots.has(id)) return;
    const kind = getLayerKind(id);
    if (!kind) return; // not registered (yet): the mode shows what it can
    const slot: LayerSlot = { layer: null, pending: true, failed: false };
    this.slots.set(id, slot);
    const attach = (layer: FigureLayer) => {
      slot.pending = false;
      if (this.disposed) {
        layer.dispose();
        return;
      }
      slot.layer = layer;
      layer.object.visible = this.activeIds.includes(id);
      this.root.add(layer.object);
      if (this.lastPose && layer.object.visible) layer.update(this.lastPose);
      this.invalidate();
      this.notifySettled();
    };
    const fail = (error: unknown) => {
      slot.pending = false;
      slot.failed = true;
      this.onLayerError(id, error);
      this.notifySettled();
    };
    try {
      const made = kind.create(this.ctx);
      if (made instanceof Promise) made.then(attach, fail);
      else attach(made);
    } catch (error) {
      fail(error);
    }
  }
}
