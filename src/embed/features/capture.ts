// Pixels out of the player, for recordings and tests:
// - renderFrameAt(seconds, width, height, target): the frame at a media time, at any size, as RGBA
//   rows top first (the FrameSource contract of src/record/types.ts). Done within one task: resize the
//   drawing buffer, render, read, restore and redraw the live view, so the page never shows it.
// - capturePixels(): the live view as it is now (device pixels).
// - projectJoint(figure, bone): where a joint appears, in CSS pixels from the canvas' top-left.

import { Vector3 } from 'three';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base';
import type { PlaybackApi } from './playback';

type Needs = SinewPlayerBase & PlaybackApi;

export interface CapturedPixels {
  width: number;
  height: number;
  /** RGBA, 8 bits per channel, top row first. */
  data: Uint8Array;
}

export interface CaptureApi {
  renderFrameAt(seconds: number, width: number, height: number, target: Uint8Array): void;
  capturePixels(): CapturedPixels | null;
  projectJoint(figure: number, bone: number): { x: number; y: number; visible: boolean } | null;
}

export function CaptureFeature<T extends PlayerConstructor<Needs>>(Base: T) {
  abstract class Capture extends Base implements CaptureApi {
    private rows: Uint8Array | null = null;
    private readonly point = new Vector3();

    renderFrameAt(seconds: number, width: number, height: number, target: Uint8Array): void {
      const w = Math.floor(width);
      const h = Math.floor(height);
      if (!(w > 0 && h > 0) || target.length < w * h * 4) {
        throw new RangeError(`renderFrameAt: need ${w}x${h}x4 = ${w * h * 4} bytes, got ${target.length}`);
      }
      const stage = this.ensureStage();
      if (!stage) throw new Error('renderFrameAt: the player is not in the document or has no size');
      const renderer = stage.renderer;
      const cssWidth = this.canvas.clientWidth;
      const cssHeight = this.canvas.clientHeight;
      const ratio = renderer.getPixelRatio();
      stage.setSize(w, h, 1);
      this.poseAt(seconds);
      stage.render();
      this.readInto(w, h, target);
      stage.setSize(cssWidth, cssHeight, ratio);
      this.poseAt(this.currentTime);
      stage.render();
    }

    capturePixels(): CapturedPixels | null {
      if (!this.ensureStage()) return null;
      this.renderNow();
      const gl = this.stage!.renderer.getContext();
      const width = gl.drawingBufferWidth;
      const height = gl.drawingBufferHeight;
      const data = new Uint8Array(width * height * 4);
      this.readInto(width, height, data);
      return { width, height, data };
    }

    projectJoint(figure: number, bone: number): { x: number; y: number; visible: boolean } | null {
      const f = this.playerFigures[figure];
      const stage = this.ensureStage();
      if (!f || !stage || bone < 0 || bone >= f.clip.skeleton.boneCount) return null;
      const e = f.pose.ends;
      this.point.set(e[bone * 3], e[bone * 3 + 1], e[bone * 3 + 2]);
      const out = { x: 0, y: 0, visible: false };
      const inFront = stage.project(this.point, out);
      out.visible = inFront && out.x >= 0 && out.y >= 0 && out.x < this.canvas.clientWidth && out.y < this.canvas.clientHeight;
      return out;
    }

    /** Read the drawing buffer just rendered (same task) and flip it to top-row-first. */
    private readInto(width: number, height: number, target: Uint8Array): void {
      const gl = this.stage!.renderer.getContext();
      const size = width * height * 4;
      if (!this.rows || this.rows.length < size) this.rows = new Uint8Array(size);
      const rows = this.rows;
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rows);
      const stride = width * 4;
      for (let y = 0; y < height; y++) {
        target.set(rows.subarray((height - 1 - y) * stride, (height - y) * stride), y * stride);
      }
    }
  }
  return Capture;
}
