// Loading feature: load() / addition of figures, the `asf` + `amc` + `frame-rate` attributes, and
// the `load` and `error` events.
//
// A load parses everything before touching the scene: if any file is bad, the `error` event fires,
// the promise rejects, and whatever was playing keeps playing.

import { figureColor } from '../../render/index.ts';
import { type ClipInput, DEFAULT_FRAME_RATE, loadClip, type SinewErrorDetail, toErrorDetail } from '../clip.ts';

/** `progress` event detail while a load reads its files (record() sends phase 'record'). */
export interface LoadProgressDetail {
  phase: 'load';
  /** Bytes read so far, all files of this load together. */
  done: number;
  /** Bytes expected; 0 while some server has not said how many. */
  total: number;
}
import { type FigureInfo, PlayerFigure } from '../figures.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';

export interface LoadOptions {
  /** Keep the figures already loaded and add these beside them (default: replace them). */
  add?: boolean;
  /** Frame rate (Hz) for motions that do not say otherwise; default the `frame-rate` attribute or 120. */
  frameRate?: number;
}

export interface LoadEventDetail {
  /** Every figure now loaded. */
  figures: FigureInfo[];
  /** The figures this load added. */
  added: FigureInfo[];
}

export interface LoadingApi {
  /** True while a load() is fetching or parsing (`loading` is the lazy/eager attribute's property). */
  readonly busy: boolean;
  load(input: ClipInput | ClipInput[], options?: LoadOptions): Promise<FigureInfo[]>;
  readonly figures: FigureInfo[];
  removeFigure(index: number): void;
  clear(): void;
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function LoadingFeature<T extends PlayerConstructor<SinewPlayerBase>>(Base: T) {
  abstract class Loading extends Base implements LoadingApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'asf', 'amc', 'frame-rate'];
    }

    private pendingLoads = 0;
    private statusElement: HTMLDivElement | null = null;
    private statusTimer = 0;

    /** True while a load() is fetching or parsing. */
    get busy(): boolean {
      return this.pendingLoads > 0;
    }

    /** Increments per replacing load: an older replacing load that finishes late is dropped. */
    private replaceGeneration = 0;
    /** Aborted when a replacing load() or clear() supersedes the loads in flight. */
    private replaceAbort = new AbortController();
    private attributeLoadQueued = false;

    get figures(): FigureInfo[] {
      return this.playerFigures.map((f) => f.info);
    }

    /**
     * Load one skeleton+motion pair or several (side by side). Each part may be file text, a
     * File/Blob or a URL. Resolves with the figures now loaded; rejects (and fires `error`) on a bad
     * file, leaving the current figures as they were.
     */
    async load(input: ClipInput | ClipInput[], options: LoadOptions = {}): Promise<FigureInfo[]> {
      const inputs = Array.isArray(input) ? input : [input];
      const add = options.add === true;
      const generation = add ? this.replaceGeneration : ++this.replaceGeneration;
      // A replacing load cancels the downloads of the loads it supersedes (attributes changed again).
      if (!add) {
        this.replaceAbort.abort();
        this.replaceAbort = new AbortController();
      }
      const signal = this.replaceAbort.signal;
      const frameRate = options.frameRate ?? this.attributeFrameRate();
      let clips;
      this.setPending(+1);
      try {
        if (inputs.length === 0) throw new Error('load() was given no clips');
        const progress = this.progressReporter(inputs.length * 2);
        clips = await Promise.all(
          inputs.map((input, i) =>
            loadClip({ frameRate, ...input }, signal, (part, l, t) => progress(i * 2 + (part === 'amc' ? 1 : 0), l, t)),
          ),
        );
      } catch (error) {
        this.setPending(-1);
        if (signal.aborted) throw new DOMException('A newer load() replaced this one', 'AbortError');
        const detail = toErrorDetail(error);
        // Cancelable: a page that shows errors itself calls preventDefault(); otherwise the element
        // shows the message over its view (showLoadError).
        const event = new CustomEvent<SinewErrorDetail>('error', {
          detail,
          bubbles: true,
          composed: true,
          cancelable: true,
        });
        this.dispatchEvent(event);
        if (!event.defaultPrevented) this.showLoadError(detail);
        throw error;
      }
      this.setPending(-1);
      if (generation !== this.replaceGeneration) {
        throw new DOMException('A newer load() replaced this one', 'AbortError');
      }
      const kept = add ? this.playerFigures : [];
      const used = new Set(kept.map((f) => f.color));
      let colorIndex = 0;
      const nextColor = () => {
        // First palette colour no kept figure uses (then cycle).
        for (let k = 0; k < 64; k++) {
          const c = figureColor(colorIndex++);
          if (!used.has(c) || k >= 6) {
            used.add(c);
            return c;
          }
        }
        return figureColor(0);
      };
      const created = clips.map((clip, i) => new PlayerFigure(clip, nextColor(), kept.length + i));
      this.setFigures([...kept, ...created]);
      this.clipsLoaded(!add);
      const detail: LoadEventDetail = { figures: this.figures, added: created.map((f) => f.info) };
      this.dispatchEvent(new CustomEvent<LoadEventDetail>('load', { detail, bubbles: true, composed: true }));
      return detail.figures;
    }

    removeFigure(index: number): void {
      const list = this.playerFigures;
      if (index < 0 || index >= list.length) return;
      this.setFigures(list.filter((_, i) => i !== index));
      this.clipsLoaded(false);
    }

    clear(): void {
      this.replaceGeneration++;
      this.replaceAbort.abort();
      this.replaceAbort = new AbortController();
      this.setFigures([]);
      this.clipsLoaded(true);
    }

    /** `progress` events ({phase: 'load', done, total} bytes) for `sources` files read in parallel. */
    private progressReporter(sources: number): (source: number, loaded: number, total: number) => void {
      const loaded = new Float64Array(sources);
      const totals = new Float64Array(sources);
      return (source, l, t) => {
        loaded[source] = l;
        totals[source] = t;
        let done = 0;
        let total = 0;
        let allKnown = true;
        for (let i = 0; i < sources; i++) {
          done += loaded[i];
          total += totals[i];
          // Inline text reports nothing (counts as 0 of 0); a download without a size makes it unknown.
          if (totals[i] === 0 && loaded[i] > 0) allKnown = false;
        }
        const detail: LoadProgressDetail = { phase: 'load', done, total: allKnown ? total : 0 };
        this.dispatchEvent(new CustomEvent<LoadProgressDetail>('progress', { detail, bubbles: true, composed: true }));
      };
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if ((name === 'asf' || name === 'amc') && old !== value) this.queueAttributeLoad();
    }

    override connectedCallback(): void {
      super.connectedCallback();
      if (this.getAttribute('asf') && this.getAttribute('amc') && this.playerFigures.length === 0) {
        this.queueAttributeLoad();
      }
    }

    /**
     * Both attributes usually change together: load once, after the current task. Held back while
     * deferHeavyWork says so (a lazy player far from the viewport); call again when that changes.
     */
    protected override queueAttributeLoad(): void {
      if (this.attributeLoadQueued) return;
      this.attributeLoadQueued = true;
      queueMicrotask(() => {
        this.attributeLoadQueued = false;
        const asf = this.getAttribute('asf');
        const amc = this.getAttribute('amc');
        if (!asf || !amc || !this.isConnected || this.deferHeavyWork) return;
        // The error event already reports failures; attribute loads have no caller to reject to.
        this.load({ asf, amc }).catch(() => {});
      });
    }

    /** A small "Loading…" pill, shown only when a load takes long enough to notice (150 ms). */
    private setPending(delta: number): void {
      this.pendingLoads += delta;
      if (!this.statusElement) {
        this.statusElement = document.createElement('div');
        this.statusElement.className = 'status';
        this.statusElement.setAttribute('part', 'status');
        this.statusElement.setAttribute('role', 'status');
        this.statusElement.textContent = 'Loading motion…';
        this.overlay.append(this.statusElement);
      }
      const status = this.statusElement;
      clearTimeout(this.statusTimer);
      if (this.pendingLoads > 0) this.statusTimer = window.setTimeout(() => (status.dataset.show = 'true'), 150);
      else status.dataset.show = 'false';
    }

    private attributeFrameRate(): number {
      const v = Number(this.getAttribute('frame-rate'));
      return v > 0 && Number.isFinite(v) ? v : DEFAULT_FRAME_RATE;
    }
  }
  return Loading;
}
