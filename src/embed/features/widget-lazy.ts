// Widget feature: many players on one page stay cheap.
//
//   loading="lazy"   nothing heavy starts before the player comes within NEAR_MARGIN_PX of the
//                    viewport: no clip fetch (asf/amc attributes wait), no WebGL context, hence no
//                    anatomy asset and no muscle worker either. Explicit calls (load(), toBlob(),
//                    record()) still work. Default "eager" (as for <img>).
//   off screen       a playing player that leaves the viewport pauses, and resumes when it is back
//                    (unless someone played or paused it in between).
//   far away         a player outside the near zone for RELEASE_AFTER_MS gives its WebGL context back
//                    (browsers allow about 16 per page); the camera view is kept and the scene is
//                    rebuilt when it comes near again.
//
// The page's players share two IntersectionObservers (near zone, viewport) instead of two each.

import type { Orbit, Stage } from '../../render/index.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';
import type { CameraApi } from './camera.ts';
import type { LoadingApi } from './loading.ts';
import type { PlaybackApi } from './playback.ts';

type Needs = SinewPlayerBase & PlaybackApi & CameraApi & LoadingApi;

/** How close (CSS px) to the viewport a lazy player starts loading. */
export const NEAR_MARGIN_PX = 200;
/** How long a player stays outside the near zone before its WebGL context is released. */
export const RELEASE_AFTER_MS = 4000;
/** How long a lost WebGL context may take to come back before the player builds a new one. */
export const RESTORE_WAIT_MS = 1000;

export type LoadingMode = 'lazy' | 'eager';

export interface LazyApi {
  /** The `loading` attribute: 'lazy' or 'eager' (default). */
  loading: LoadingMode;
  /** True while the player holds a WebGL context (diagnostics: lazy and far players hold none). */
  readonly rendererActive: boolean;
}

type Watch = (entry: IntersectionObserverEntry) => void;

/** One IntersectionObserver per margin for all players of the page. */
class SharedObserver {
  private observer: IntersectionObserver | null = null;
  private readonly watchers = new Map<Element, Watch>();

  constructor(private readonly rootMargin: string) {}

  watch(target: Element, callback: Watch): void {
    this.observer ??= new IntersectionObserver(
      (entries) => {
        for (const entry of entries) this.watchers.get(entry.target)?.(entry);
      },
      { rootMargin: this.rootMargin },
    );
    this.watchers.set(target, callback);
    this.observer.observe(target);
  }

  unwatch(target: Element): void {
    this.watchers.delete(target);
    this.observer?.unobserve(target);
  }
}

const nearZone = new SharedObserver(`${NEAR_MARGIN_PX}px`);
const viewport = new SharedObserver('0px');

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function LazyFeature<T extends PlayerConstructor<Needs>>(Base: T) {
  abstract class Lazy extends Base implements LazyApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'loading', 'recording'];
    }

    /** Within NEAR_MARGIN_PX of the viewport; null until the observer has said. */
    private near: boolean | null = null;
    private onScreen: boolean | null = null;
    /** Paused by leaving the viewport, or an autoplay held off-screen (so coming into view plays). */
    private autoPaused = false;
    /** Inside the playback feature's autoplay (a clip loaded, or the attribute added later). */
    private autoplaying = false;
    /** An asf/amc load waits for the player to come near. */
    private heldAttributeLoad = false;
    private releaseTimer = 0;
    private restoreTimer = 0;
    /** The stage's context was lost and not restored: a new stage is built once the player is visible. */
    private stageLost = false;
    /** The camera of a released stage, restored when it is rebuilt. */
    private savedCamera: { preset: string | null; orbit: Orbit | null } | null = null;

    /** Reflects the `loading` attribute: 'lazy' or 'eager' (anything else reads as 'eager'). */
    get loading(): LoadingMode {
      return this.getAttribute('loading') === 'lazy' ? 'lazy' : 'eager';
    }

    set loading(mode: LoadingMode) {
      this.setAttribute('loading', mode === 'lazy' ? 'lazy' : 'eager');
    }

    get rendererActive(): boolean {
      return this.stage !== null;
    }

    protected override get deferHeavyWork(): boolean {
      return super.deferHeavyWork || (this.loading === 'lazy' && this.near !== true);
    }

    override connectedCallback(): void {
      super.connectedCallback();
      if (this.deferHeavyWork && this.getAttribute('asf') && this.getAttribute('amc') && this.figures.length === 0) {
        this.heldAttributeLoad = true;
      }
      nearZone.watch(this, (entry) => this.setNear(entry.isIntersecting));
      viewport.watch(this, (entry) => this.setOnScreen(entry.isIntersecting));
      this.addEventListener('play', this.clearAutoPause);
    }

    override disconnectedCallback(): void {
      super.disconnectedCallback();
      nearZone.unwatch(this);
      viewport.unwatch(this);
      this.removeEventListener('play', this.clearAutoPause);
      clearTimeout(this.releaseTimer);
      clearTimeout(this.restoreTimer);
      this.near = null;
      this.onScreen = null;
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      if (name === 'autoplay') this.asAutoplay(() => super.attributeChangedCallback(name, old, value));
      else super.attributeChangedCallback(name, old, value);
      if ((name === 'asf' || name === 'amc') && old !== value && this.deferHeavyWork) this.heldAttributeLoad = true;
      if (name === 'loading' && old !== value && !this.deferHeavyWork) this.startHeldWork();
      // A context lost for good during a recording is replaced once the recording has ended.
      if (name === 'recording' && value === null && this.onScreen === true) this.rebuildLostStage();
    }

    protected override stageCreated(stage: Stage): void {
      super.stageCreated(stage);
      this.stageLost = false;
      stage.onContextLost = () => this.contextLost(stage);
      stage.onContextRestored = () => {
        clearTimeout(this.restoreTimer);
        this.requestRender(); // three.js rebuilt its GL state; only a new frame shows it
      };
      const saved = this.savedCamera;
      this.savedCamera = null;
      if (!saved || this.playerFigures.length === 0) return;
      // The camera feature framed this scene already (for the first stage); put the user's view back.
      if (saved.preset) this.setCameraPreset(saved.preset as never, { instant: true });
      else if (saved.orbit) stage.rig.setOrbit(saved.orbit, true);
    }

    /**
     * An `autoplay` player plays when it is visible: one that loads off-screen (further down a long
     * page, or before the observer has said where it is) holds its autoplay until it scrolls into
     * view, so a teaching page does not run every widget at once. A play() the page asks for itself
     * is not held.
     */
    override play(): void {
      if (this.autoplaying && this.onScreen !== true) {
        this.autoPaused = true;
        return;
      }
      super.play();
    }

    /** A pause() anyone asks for (a link's time, the page) cancels an autoplay held off-screen. */
    override pause(): void {
      super.pause();
      this.autoPaused = false;
    }

    private asAutoplay(run: () => void): void {
      this.autoplaying = true;
      try {
        run();
      } finally {
        this.autoplaying = false;
      }
    }

    protected override clipsLoaded(replaced: boolean): void {
      this.asAutoplay(() => super.clipsLoaded(replaced));
      // Near but not yet visible: build the scene and draw once now, so it is ready when it scrolls in.
      if (this.near && this.playerFigures.length > 0 && !this.stage) this.renderNow();
    }

    private setNear(near: boolean): void {
      if (near === this.near) return;
      this.near = near;
      clearTimeout(this.releaseTimer);
      if (near) this.startHeldWork();
      else this.releaseTimer = window.setTimeout(() => this.release(), RELEASE_AFTER_MS);
    }

    private startHeldWork(): void {
      if (this.heldAttributeLoad) {
        this.heldAttributeLoad = false;
        this.queueAttributeLoad();
      }
      this.requestRender();
    }

    /**
     * A lost context leaves the view blank until someone draws on a live one: wait a moment for the
     * browser to restore it (a GPU reset), else (it reclaimed the context for another) build a new
     * stage on a fresh canvas with the same camera, now if the player is on screen, else once it is.
     */
    private contextLost(stage: Stage): void {
      clearTimeout(this.restoreTimer);
      this.restoreTimer = window.setTimeout(() => {
        if (this.stage !== stage || !stage.contextLost) return;
        this.stageLost = true;
        if (this.onScreen === true) this.rebuildLostStage();
      }, RESTORE_WAIT_MS);
    }

    private rebuildLostStage(): void {
      if (!this.stageLost || !this.stage || this.hasAttribute('recording')) return;
      this.stageLost = false;
      this.savedCamera = { preset: this.cameraPreset, orbit: this.cameraOrbit };
      this.destroyStage();
      this.requestRender();
    }

    private setOnScreen(onScreen: boolean): void {
      if (onScreen === this.onScreen) return;
      this.onScreen = onScreen;
      if (onScreen) this.rebuildLostStage();
      if (!onScreen && !this.paused && !this.hasAttribute('recording')) {
        this.pause();
        this.autoPaused = true; // after pause(), which clears the flag
      } else if (onScreen && this.autoPaused) {
        this.autoPaused = false;
        this.play();
      }
    }

    private readonly clearAutoPause = (): void => {
      this.autoPaused = false;
    };

    /** Give the WebGL context back while far from the viewport (never mid-recording). */
    private release(): void {
      if (this.near || !this.stage || this.hasAttribute('recording')) return;
      this.savedCamera = { preset: this.cameraPreset, orbit: this.cameraOrbit };
      this.destroyStage();
    }
  }
  return Lazy;
}
