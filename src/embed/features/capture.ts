// Pixels out of the player, for recordings and tests:
// - renderFrameAt(seconds, width, height, target): the frame at a media time, at any size, as RGBA
//   rows top first (the FrameSource contract of src/record/types.ts). Done within one task: resize the
//   drawing buffer, render, read, restore and redraw the live view, so the page never shows it.
// - capturePixels(): the live view as it is now (device pixels).
// - projectJoint(figure, bone): where a joint appears, in CSS pixels from the canvas' top-left.

import { Color, Fog, Vector3 } from 'three';

import { FOLLOW_TAU, type Stage } from '../../render/index.ts';
import type { PlayerConstructor, SinewPlayerBase } from '../player-base.ts';
import type { PlaybackApi } from './playback.ts';

type Needs = SinewPlayerBase & PlaybackApi;

/**
 * How long a recording waits for a WebGL context the browser took mid-frame (a GPU reset gives it
 * back within about a second; one reclaimed for another page's context never comes back).
 */
const LOST_CONTEXT_WAIT_MS = 5000;

export interface CapturedPixels {
  width: number;
  height: number;
  /** RGBA, 8 bits per channel, top row first. */
  data: Uint8Array;
}

/** A run of frames at a fixed rate (the recorder's FrameSource, src/record/types.ts). */
export interface RecordingSource {
  readonly width: number;
  readonly height: number;
  readonly frameCount: number;
  renderFrame(k: number, target: Uint8Array): Promise<void>;
  /** Puts the live view back (camera, pose, size). */
  dispose(): void;
}

export interface RecordingSourceRequest {
  width: number;
  height: number;
  /** Clip time of frame 0, seconds; frame k shows start + k / fps. */
  start: number;
  fps: number;
  frameCount: number;
  /** Scene background for the recording, '#rgb' or '#rrggbb'; default: the player's own. */
  background?: string;
}

export interface CaptureApi {
  renderFrameAt(seconds: number, width: number, height: number, target: Uint8Array): void;
  createRecordingSource(init: RecordingSourceRequest): RecordingSource;
  capturePixels(): CapturedPixels | null;
  /** Resolves once every figure's view has built (or failed) the layers of the current view mode. */
  whenViewSettled(): Promise<void>;
  projectJoint(figure: number, bone: number): { x: number; y: number; visible: boolean } | null;
}

// eslint-disable-next-line max-lines-per-function -- a mixin: the rule measures the class; its methods are held to the limit
export function CaptureFeature<T extends PlayerConstructor<Needs>>(Base: T) {
  abstract class Capture extends Base implements CaptureApi {
    private rows: Uint8Array | null = null;
    private readonly point = new Vector3();

    async whenViewSettled(): Promise<void> {
      if (!this.ensureStage()) return;
      await Promise.all(this.playerFigures.map((f) => f.view?.whenSettled() ?? Promise.resolve()));
    }

    renderFrameAt(seconds: number, width: number, height: number, target: Uint8Array): void {
      this.renderOffscreen(seconds, width, height, target);
      this.restoreLiveView();
    }

    /**
     * Frames for a recording. Unlike renderFrameAt per frame, the live view is restored once at the
     * end (half the rendering), and in 'follow' the camera glides after the subject in CLIP time
     * (the live view's smoothing, advanced by 1/fps per frame), so a recording moves as playback does.
     */
    createRecordingSource(init: RecordingSourceRequest): RecordingSource {
      const stage = this.ensureStage();
      if (!stage) throw new Error('createRecordingSource: the player is not in the document or has no size');
      const follow = stage.rig.preset === 'follow';
      const savedTarget = stage.controls.target.clone();
      const savedPosition = stage.camera.position.clone();
      const blend = 1 - Math.exp(-1 / init.fps / FOLLOW_TAU);
      let followX = savedTarget.x;
      let followZ = savedTarget.z;
      let previous = -1;
      const restore = () => {
        stage.controls.target.copy(savedTarget);
        stage.camera.position.copy(savedPosition);
      };
      // A recording's own background (e.g. a green screen): the fog takes the same colour so the floor
      // still fades into it. Set once for the whole recording and put back by dispose().
      const savedBackground = stage.scene.background;
      const savedFogColor = stage.scene.fog instanceof Fog ? stage.scene.fog.color.clone() : null;
      if (init.background !== undefined) {
        if (!/^#(?:[0-9a-f]{3}|[0-9a-f]{6})$/i.test(init.background)) {
          throw new Error(`background must be a colour like '#00b140', got '${init.background}'`);
        }
        const color = new Color(init.background);
        stage.scene.background = color;
        if (stage.scene.fog instanceof Fog) stage.scene.fog.color.copy(color);
      }
      return {
        width: init.width,
        height: init.height,
        frameCount: init.frameCount,
        renderFrame: async (k, target) => {
          const t = init.start + k / init.fps;
          if (follow) {
            this.poseAt(t);
            const s = this.subject.position;
            // In order: one smoothing step per frame; out of order (a retry): jump onto the subject.
            if (k === previous + 1 && previous >= 0) {
              followX += (s.x - followX) * blend;
              followZ += (s.z - followZ) * blend;
            } else if (previous >= 0 || k > 0) {
              followX = s.x;
              followZ = s.z;
            }
            previous = k;
            stage.controls.target.set(followX, savedTarget.y, followZ);
            stage.camera.position.set(
              savedPosition.x + followX - savedTarget.x,
              savedPosition.y,
              savedPosition.z + followZ - savedTarget.z,
            );
          }
          try {
            await this.renderRecordedFrame(stage, t, init.width, init.height, target);
          } finally {
            if (follow) restore();
          }
        },
        dispose: () => {
          restore();
          stage.scene.background = savedBackground;
          if (savedFogColor && stage.scene.fog instanceof Fog) stage.scene.fog.color.copy(savedFogColor);
          this.restoreLiveView();
          this.requestRender();
        },
      };
    }

    /**
     * One recorded frame. A context lost while drawing it leaves pixels that are not the frame
     * (zeros, or the last frame read): wait for the context to come back and draw it again, or
     * fail the recording, rather than put a wrong frame in the user's video.
     */
    private async renderRecordedFrame(
      stage: Stage,
      seconds: number,
      width: number,
      height: number,
      target: Uint8Array,
    ): Promise<void> {
      this.renderOffscreen(seconds, width, height, target);
      if (!stage.contextLost) return;
      if (await stage.whenContextRestored(LOST_CONTEXT_WAIT_MS)) {
        this.renderOffscreen(seconds, width, height, target);
        if (!stage.contextLost) return;
      }
      throw new Error(
        `The browser took this player's WebGL context during the recording and did not give it back within ${LOST_CONTEXT_WAIT_MS / 1000} s: record again`,
      );
    }

    private renderOffscreen(seconds: number, width: number, height: number, target: Uint8Array): void {
      const w = Math.floor(width);
      const h = Math.floor(height);
      if (!(w > 0 && h > 0) || target.length < w * h * 4) {
        throw new RangeError(`renderFrameAt: need ${w}x${h}x4 = ${w * h * 4} bytes, got ${target.length}`);
      }
      const stage = this.ensureStage();
      if (!stage) throw new Error('renderFrameAt: the player is not in the document or has no size');
      if (!this.liveSize) {
        this.liveSize = {
          width: this.canvas.clientWidth,
          height: this.canvas.clientHeight,
          ratio: stage.renderer.getPixelRatio(),
        };
      }
      stage.setSize(w, h, 1);
      this.poseAt(seconds);
      stage.setFocus(this.subject.position, this.subject.radius);
      stage.render();
      this.readInto(w, h, target);
    }

    /** Size, pose and picture of the live view, after offscreen frames (same task: never shown). */
    private restoreLiveView(): void {
      const stage = this.stage;
      const live = this.liveSize;
      this.liveSize = null;
      if (!stage || !live) return;
      stage.setSize(live.width, live.height, live.ratio);
      this.poseAt(this.currentTime);
      stage.setFocus(this.subject.position, this.subject.radius);
      stage.render();
    }
    private liveSize: { width: number; height: number; ratio: number } | null = null;

    capturePixels(): CapturedPixels | null {
      if (!this.ensureStage() || this.stage!.contextLost) return null;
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
      this.point.set(e[bone * 3] + f.offsetX, e[bone * 3 + 1], e[bone * 3 + 2]);
      const out = { x: 0, y: 0, visible: false };
      const inFront = stage.project(this.point, out);
      out.visible =
        inFront && out.x >= 0 && out.y >= 0 && out.x < this.canvas.clientWidth && out.y < this.canvas.clientHeight;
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
