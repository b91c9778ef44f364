// Built-in controls (attribute `controls`): a slim transport bar (play, step, time, scrubber, frame
// number, speed, loop) and two toolbars (view modes, camera presets). They drive the element only
// through its public API and follow it through its events, like any page script would.
// Compact where the player is small (a widget in a column, an iframe): the toolbars turn into two
// menus and the transport drops what does not fit (container queries in ../styles.ts).

import { CAMERA_PRESETS, type CameraPreset } from '../../render/index.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';
import type { CameraApi } from './camera.ts';
import type { LoadingApi } from './loading.ts';
import type { PlaybackApi } from './playback.ts';
import type { ViewApi } from './view.ts';

type Needs = SinewPlayerBase & PlaybackApi & ViewApi & CameraApi & LoadingApi;

export const SPEEDS: readonly number[] = [0.1, 0.25, 0.5, 0.75, 1, 1.5, 2, 3, 4];

const ICONS = {
  play: 'M8 5.5v13a1 1 0 0 0 1.5.86l10.2-6.5a1 1 0 0 0 0-1.72L9.5 4.64A1 1 0 0 0 8 5.5z',
  pause: 'M6.5 5h3.5v14H6.5zM14 5h3.5v14H14z',
  back: 'M6 6h2v12H6zm3.5 6 8.5 6V6z',
  forward: 'M16 6h2v12h-2zM6 18l8.5-6L6 6z',
  loop: 'M7 7h10v3l4-4-4-4v3H5v6h2V7zm10 10H7v-3l-4 4 4 4v-3h12v-6h-2v4z',
} as const;

const CAMERA_LABELS: Record<CameraPreset, string> = { front: 'Front', side: 'Side', top: 'Top', follow: 'Follow' };

function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  props: Partial<HTMLElementTagNameMap[K]> = {},
  ...children: Node[]
): HTMLElementTagNameMap[K] {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
}

function icon(name: keyof typeof ICONS): SVGSVGElement {
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('viewBox', '0 0 24 24');
  svg.setAttribute('aria-hidden', 'true');
  const path = document.createElementNS('http://www.w3.org/2000/svg', 'path');
  path.setAttribute('d', ICONS[name]);
  svg.append(path);
  return svg;
}

/** m:ss.cc (or h:mm:ss.cc), tabular. */
export function formatTime(seconds: number): string {
  // Whole centiseconds first (3.4 is 339.99999 cs in binary; the epsilon keeps it 3.40).
  const total = Math.floor(Math.max(0, seconds) * 100 + 1e-6);
  const whole = Math.floor(total / 100);
  const cs = total % 100;
  const h = Math.floor(whole / 3600);
  const m = Math.floor((whole % 3600) / 60);
  const sec = whole % 60;
  const mm = h > 0 ? String(m).padStart(2, '0') : String(m);
  return `${h > 0 ? `${h}:` : ''}${mm}:${String(sec).padStart(2, '0')}.${String(cs).padStart(2, '0')}`;
}

/** The controls' elements (built on the first `controls`). Written out: an inferred type would go through
 * HTMLElementTagNameMap, which names <sinew-player>, whose class is composed from this feature. */
interface ControlsUi {
  transport: HTMLDivElement;
  views: HTMLDivElement;
  viewGroup: HTMLDivElement;
  viewSelect: HTMLSelectElement;
  cameras: HTMLDivElement;
  cameraButtons: Map<CameraPreset, HTMLButtonElement>;
  cameraSelect: HTMLSelectElement;
  play: HTMLButtonElement;
  current: HTMLSpanElement;
  total: HTMLSpanElement;
  scrub: HTMLInputElement;
  frame: HTMLSpanElement;
  speed: HTMLSelectElement;
  loop: HTMLButtonElement;
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function ControlsFeature<T extends PlayerConstructor<Needs>>(Base: T) {
  abstract class Controls extends Base {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'controls'];
    }

    private ui: ControlsUi | null = null;
    private scrubbing = false;
    private resumeAfterScrub = false;

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (name === 'controls') this.showControls(value !== null);
    }

    private showControls(on: boolean): void {
      if (on && !this.ui) {
        this.ui = this.buildUi();
        this.refreshAll();
      }
      if (!this.ui) return;
      for (const part of [this.ui.transport, this.ui.views, this.ui.cameras]) part.hidden = !on;
    }

    private buildUi(): ControlsUi {
      const transport = this.buildTransport();
      const views = this.buildViewToolbar();
      const cameras = this.buildCameraToolbar();
      this.overlay.append(views.views, cameras.cameras, transport.transport);
      this.refreshOnEvents();
      return { ...transport, ...views, ...cameras };
    }

    /** The transport bar, wired to the player's API. */
    private buildTransport(): Pick<
      ControlsUi,
      'transport' | 'play' | 'current' | 'total' | 'scrub' | 'frame' | 'speed' | 'loop'
    > {
      const play = el('button', { className: 'play', title: 'Play (Space)' }, icon('play'));
      play.setAttribute('aria-label', 'Play');
      play.setAttribute('part', 'play-button');
      const back = el('button', { title: 'Previous frame (,)', className: 'step' }, icon('back'));
      back.setAttribute('aria-label', 'Previous frame');
      const forward = el('button', { title: 'Next frame (.)', className: 'step' }, icon('forward'));
      forward.setAttribute('aria-label', 'Next frame');
      const current = el('span', { className: 'current', textContent: formatTime(0) });
      const total = el('span', { className: 'total', textContent: ` / ${formatTime(0)}` });
      const time = el('span', { className: 'time' }, current, total);
      const scrub = el('input', { type: 'range', min: '0', max: '0', step: 'any', value: '0', className: 'scrub' });
      scrub.setAttribute('aria-label', 'Seek');
      scrub.setAttribute('part', 'scrubber');
      const frame = el('span', { className: 'frame', textContent: 'frame 0 / 0' });
      frame.setAttribute('part', 'frame-label');
      const speed = el('select', { title: 'Playback speed' });
      speed.setAttribute('aria-label', 'Playback speed');
      for (const s of SPEEDS) speed.append(el('option', { value: String(s), textContent: `${s}x` }));
      const loop = el('button', { title: 'Loop (L)', className: 'loop' }, icon('loop'));
      loop.setAttribute('aria-label', 'Loop');
      const transport = el('div', { className: 'transport' }, back, play, forward, time, scrub, frame, speed, loop);
      transport.setAttribute('part', 'transport');

      play.addEventListener('click', () => this.togglePlay());
      back.addEventListener('click', () => this.stepFrame(-1));
      forward.addEventListener('click', () => this.stepFrame(1));
      loop.addEventListener('click', () => (this.loop = !this.loop));
      speed.addEventListener('change', () => (this.playbackRate = Number(speed.value)));
      scrub.addEventListener('pointerdown', () => {
        if (this.scrubbing) return;
        this.scrubbing = true;
        this.resumeAfterScrub = !this.paused;
        this.pause();
      });
      const endScrub = () => {
        if (!this.scrubbing) return;
        this.scrubbing = false;
        if (this.resumeAfterScrub) this.play();
      };
      scrub.addEventListener('pointerup', endScrub);
      scrub.addEventListener('change', endScrub);
      scrub.addEventListener('input', () => this.seek(Number(scrub.value)));

      return { transport, play, current, total, scrub, frame, speed, loop };
    }

    /** The view-mode toolbar: a button group (filled in by refreshViews) and its compact menu. */
    private buildViewToolbar(): Pick<ControlsUi, 'views' | 'viewGroup' | 'viewSelect'> {
      const views = el('div', { className: 'toolbar left' });
      views.setAttribute('part', 'view-modes');
      const viewGroup = el('div', { className: 'segmented' });
      viewGroup.setAttribute('role', 'group');
      viewGroup.setAttribute('aria-label', 'View mode');
      views.append(viewGroup);

      // The compact form (CSS shows either it or the button group; the same for the cameras).
      const viewSelect = el('select', { className: 'compact-select', title: 'View mode' });
      viewSelect.setAttribute('aria-label', 'View mode');
      viewSelect.addEventListener('change', () => (this.viewMode = viewSelect.value));
      views.append(viewSelect);
      return { views, viewGroup, viewSelect };
    }

    /** The camera-preset toolbar: a button per preset and its compact menu. */
    private buildCameraToolbar(): Pick<ControlsUi, 'cameras' | 'cameraButtons' | 'cameraSelect'> {
      const cameras = el('div', { className: 'toolbar right' });
      cameras.setAttribute('part', 'camera-presets');
      const cameraGroup = el('div', { className: 'segmented' });
      cameraGroup.setAttribute('role', 'group');
      cameraGroup.setAttribute('aria-label', 'Camera');
      const cameraButtons = new Map<CameraPreset, HTMLButtonElement>();
      for (const preset of CAMERA_PRESETS) {
        const b = el('button', { textContent: CAMERA_LABELS[preset], title: `${CAMERA_LABELS[preset]} view` });
        b.dataset.preset = preset;
        b.addEventListener('click', () => this.setCameraPreset(preset));
        cameraButtons.set(preset, b);
        cameraGroup.append(b);
      }
      cameras.append(cameraGroup);
      const cameraSelect = el('select', { className: 'compact-select', title: 'Camera' });
      cameraSelect.setAttribute('aria-label', 'Camera');
      // Shown while the view is the reader's own orbit (no preset).
      cameraSelect.append(el('option', { value: '', textContent: 'Camera', disabled: true }));
      for (const preset of CAMERA_PRESETS)
        cameraSelect.append(el('option', { value: preset, textContent: CAMERA_LABELS[preset] }));
      cameraSelect.addEventListener('change', () => {
        if (cameraSelect.value) this.setCameraPreset(cameraSelect.value as CameraPreset);
      });
      cameras.append(cameraSelect);
      return { cameras, cameraButtons, cameraSelect };
    }

    /** Follows the player through its events, like any page script would. */
    private refreshOnEvents(): void {
      const refreshTime = () => this.refreshTime();
      this.addEventListener('timeupdate', refreshTime);
      this.addEventListener('play', () => this.refreshPlay());
      this.addEventListener('pause', () => this.refreshPlay());
      this.addEventListener('ratechange', () => this.refreshRate());
      this.addEventListener('loopchange', () => this.refreshLoop());
      this.addEventListener('load', () => this.refreshAll());
      this.addEventListener('viewmodechange', () => this.refreshViews());
      this.addEventListener('viewmodeschange', () => this.refreshViews());
      this.addEventListener('camerachange', () => this.refreshCamera());
    }

    private refreshAll(): void {
      this.refreshTime();
      this.refreshPlay();
      this.refreshRate();
      this.refreshLoop();
      this.refreshViews();
      this.refreshCamera();
    }

    private refreshTime(): void {
      const ui = this.ui;
      if (!ui) return;
      const t = this.currentTime;
      const d = this.duration;
      ui.current.textContent = formatTime(t);
      ui.total.textContent = ` / ${formatTime(d)}`;
      ui.scrub.max = String(d);
      if (!this.scrubbing) ui.scrub.value = String(t);
      ui.scrub.style.setProperty('--progress', `${d > 0 ? (t / d) * 100 : 0}%`);
      const n = this.frameCount;
      ui.frame.textContent = `frame ${n ? this.currentFrame + 1 : 0} / ${n}`;
    }

    private refreshPlay(): void {
      const ui = this.ui;
      if (!ui) return;
      const paused = this.paused;
      ui.play.replaceChildren(icon(paused ? 'play' : 'pause'));
      ui.play.setAttribute('aria-label', paused ? 'Play' : 'Pause');
      ui.play.title = paused ? 'Play (Space)' : 'Pause (Space)';
      this.refreshTime();
    }

    private refreshRate(): void {
      const ui = this.ui;
      if (!ui) return;
      const rate = this.playbackRate;
      if (!SPEEDS.includes(rate) && !Array.from(ui.speed.options).some((o) => Number(o.value) === rate)) {
        ui.speed.append(el('option', { value: String(rate), textContent: `${Number(rate.toFixed(2))}x` }));
      }
      ui.speed.value = String(rate);
    }

    private refreshLoop(): void {
      this.ui?.loop.setAttribute('aria-pressed', String(this.loop));
    }

    private refreshViews(): void {
      const ui = this.ui;
      if (!ui) return;
      const current = this.viewMode;
      ui.viewSelect.replaceChildren(
        ...this.viewModes.map((mode) => el('option', { value: mode.id, textContent: mode.label })),
      );
      ui.viewSelect.value = current;
      ui.viewGroup.replaceChildren(
        ...this.viewModes.map((mode) => {
          const b = el('button', { textContent: mode.label, title: `${mode.label} view` });
          b.dataset.mode = mode.id;
          b.setAttribute('aria-pressed', String(mode.id === current));
          b.addEventListener('click', () => (this.viewMode = mode.id));
          return b;
        }),
      );
    }

    private refreshCamera(): void {
      const ui = this.ui;
      if (!ui) return;
      const preset = this.cameraPreset;
      for (const [p, b] of ui.cameraButtons) b.setAttribute('aria-pressed', String(p === preset));
      ui.cameraSelect.value = preset ?? '';
    }
  }
  return Controls;
}
