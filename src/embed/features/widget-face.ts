// Widget feature: what a standalone player shows and says about itself.
//
//   alt       the accessible name (aria-label of the element, role 'application': the player takes
//             Space and the arrow keys while focused); default "Motion capture player"
//   poster    an image URL shown over the view until the first frame of a clip is drawn (also
//             while a lazy player waits to come near)
//   errors    a failed load shows a compact message over the view (plain text, never HTML), unless
//             the page handles the `error` event and calls preventDefault(); the next successful
//             load clears it
//   toBlob()  PNG (or `type`) of the current frame at the view's size, once the view's layers are
//             built (a skeleton view asked for right after load waits for its bone meshes, as a
//             recording does, rather than giving a picture without them)

import type { SinewErrorDetail } from '../clip.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';
import type { CaptureApi } from './capture.ts';
import type { PlaybackApi } from './playback.ts';

type Needs = SinewPlayerBase & PlaybackApi & CaptureApi;

export const DEFAULT_ALT = 'Motion capture player';

export interface WidgetFaceApi {
  alt: string;
  poster: string;
  /** The current frame as an image (default PNG), at the view's size in device pixels, once the view's layers are built. */
  toBlob(type?: string, quality?: number): Promise<Blob>;
}

const faceStyles = /* css */ `
.poster {
  position: absolute; inset: 0; width: 100%; height: 100%; object-fit: cover;
  pointer-events: none; background: #16181d;
}
.error {
  position: absolute; left: 12px; right: 12px; top: 50%; transform: translateY(-50%);
  margin: 0 auto; max-width: 44em; padding: 10px 14px; border-radius: 10px;
  background: rgba(60, 20, 24, 0.92); border: 1px solid rgba(255, 120, 120, 0.35); color: #ffd9d9;
  font: 13px/1.4 var(--sinew-font); white-space: pre-wrap; overflow-wrap: anywhere;
  max-height: calc(100% - 24px); overflow: auto;
}
`;

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function WidgetFaceFeature<T extends PlayerConstructor<Needs>>(Base: T) {
  abstract class WidgetFace extends Base implements WidgetFaceApi {
    static override get observedAttributes(): string[] {
      return [...super.observedAttributes, 'alt', 'poster'];
    }

    private readonly internals: ElementInternals | null;
    private posterImage: HTMLImageElement | null = null;
    /** Set once a frame with figures was drawn: the poster has done its job. */
    private drewClip = false;
    private errorBox: HTMLDivElement | null = null;

    // A mixin's constructor must take `...args: any[]` (TypeScript's rule for mixin classes).
    // eslint-disable-next-line @typescript-eslint/no-explicit-any -- see above
    constructor(...args: any[]) {
      // eslint-disable-next-line @typescript-eslint/no-unsafe-argument -- the same args, passed on
      super(...args);
      const style = document.createElement('style');
      style.textContent = faceStyles;
      this.shadow.append(style);
      // ElementInternals carries the role and name without writing attributes onto the page's element.
      this.internals = typeof this.attachInternals === 'function' ? this.attachInternals() : null;
      this.applyAlt();
      this.addEventListener('load', () => this.hideError());
    }

    get alt(): string {
      return this.getAttribute('alt') ?? '';
    }

    set alt(text: string) {
      this.setAttribute('alt', String(text));
    }

    get poster(): string {
      return this.getAttribute('poster') ?? '';
    }

    set poster(url: string) {
      if (url) this.setAttribute('poster', String(url));
      else this.removeAttribute('poster');
    }

    async toBlob(type = 'image/png', quality?: number): Promise<Blob> {
      await this.whenViewSettled();
      // Read back from WebGL right after drawing (capturePixels renders first), then encode in 2D:
      // canvas.toBlob on the WebGL canvas itself would see an empty buffer once the frame was shown.
      const shot = this.capturePixels();
      if (!shot) throw new Error('toBlob: the player is not in the document or has no size');
      const image = new ImageData(
        new Uint8ClampedArray(shot.data.buffer as ArrayBuffer, shot.data.byteOffset, shot.data.byteLength),
        shot.width,
        shot.height,
      );
      if (typeof OffscreenCanvas !== 'undefined') {
        const canvas = new OffscreenCanvas(shot.width, shot.height);
        canvas.getContext('2d')!.putImageData(image, 0, 0);
        return canvas.convertToBlob({ type, quality });
      }
      const canvas = document.createElement('canvas');
      canvas.width = shot.width;
      canvas.height = shot.height;
      canvas.getContext('2d')!.putImageData(image, 0, 0);
      return new Promise((resolve, reject) => {
        canvas.toBlob(
          (blob) => (blob ? resolve(blob) : reject(new Error('toBlob: the browser could not encode the frame'))),
          type,
          quality,
        );
      });
    }

    override attributeChangedCallback(name: string, old: string | null, value: string | null): void {
      super.attributeChangedCallback(name, old, value);
      if (name === 'alt') this.applyAlt();
      if (name === 'poster' && old !== value) this.applyPoster();
    }

    protected override showLoadError(detail: SinewErrorDetail): void {
      super.showLoadError(detail);
      if (!this.errorBox) {
        this.errorBox = document.createElement('div');
        this.errorBox.className = 'error';
        this.errorBox.setAttribute('part', 'error');
        this.errorBox.setAttribute('role', 'alert');
        this.overlay.append(this.errorBox);
      }
      this.errorBox.textContent = detail.message;
      this.errorBox.hidden = false;
    }

    /** The message shown over the view, or '' (for tests and pages that want to know). */
    get errorMessage(): string {
      return this.errorBox && !this.errorBox.hidden ? (this.errorBox.textContent ?? '') : '';
    }

    protected override tick(now: number, dt: number): boolean {
      const more = super.tick(now, dt);
      // Runs inside the frame that draws the clip, so the poster goes in the same paint.
      if (!this.drewClip && this.playerFigures.length > 0) {
        this.drewClip = true;
        if (this.posterImage) this.posterImage.hidden = true;
      }
      return more;
    }

    private hideError(): void {
      if (this.errorBox) this.errorBox.hidden = true;
    }

    private applyAlt(): void {
      const label = this.getAttribute('alt') || DEFAULT_ALT;
      if (this.internals) {
        this.internals.role = 'application';
        this.internals.ariaLabel = label;
        this.internals.ariaRoleDescription = 'motion capture player';
      } else if (this.isConnected) {
        this.setAttribute('aria-label', label);
      }
    }

    private applyPoster(): void {
      const url = this.getAttribute('poster');
      if (!url) {
        this.posterImage?.remove();
        this.posterImage = null;
        return;
      }
      if (!this.posterImage) {
        this.posterImage = document.createElement('img');
        this.posterImage.className = 'poster';
        this.posterImage.setAttribute('part', 'poster');
        this.posterImage.alt = '';
        this.posterImage.decoding = 'async';
        this.viewport.insertBefore(this.posterImage, this.overlay);
      }
      // A lazy player's poster loads with it, not before the page needs it.
      this.posterImage.loading = this.getAttribute('loading') === 'lazy' ? 'lazy' : 'eager';
      this.posterImage.src = url;
      this.posterImage.hidden = this.drewClip;
    }
  }
  return WidgetFace;
}
