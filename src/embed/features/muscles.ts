// Muscles feature: the element-level muscle API, for every view mode with the 'muscles' layer
// ('muscles' = anatomical bones + muscles, 'muscles-only'; src/render/muscle-layer-kind.ts).
//
//   attribute color     off | length | velocity          property muscleColor   event musclecolorchange
//   attribute muscles   which to show (src/render/muscle-filter.ts: "upper,right", "quadriceps",
//                       "biceps_brachii,triceps_brachii", "none", ...)  property muscles  event musclefilterchange
//   attribute plot      muscles to plot / highlight: muscle names, "k:name" for figure k
//                       ("BIClong_r,TRIlong_r"; case-insensitive)  property plot (string[])
//                       addPlotMuscle(name, figure), removePlotMuscle(name, figure), clearPlot()
//                       event muscleplotchange
//   event muscleselect  a click on a muscle (the picking feature's `select`, muscles only); the
//                       muscle joins the plot. detail: the pick (name, label, title, length, strain, ...)
//   muscleClientMode    'worker' | 'main' | null: where figure 0's muscles are rebuilt
//   muscleElements(f)   the figure's muscles {name, title, muscle, group, side, region, visible}, or null
//   muscleTrack(f)      the figure's lengths over the whole clip (src/render/muscle-series.ts), computed
//                       in the background on first use; event muscletrack while it grows
//   muscleState(name, f)  {length, strain, velocity, restLength} now
//
// Hover tooltips and click selection come from the picking feature (src/embed/features/picking.ts):
// the muscle layer's pick() gives the label "Biceps brachii, long head (right) · 31.4 cm".
// While a recording runs (attribute `recording`) the muscles are rebuilt synchronously on the main
// thread, so every recorded frame shows the muscles of its own pose (the worker would be a frame late).

import { METRIC, METRIC_STRIDE } from '../../muscles/shape-layout.ts';
import type { MuscleColorMode } from '../../render/muscle-colors.ts';
import { parseMuscleSelection } from '../../render/muscle-filter.ts';
import type { MuscleLayer } from '../../render/muscle-layer.ts';
import { muscleLayerOf, onMuscleLayer } from '../../render/muscle-layer-kind.ts';
import { muscleLabel } from '../../render/muscle-names.ts';
import { computeMuscleTrack, type MuscleTrack, type MuscleTrackJob } from '../../render/muscle-series.ts';
import type { PlayerFigure } from '../figures.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';

export const MUSCLE_COLOR_MODES: readonly MuscleColorMode[] = ['off', 'length', 'velocity'];
/** More curves than this make the plot unreadable; the oldest one leaves. */
export const MAX_PLOTTED_MUSCLES = 8;

export interface PlottedMuscle {
  figure: number;
  /** Muscle name with side: BIClong_r (matched case-insensitively). */
  name: string;
}

export interface MuscleElementEntry {
  element: number;
  name: string;
  /** "Biceps brachii, long head (right)". */
  title: string;
  /** Anatomical muscle (all heads / parts): 'biceps_brachii'. */
  muscle: string;
  /** Functional group: 'elbow_flexors'. */
  group: string;
  side: 'r' | 'l';
  /** upper = arms, lower = legs, trunk = torso. */
  region: 'upper' | 'lower' | 'trunk';
  /** Shown under the current `muscles` filter. */
  visible: boolean;
}

export interface MuscleStateNow {
  /** Path length (metres) and strain (L / L_rest - 1) of the frame on screen. */
  length: number;
  strain: number;
  restLength: number;
  /** Shortening velocity, rest lengths per second (positive = concentric). */
  velocity: number;
}

export interface MuscleTrackDetail {
  figure: number;
  framesDone: number;
  frameCount: number;
  complete: boolean;
  mode: 'worker' | 'main';
}

export interface MusclesApi {
  muscleColor: MuscleColorMode;
  muscles: string;
  plot: PlottedMuscle[];
  addPlotMuscle(name: string, figure?: number): void;
  removePlotMuscle(name: string, figure?: number): void;
  clearPlot(): void;
  readonly muscleClientMode: 'worker' | 'main' | null;
  muscleElements(figure?: number): MuscleElementEntry[] | null;
  muscleTrack(figure?: number): MuscleTrack | null;
  muscleState(name: string, figure?: number): MuscleStateNow | null;
}

function isColorMode(v: string | null): v is MuscleColorMode {
  return v !== null && (MUSCLE_COLOR_MODES as readonly string[]).includes(v);
}

/** Same plotted muscle (names compare case-insensitively: 'BIClong_r' = 'biclong_r'). */
function samePlotted(a: PlottedMuscle, b: PlottedMuscle): boolean {
  return a.figure === b.figure && a.name.toLowerCase() === b.name.toLowerCase();
}

/** "a,1:b" -> [{figure 0, a}, {figure 1, b}] (duplicates dropped, at most MAX_PLOTTED_MUSCLES, newest kept). */
export function parsePlotList(text: string | null): PlottedMuscle[] {
  const out: PlottedMuscle[] = [];
  for (const raw of (text ?? '').split(/[\s,;]+/)) {
    const token = raw.trim();
    if (!token) continue;
    const m = /^(\d+):(.+)$/.exec(token);
    const entry = m ? { figure: Number(m[1]), name: m[2] } : { figure: 0, name: token };
    if (!out.some((p) => samePlotted(p, entry))) out.push(entry);
  }
  return out.slice(-MAX_PLOTTED_MUSCLES);
}

export function formatPlotList(list: readonly PlottedMuscle[]): string {
  return list.map((p) => (p.figure === 0 ? p.name : `${p.figure}:${p.name}`)).join(',');
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function MusclesFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class Muscles extends Base implements MusclesApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'color', 'muscles', 'plot', 'recording'];
    }

    /** Clip time of the pose last shown (what the layers' velocities are timed by). */
    private muscleClock = 0;
    private unsubscribeLayers: (() => void) | null = null;
    private readonly muscleTracks = new Map<PlayerFigure, MuscleTrackJob>();
    private warnedMuscleSelection = '';

    get muscleColor(): MuscleColorMode {
      const v = this.getAttribute('color');
      return isColorMode(v) ? v : 'off';
    }

    set muscleColor(mode: MuscleColorMode) {
      if (!isColorMode(mode))
        throw new TypeError(`Unknown muscle colour mode '${String(mode)}' (${MUSCLE_COLOR_MODES.join(', ')})`);
      this.setAttribute('color', mode);
    }

    get muscles(): string {
      return this.getAttribute('muscles') ?? '';
    }

    set muscles(text: string) {
      if (text) this.setAttribute('muscles', text);
      else this.removeAttribute('muscles');
    }

    get plot(): PlottedMuscle[] {
      return parsePlotList(this.getAttribute('plot'));
    }

    set plot(list: PlottedMuscle[]) {
      const text = formatPlotList(parsePlotList(formatPlotList(list)));
      if (text) this.setAttribute('plot', text);
      else this.removeAttribute('plot');
    }

    addPlotMuscle(name: string, figure = 0): void {
      const list = this.plot.filter((p) => !samePlotted(p, { figure, name }));
      this.plot = [...list, { figure, name }];
    }

    removePlotMuscle(name: string, figure = 0): void {
      this.plot = this.plot.filter((p) => !samePlotted(p, { figure, name }));
    }

    clearPlot(): void {
      this.plot = [];
    }

    get muscleClientMode(): 'worker' | 'main' | null {
      return this.layerOfFigure(0)?.client.mode ?? null;
    }

    /** The muscle layer of figure `figure` (three.js objects; for tools and tests), or null. */
    muscleLayer(figure = 0): MuscleLayer | null {
      return this.layerOfFigure(figure);
    }

    muscleElements(figure = 0): MuscleElementEntry[] | null {
      const layer = this.layerOfFigure(figure);
      if (!layer) return null;
      return layer.system.elements.map((e, i) => ({
        element: i,
        name: e.name,
        title: muscleLabel(e),
        muscle: e.muscle,
        group: e.group,
        side: e.side,
        region: e.region,
        visible: layer.isVisible(i),
      }));
    }

    muscleTrack(figure = 0): MuscleTrack | null {
      const f = this.playerFigures[figure];
      if (!f) return null;
      return this.ensureTrack(f)?.track ?? null;
    }

    muscleState(name: string, figure = 0): MuscleStateNow | null {
      const layer = this.layerOfFigure(figure);
      const m = layer?.metrics;
      const e = layer ? layer.elementIndex(name) : -1;
      if (!layer || !m || e < 0) return null;
      return {
        length: m[e * METRIC_STRIDE + METRIC.length],
        strain: m[e * METRIC_STRIDE + METRIC.strain],
        restLength: layer.restLength(e),
        velocity: layer.shorteningVelocity(e),
      };
    }

    override connectedCallback(): void {
      super.connectedCallback();
      this.unsubscribeLayers = onMuscleLayer((layer, ctx) => {
        const figure = this.playerFigures.find((f) => f.view?.root === ctx.root);
        if (figure) this.wireLayer(figure, layer);
      });
      this.addEventListener('select', this.onMuscleSelect);
    }

    override disconnectedCallback(): void {
      super.disconnectedCallback();
      this.unsubscribeLayers?.();
      this.unsubscribeLayers = null;
      this.removeEventListener('select', this.onMuscleSelect);
      // The views (and layers) go with the stage; so do the background jobs.
      for (const job of this.muscleTracks.values()) job.cancel();
      this.muscleTracks.clear();
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (old === value) return;
      if (name === 'color') {
        for (const layer of this.allLayers()) layer.setColorMode(this.muscleColor);
        if (this.muscleColor === 'velocity') this.ensureAllTracks();
        this.emitMuscleEvent('musclecolorchange');
        this.requestRender();
      } else if (name === 'muscles') {
        for (const layer of this.allLayers()) this.applyFilter(layer);
        this.emitMuscleEvent('musclefilterchange');
        this.requestRender();
      } else if (name === 'plot') {
        this.applySelections();
        if (this.plot.length > 0) this.ensureAllTracks();
        this.emitMuscleEvent('muscleplotchange');
        this.requestRender();
      } else if (name === 'recording') {
        for (const layer of this.allLayers()) layer.synchronous = value !== null;
      }
    }

    protected override poseAt(seconds: number): void {
      this.muscleClock = seconds;
      super.poseAt(seconds);
    }

    protected override figuresChanged(): void {
      super.figuresChanged();
      for (const [figure, job] of this.muscleTracks) {
        if (!this.playerFigures.includes(figure)) {
          job.cancel();
          this.muscleTracks.delete(figure);
        }
      }
      this.applySelections();
    }

    protected override figureViewCreated(figure: PlayerFigure): void {
      super.figureViewCreated(figure);
      // A view built again (new stage) may find its layer already made for an earlier root: none here,
      // layers are per view; they are wired when onMuscleLayer reports them.
      const layer = figure.view ? muscleLayerOf(figure.view.root) : null;
      if (layer) this.wireLayer(figure, layer);
    }

    // ------------------------------------------------------------------------------ internals

    private readonly onMuscleSelect = (event: Event): void => {
      const detail = (event as CustomEvent<{ kind: string; name: string; figure: number } | null>).detail;
      if (!detail || detail.kind !== 'muscle') return;
      this.addPlotMuscle(detail.name, detail.figure);
      this.dispatchEvent(new CustomEvent('muscleselect', { detail, bubbles: true, composed: true }));
    };

    private layerOfFigure(index: number): MuscleLayer | null {
      const root = this.playerFigures[index]?.view?.root;
      return root ? muscleLayerOf(root) : null;
    }

    private allLayers(): MuscleLayer[] {
      const out: MuscleLayer[] = [];
      for (let i = 0; i < this.playerFigures.length; i++) {
        const layer = this.layerOfFigure(i);
        if (layer) out.push(layer);
      }
      return out;
    }

    private wireLayer(figure: PlayerFigure, layer: MuscleLayer): void {
      layer.timeSource = () => this.muscleClock;
      layer.synchronous = this.hasAttribute('recording');
      layer.setColorMode(this.muscleColor);
      this.applyFilter(layer);
      this.applySelections();
      const job = this.muscleTracks.get(figure);
      if (job) layer.track = job.track;
      else if (this.muscleColor === 'velocity' || this.plot.length > 0) this.ensureTrack(figure);
      this.emitMuscleEvent('musclelayer', { figure: figure.index, mode: layer.client.mode });
      this.requestRender();
    }

    private applyFilter(layer: MuscleLayer): void {
      const text = this.muscles;
      const selection = parseMuscleSelection(text, layer.system.elements);
      if (selection.unknown.length > 0 && this.warnedMuscleSelection !== text) {
        this.warnedMuscleSelection = text;
        console.warn(
          `sinew-player: muscles="${text}": no muscle named ${selection.unknown.map((t) => `'${t}'`).join(', ')} (ignored)`,
        );
      }
      layer.setFilter(selection.filter);
    }

    /** Each figure's layer lights the plotted muscles of that figure. */
    private applySelections(): void {
      const list = this.plot;
      this.playerFigures.forEach((f, i) => {
        const layer = this.layerOfFigure(i);
        if (!layer) return;
        layer.setSelection(list.filter((p) => p.figure === f.index).map((p) => layer.elementIndex(p.name)));
      });
    }

    private ensureAllTracks(): void {
      for (const f of this.playerFigures) this.ensureTrack(f);
    }

    /** The figure's track job, started now if its layer exists and none runs yet. */
    private ensureTrack(figure: PlayerFigure): MuscleTrackJob | null {
      const existing = this.muscleTracks.get(figure);
      if (existing) return existing;
      const layer = figure.view ? muscleLayerOf(figure.view.root) : null;
      if (!layer) return null;
      let job: MuscleTrackJob | null = null;
      const emit = (track: MuscleTrack): void =>
        this.emitMuscleEvent('muscletrack', {
          figure: figure.index,
          framesDone: track.framesDone,
          frameCount: track.frameCount,
          complete: track.complete,
          mode: job?.mode ?? layer.client.mode,
        } satisfies MuscleTrackDetail);
      job = computeMuscleTrack({
        system: layer.system,
        place: (pose, out) => layer.placeInput(pose, out),
        skeleton: figure.clip.skeleton,
        motion: figure.clip.amc,
        onprogress: emit,
      });
      // The layer takes velocities from the track wherever it is computed already.
      layer.track = job.track;
      this.muscleTracks.set(figure, job);
      job.done.then(
        () => this.requestRender(),
        () => {},
      );
      return job;
    }

    private emitMuscleEvent(type: string, detail: unknown = null): void {
      this.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
    }
  }
  return Muscles;
}
