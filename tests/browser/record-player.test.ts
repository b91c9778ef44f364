// Recording from the real <sinew-player> of the built app (the bundled clip 60_01): player.record()
// to MP4 and MPEG-1, probed from the bytes in Node, decoded by the recording lab's own ffmpeg.wasm,
// and compared frame by frame with the player's own renders of the same clip times, so the check
// is "frame k shows clip time k / fps" on the real scene, not only on the synthetic one.
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { openRecordLab, type RecordLab } from '../../bench/record-lab.ts';
import type { PlayerRecordOptions } from '../../src/embed/record-feature.ts';
import type { SinewPlayerEventMap } from '../../src/embed/sinew-player.ts';
import type { RecordFormat } from '../../src/record/index.ts';
import { probeRecording } from '../../src/record/probe.ts';
import { type PageSession, useBrowserApp, waitForPlayer } from './harness.ts';
import type { RecordLabApi } from './pages/record-lab.ts';

declare const window: { recordLab: RecordLabApi };

const app = useBrowserApp();
let lab: RecordLab;

beforeAll(async () => {
  lab = await openRecordLab();
});
afterAll(async () => {
  await lab?.close();
});

const W = 160;
const H = 90;

interface AppRecording {
  base64: string;
  type: string;
  events: number;
  last: { phase: string; done: number; total: number } | null;
  attributeDuring: boolean;
  /** Frames rendered when the context was lost (see recordInApp's `loseContextAt`), else 0. */
  lostAt: number;
}

/**
 * Pauses at 0 with a fixed camera and view, then records through the element's own API. With
 * `loseContextAt`, the canvas' WebGL context is lost (WEBGL_lose_context) from the first progress
 * event with that many frames rendered, and given back in the task after its loss event (a GPU reset).
 */
function recordInApp(page: Page, options: PlayerRecordOptions, loseContextAt = 0): Promise<AppRecording> {
  return page.evaluate(
    async ([o, loseAt]) => {
      const p = sinewPlayer();
      p.pause();
      p.seek(0);
      p.viewMode = 'skeleton';
      p.setCameraPreset('front', { instant: true });
      let events = 0;
      let last: AppRecording['last'] = null;
      let attributeDuring = false;
      let lostAt = 0;
      const onProgress = (e: SinewPlayerEventMap['progress']) => {
        const d = e.detail;
        if (loseAt > 0 && lostAt === 0 && d.phase === 'record' && d.rendered >= loseAt) {
          lostAt = d.rendered;
          const canvas = p.shadowRoot!.querySelector('canvas')!;
          const ext = canvas.getContext('webgl2')!.getExtension('WEBGL_lose_context')!;
          canvas.addEventListener('webglcontextlost', () => setTimeout(() => ext.restoreContext(), 0), { once: true });
          ext.loseContext();
        }
        events++;
        last = { phase: d.phase, done: d.done, total: d.total };
        attributeDuring ||= p.hasAttribute('recording');
      };
      p.addEventListener('progress', onProgress);
      try {
        const blob = await p.record(o);
        const bytes = new Uint8Array(await blob.arrayBuffer());
        let bin = '';
        for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
        return { base64: btoa(bin), type: blob.type, events, last, attributeDuring, lostAt };
      } finally {
        p.removeEventListener('progress', onProgress);
      }
    },
    [options, loseContextAt] as const,
  );
}

/** The player's own renders of clip times `times` at 640x360, box-filtered to 160x90 (as the lab decodes). */
function referenceFrames(page: Page, times: number[]): Promise<string[]> {
  return page.evaluate((ts) => {
    const p = sinewPlayer();
    const full = new Uint8Array(640 * 360 * 4);
    const small = new Uint8Array(160 * 90 * 4);
    const out: string[] = [];
    for (const t of ts) {
      p.renderFrameAt(t, 640, 360, full);
      for (let y = 0; y < 90; y++) {
        for (let x = 0; x < 160; x++) {
          for (let c = 0; c < 4; c++) {
            let sum = 0;
            for (let dy = 0; dy < 4; dy++)
              for (let dx = 0; dx < 4; dx++) sum += full[((y * 4 + dy) * 640 + x * 4 + dx) * 4 + c];
            small[(y * 160 + x) * 4 + c] = Math.round(sum / 16);
          }
        }
      }
      let bin = '';
      for (let i = 0; i < small.length; i += 0x8000) bin += String.fromCharCode(...small.subarray(i, i + 0x8000));
      out.push(btoa(bin));
    }
    return out;
  }, times);
}

const decodeB64 = (s: string) => new Uint8Array(Buffer.from(s, 'base64'));

/** Pixels whose colour differs by more than 40 (sum over RGB): where the figure moved. */
function changedPixels(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < W * H * 4; i += 4) {
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 40) n++;
  }
  return n;
}

/** Decoded frames `picks` (first and last far apart) each show their own clip time. */
async function checkRecording(page: Page, format: RecordFormat, rec: AppRecording, picks = [4, 56]) {
  const bytes = decodeB64(rec.base64);
  const info = probeRecording(format, bytes);
  expect(info).toMatchObject({ width: 640, height: 360, frameCount: 60, fps: 30 });
  expect(info.codec).toBe(format === 'mp4' ? 'avc1' : 'mpeg1video');
  expect(info.durationSeconds).toBeCloseTo(2, 6);
  expect(rec.last).toEqual({ phase: 'record', done: 60, total: 60 });
  expect(rec.events).toBeGreaterThan(2);
  expect(rec.attributeDuring).toBe(true);

  const id = await lab.page.evaluate(([b64, type]) => window.recordLab.importBytes(b64, type), [
    rec.base64,
    rec.type,
  ] as const);
  const decoded = await lab.page.evaluate(([i, f, k]) => window.recordLab.decodeFrames(i, f, k), [
    id,
    format,
    picks,
  ] as const);
  expect(decoded.frames).toBe(60);
  const frames = decoded.picked.map(decodeB64);
  // Far apart: the dancer moved.
  expect(changedPixels(frames[0], frames[frames.length - 1])).toBeGreaterThan(60);
  // Each decoded frame k matches the player's render of k/30 better than its renders 2 frames earlier
  // or later (a frame off by one would be halfway to those), and far better than 4 frames away.
  // Not zero: lossy coding blurs the thin bones' edges.
  for (let i = 0; i < picks.length; i++) {
    const k = picks[i];
    const refs = (
      await referenceFrames(
        page,
        [k - 4, k - 2, k, k + 2, k + 4].map((f) => f / 30),
      )
    ).map(decodeB64);
    const [far0, near0, exact, near1, far1] = refs.map((r) => changedPixels(frames[i], r));
    expect(exact).toBeLessThan(Math.min(near0, near1));
    expect(exact).toBeLessThan(0.6 * Math.min(far0, far1));
  }
}

// Rendering the real scene in software WebGL is slow on a shared 2-core machine: room for a slow run.
describe('recording the real player', { timeout: 240_000 }, () => {
  // The harness closes every page after its test: each test opens its own.
  const appPage = async (): Promise<PageSession> => {
    const s = await app.open();
    await waitForPlayer(s.page);
    return s;
  };

  it('player.record() writes 2 s of 60_01 at 30 fps, 640x360, to MP4 (ffmpeg.wasm), frame-exact', async () => {
    const s = await appPage();
    const rec = await recordInApp(s.page, {
      from: 0,
      to: 2,
      fps: 30,
      width: 640,
      height: 360,
      format: 'mp4',
      encoder: 'ffmpeg',
      camera: 'current',
    });
    expect(rec.type).toBe('video/mp4');
    await checkRecording(s.page, 'mp4', rec);
    // The element is itself again: not recording, and its view untouched.
    expect(
      await s.page.evaluate(() => {
        const p = sinewPlayer();
        return {
          recording: p.recording,
          attribute: p.hasAttribute('recording'),
          view: p.viewMode,
          preset: p.cameraPreset,
        };
      }),
    ).toEqual({ recording: false, attribute: false, view: 'skeleton', preset: 'front' });
    s.expectClean();
  });

  it('and to MPEG-1 .mpg, frame-exact', async () => {
    const s = await appPage();
    const rec = await recordInApp(s.page, { from: 0, to: 2, fps: 30, width: 640, height: 360, format: 'mpg' });
    expect(rec.type).toBe('video/mpeg');
    await checkRecording(s.page, 'mpg', rec);
    s.expectClean();
  });

  it('and to MP4 through WebCodecs (the default where available), frame-exact', async () => {
    const s = await appPage();
    const rec = await recordInApp(s.page, { from: 0, to: 2, fps: 30, width: 640, height: 360, format: 'mp4' });
    await checkRecording(s.page, 'mp4', rec);
    s.expectClean();
  });

  it('a context lost mid-recording and given back: the frame is drawn again, every frame still exact', async () => {
    const s = await appPage();
    const rec = await recordInApp(s.page, { from: 0, to: 2, fps: 30, width: 640, height: 360, format: 'mp4' }, 20);
    // The frames drawn while the context was gone would repeat the last one read (or be black).
    expect(rec.lostAt).toBeGreaterThanOrEqual(20);
    expect(rec.lostAt).toBeLessThan(50);
    await checkRecording(s.page, 'mp4', rec, [4, rec.lostAt, rec.lostAt + 1, 56]);
    s.expectClean();
  });

  it('a context lost for good mid-recording: the recording fails saying so, then the player draws again', async () => {
    const s = await appPage();
    const result = await s.page.evaluate(async () => {
      const p = sinewPlayer();
      p.pause();
      p.seek(0);
      const canvas = p.shadowRoot!.querySelector('canvas')!;
      const onProgress = (e: SinewPlayerEventMap['progress']) => {
        if (e.detail.phase !== 'record' || e.detail.rendered < 5) return;
        p.removeEventListener('progress', onProgress);
        canvas.getContext('webgl2')!.getExtension('WEBGL_lose_context')!.loseContext();
      };
      p.addEventListener('progress', onProgress);
      const frames = p.framesRendered;
      try {
        await p.record({ from: 0, to: 2, fps: 30, width: 320, height: 180, format: 'mp4' });
        return { message: 'recorded', frames };
      } catch (e) {
        return { message: `${(e as Error).name}: ${(e as Error).message}`, frames };
      }
    });
    expect(result.message).toMatch(/^RecordError: .*WebGL context.*record again/);
    // A fresh canvas and stage, drawing.
    await s.page.waitForFunction(
      (frames) => {
        const p = sinewPlayer();
        const canvas = p.shadowRoot!.querySelector('canvas')!;
        return p.framesRendered > frames && !canvas.getContext('webgl2')!.isContextLost();
      },
      result.frames,
      { timeout: 30_000 },
    );
    s.expectClean();
  });
});
