// Picking feature: what is under the pointer. Any layer of the current view mode that has
// `pick(raycaster)` takes part (src/render: the anatomical bones, the muscles); its optional
// `highlight(name | null)` is told what to light up.
//
//   hover   (CustomEvent<PickDetail | null>) the thing under the pointer changed (null = nothing);
//           a small text tooltip with its label follows the pointer (part="pick-tooltip")
//   select  (CustomEvent<PickDetail | null>) click or tap on a thing (null = on empty space, or the
//           selection went away because the figures changed); it stays highlighted
//   hovered, selected, pickAt(clientX, clientY), select(detail | null), boneChannels(figure, bone)
//   attribute picking="off" turns it all off (no raycasts, no events)
//
// A click is a press and release within CLICK_SLOP px and CLICK_MS, so dragging to orbit never
// selects. Touch has no hover: a tap selects (and highlights). Hover raycasts at most once per
// animation frame, and every HOVER_REPICK_MS while the figures move under a still pointer. While a recording runs (attribute `recording`) highlights are hidden so they do
// not end up in the video.

import { Raycaster, Vector2, type Vector3 } from 'three';

import type { Dof } from '../../formats/types.ts';
import type { FigureLayer } from '../../render/index.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';

/** What a pickable layer's pick() returns (world space, metres); extra fields go into the detail. */
export interface LayerPick {
  /** 'bone', 'muscle', ...; default from the layer id (see KIND_BY_LAYER). */
  kind?: string;
  /** Stable id within the layer (bone: asset mesh name, e.g. 'humerus_r'; muscle: element name). */
  name: string;
  /** For people, e.g. 'Right humerus'; default the name. */
  label?: string;
  point: Vector3;
  /** Along the ray, metres; default |point - ray origin|. */
  distance?: number;
}

export interface PickableLayer extends FigureLayer {
  pick(raycaster: Raycaster): LayerPick | null;
  highlight?(name: string | null): void;
}

/** The `detail` of `hover` and `select`: plain data (clonable), the layer's own fields spread in. */
export interface PickDetail {
  kind: 'bone' | 'muscle' | (string & {});
  name: string;
  label: string;
  /** Figure index (load order), as in `player.figures`. */
  figure: number;
  /** Layer id, e.g. 'anatomy-bones', 'muscles'. */
  layer: string;
  /** Hit point, world metres. */
  point: [number, number, number];
  distance: number;
  /** Pointer position (viewport CSS px) the pick was made at. */
  clientX: number;
  clientY: number;
  /** Bones: mesh, asfBone, segment, side, index. Muscles: element, muscle, length, strain, ... */
  [field: string]: unknown;
}

/** One ASF bone's channels over the whole clip. */
export interface BoneChannels {
  bone: string;
  dof: Dof[];
  /** Per dof: 'deg' for rotations (rx ry rz), 'file' (ASF length units) for translations and l. */
  units: Array<'deg' | 'file'>;
  /** Per dof, one value per frame. */
  values: Float32Array[];
  frameRate: number;
  frameCount: number;
}

export interface PickingApi {
  readonly hovered: PickDetail | null;
  readonly selected: PickDetail | null;
  /** What is under a viewport point (CSS px, like a PointerEvent's clientX/Y); no events, no highlight. */
  pickAt(clientX: number, clientY: number): PickDetail | null;
  /** Select (and highlight) a pick, or clear the selection; fires `select`. */
  select(detail: PickDetail | null): void;
  /** The AMC channels of ASF bone `bone` ('root', 'rhumerus', ...) of a figure; null if unknown. */
  boneChannels(figure: number, bone: string): BoneChannels | null;
}

const KIND_BY_LAYER: Record<string, string> = { 'anatomy-bones': 'bone', muscles: 'muscle' };
/** Press-to-release movement (CSS px) and time (ms) that still count as a click or tap. */
const CLICK_SLOP = 6;
const CLICK_MS = 600;
const TOOLTIP_OFFSET = { x: 14, y: 18 };
/** While playing, how often the thing under a resting mouse pointer is looked up again. */
const HOVER_REPICK_MS = 100;
const DEG = 180 / Math.PI;

const tooltipStyles = /* css */ `
.pick-tooltip {
  position: absolute; left: 0; top: 0; z-index: 3; pointer-events: none !important;
  padding: 4px 8px; border-radius: 6px; white-space: nowrap;
  background: var(--sinew-surface); border: 1px solid var(--sinew-border); color: var(--sinew-text);
  font: 500 12px/1.2 var(--sinew-font); box-shadow: 0 2px 8px rgba(0, 0, 0, 0.35);
}
`;

function isPickable(layer: FigureLayer): layer is PickableLayer {
  return typeof (layer as Partial<PickableLayer>).pick === 'function';
}

function samePick(a: PickDetail | null, b: PickDetail | null): boolean {
  return a === b || (!!a && !!b && a.figure === b.figure && a.layer === b.layer && a.name === b.name);
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function PickingFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class Picking extends Base implements PickingApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'picking', 'recording'];
    }

    private hoverPick: PickDetail | null = null;
    private selectedPick: PickDetail | null = null;
    private readonly raycaster = new Raycaster();
    private readonly ndc = new Vector2();
    private tooltip: HTMLDivElement | null = null;
    private hoverFrame = 0;
    private hoverX = 0;
    private hoverY = 0;
    /** A mouse (not touch) pointer rests over the canvas at hoverX/Y. */
    private pointerOver = false;
    private lastHoverPick = 0;
    private press: { id: number; x: number; y: number; t: number } | null = null;
    /** Layers we told to highlight something, so they can be told to stop. */
    private readonly lit = new Set<PickableLayer>();

    get hovered(): PickDetail | null {
      return this.hoverPick;
    }

    get selected(): PickDetail | null {
      return this.selectedPick;
    }

    private get pickingOn(): boolean {
      const v = this.getAttribute('picking');
      return v !== 'off' && v !== 'false';
    }

    override connectedCallback(): void {
      super.connectedCallback();
      const v = this.viewport;
      v.addEventListener('pointermove', this.onPointerMove);
      v.addEventListener('pointerdown', this.onPointerDown);
      v.addEventListener('pointerup', this.onPointerUp);
      v.addEventListener('pointercancel', this.onPointerCancel);
      v.addEventListener('pointerleave', this.onPointerLeave);
    }

    override disconnectedCallback(): void {
      super.disconnectedCallback();
      const v = this.viewport;
      v.removeEventListener('pointermove', this.onPointerMove);
      v.removeEventListener('pointerdown', this.onPointerDown);
      v.removeEventListener('pointerup', this.onPointerUp);
      v.removeEventListener('pointercancel', this.onPointerCancel);
      v.removeEventListener('pointerleave', this.onPointerLeave);
      if (this.hoverFrame) cancelAnimationFrame(this.hoverFrame);
      this.hoverFrame = 0;
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (name === 'picking' && !this.pickingOn) {
        this.setHover(null);
        this.select(null);
      }
      if (name === 'recording') this.applyHighlights();
    }

    protected override figuresChanged(): void {
      super.figuresChanged();
      // Indices and layers may have changed under the picks: drop them rather than point at the wrong bone.
      for (const layer of this.lit) layer.highlight?.(null);
      this.lit.clear();
      this.setHover(null);
      if (this.selectedPick) this.select(null);
    }

    pickAt(clientX: number, clientY: number): PickDetail | null {
      const stage = this.stage;
      if (!stage || !this.pickingOn) return null;
      const rect = this.canvas.getBoundingClientRect();
      if (rect.width === 0 || rect.height === 0) return null;
      this.ndc.set(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
      stage.camera.updateMatrixWorld();
      this.raycaster.setFromCamera(this.ndc, stage.camera);
      const origin = this.raycaster.ray.origin;
      let best: PickDetail | null = null;
      for (const figure of this.playerFigures) {
        const view = figure.view;
        if (!view) continue;
        // Layers write their meshes' matrices after the bones were posed: bring world matrices up to date.
        view.root.updateMatrixWorld(true);
        for (const { id, layer } of view.activeLayers()) {
          if (!isPickable(layer) || !layer.object.visible) continue;
          const hit = layer.pick(this.raycaster);
          if (!hit) continue;
          const distance = hit.distance ?? hit.point.distanceTo(origin);
          if (best && best.distance <= distance) continue;
          const { point, ...fields } = hit;
          best = {
            ...fields,
            kind: hit.kind ?? KIND_BY_LAYER[id] ?? id,
            name: hit.name,
            label: hit.label ?? hit.name,
            figure: figure.index,
            layer: id,
            point: [point.x, point.y, point.z],
            distance,
            clientX,
            clientY,
          };
        }
      }
      return best;
    }

    select(detail: PickDetail | null): void {
      if (!detail && !this.selectedPick) return;
      this.selectedPick = detail;
      this.applyHighlights();
      this.dispatchEvent(new CustomEvent<PickDetail | null>('select', { detail, bubbles: true, composed: true }));
    }

    boneChannels(figure: number, bone: string): BoneChannels | null {
      const f = this.playerFigures[figure];
      if (!f) return null;
      const amc = f.clip.amc;
      const group = amc.layout.find((g) => g.bone === bone);
      const known = bone === 'root' || f.clip.asf.bones.some((b) => b.name === bone);
      if (!group && !known) return null;
      const dof = group ? [...group.dof] : [];
      const units = dof.map((d) => (d[0] === 'r' ? 'deg' : 'file'));
      const values = dof.map((d, k) => {
        const out = new Float32Array(amc.frameCount);
        const c = group!.offset + k;
        const scale = units[k] === 'deg' ? DEG : 1;
        for (let i = 0; i < amc.frameCount; i++) out[i] = amc.data[i * amc.channelCount + c] * scale;
        return out;
      });
      return { bone, dof, units, values, frameRate: amc.frameRate, frameCount: amc.frameCount };
    }

    // ------------------------------------------------------------------------------ pointer

    private readonly onPointerMove = (e: PointerEvent): void => {
      if (e.pointerType === 'touch' || !this.pickingOn) return;
      if (e.target !== this.canvas) {
        this.pointerOver = false;
        this.setHover(null); // over the toolbars
        return;
      }
      // Dragging (orbit, pan): no hover work until the buttons are up.
      this.pointerOver = e.buttons === 0;
      if (e.buttons !== 0) return;
      this.hoverX = e.clientX;
      this.hoverY = e.clientY;
      if (!this.hoverFrame) this.hoverFrame = requestAnimationFrame(this.onHoverFrame);
    };

    private readonly onHoverFrame = (): void => {
      this.hoverFrame = 0;
      this.lastHoverPick = performance.now();
      this.setHover(this.pickAt(this.hoverX, this.hoverY));
    };

    protected override tick(now: number, dt: number): boolean {
      const more = super.tick(now, dt);
      // The figures move under a resting pointer: keep the label on what is under it now.
      if (
        more &&
        this.pointerOver &&
        !this.hoverFrame &&
        now - this.lastHoverPick >= HOVER_REPICK_MS &&
        this.pickingOn
      ) {
        this.lastHoverPick = now;
        this.setHover(this.pickAt(this.hoverX, this.hoverY));
      }
      return more;
    }

    private readonly onPointerDown = (e: PointerEvent): void => {
      if (e.target !== this.canvas || !e.isPrimary) return;
      // Event times, not handling times: a page busy drawing a slow frame must not turn a click into a hold.
      this.press = { id: e.pointerId, x: e.clientX, y: e.clientY, t: e.timeStamp };
    };

    private readonly onPointerUp = (e: PointerEvent): void => {
      const p = this.press;
      this.press = null;
      if (!p || p.id !== e.pointerId || !this.pickingOn) return;
      if (Math.hypot(e.clientX - p.x, e.clientY - p.y) > CLICK_SLOP || e.timeStamp - p.t > CLICK_MS) return;
      const hit = this.pickAt(e.clientX, e.clientY);
      if (e.pointerType !== 'touch') this.setHover(hit);
      this.select(hit);
    };

    private readonly onPointerCancel = (): void => {
      this.press = null;
    };

    private readonly onPointerLeave = (): void => {
      this.pointerOver = false;
      if (this.hoverFrame) cancelAnimationFrame(this.hoverFrame);
      this.hoverFrame = 0;
      this.setHover(null);
    };

    // ------------------------------------------------------------------------------ state

    private setHover(detail: PickDetail | null): void {
      const changed = !samePick(detail, this.hoverPick);
      this.hoverPick = detail;
      this.placeTooltip(detail);
      if (!changed) return;
      this.applyHighlights();
      this.dispatchEvent(new CustomEvent<PickDetail | null>('hover', { detail, bubbles: true, composed: true }));
    }

    /** Each pickable layer shows the hovered thing if it is on it, else the selected one, else nothing. */
    private applyHighlights(): void {
      const hidden = this.hasAttribute('recording');
      const want = new Map<PickableLayer, string>();
      for (const pick of [this.selectedPick, this.hoverPick]) {
        const layer = pick && !hidden ? this.layerOf(pick) : null;
        if (layer?.highlight) want.set(layer, pick!.name); // hover (second) wins on a shared layer
      }
      let changed = false;
      for (const layer of this.lit) {
        if (!want.has(layer)) {
          layer.highlight?.(null);
          this.lit.delete(layer);
          changed = true;
        }
      }
      for (const [layer, name] of want) {
        layer.highlight!(name);
        this.lit.add(layer);
        changed = true;
      }
      if (changed) this.requestRender();
    }

    private layerOf(pick: PickDetail): PickableLayer | null {
      const view = this.playerFigures[pick.figure]?.view;
      const entry = view?.activeLayers().find((l) => l.id === pick.layer);
      return entry && isPickable(entry.layer) ? entry.layer : null;
    }

    private placeTooltip(detail: PickDetail | null): void {
      if (!detail || this.hasAttribute('recording')) {
        if (this.tooltip) this.tooltip.hidden = true;
        return;
      }
      if (!this.tooltip) {
        const style = document.createElement('style');
        style.textContent = tooltipStyles;
        this.tooltip = document.createElement('div');
        this.tooltip.className = 'pick-tooltip';
        this.tooltip.setAttribute('part', 'pick-tooltip');
        this.tooltip.setAttribute('role', 'tooltip');
        this.overlay.append(style, this.tooltip);
      }
      const tip = this.tooltip;
      tip.textContent = detail.label; // text only: labels come from the asset, never as HTML
      tip.hidden = false;
      const box = this.viewport.getBoundingClientRect();
      // Keep it inside the player: flip to the pointer's other side near the right and bottom edges.
      let x = detail.clientX - box.left + TOOLTIP_OFFSET.x;
      let y = detail.clientY - box.top + TOOLTIP_OFFSET.y;
      const w = tip.offsetWidth;
      const h = tip.offsetHeight;
      if (x + w > box.width - 4) x = Math.max(4, detail.clientX - box.left - TOOLTIP_OFFSET.x - w);
      if (y + h > box.height - 4) y = Math.max(4, detail.clientY - box.top - TOOLTIP_OFFSET.y - h);
      tip.style.transform = `translate(${Math.round(x)}px, ${Math.round(y)}px)`;
    }
  }
  return Picking;
}
