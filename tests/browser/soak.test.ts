// Soak: one page with the app (index.html in an iframe) above 8 lazy <sinew-player> widgets, used for
// a while as a reader would. Each round scrolls a widget into view (the others scroll out, and far
// ones give their WebGL context back), or uses the app; both play, scrub, change the view (muscles
// among them) and the muscle colour, record (PNG, WebM through WebCodecs, MP4 through ffmpeg.wasm,
// each probed from its bytes and decoded: a PNG as an image bitmap, a video frame by frame), and load
// good and bad files (the app by drag and drop). At the end: no page error, every recording valid,
// every bad load refused with the previous clip kept, and neither the JS heap (after a forced garbage collection) nor the GPU
// resources (live WebGL contexts and the objects in them, counted by wrapping the WebGL API) grown
// past a bound between the first and the last measurement, both taken in the same state.
//
// A video is decoded deterministically (video-frames.ts: demuxed by mediabunny, every frame decoded
// by WebCodecs and copied to memory), and every frame must show the figure, at its time, moving.
// The soak used to seek a <video> to the middle frame and draw it: three 30-minute runs each failed
// once (rounds 53 to 105) on a flat middle frame, yet those very bytes decode to the figure at every
// frame (repro/kept-webm.test.ts). Run beside this decoder for a whole 30-minute soak, that <video>
// drew transparent black for 8 of 131 videos whose every frame WebCodecs decoded to the figure, each
// time with readyState 4, all 6 frames decoded (getVideoPlaybackQuality) and 'seeked' fired within
// 4 ms (never when the seek took longer): 'seeked' says where the media pipeline is, not that the
// element has a frame to paint, and the element promises no frame-exact seek. The decoder's frames
// are the recording's, whatever else the page is doing.
//
// SINEW_SOAK_MS sets how long the simulated use runs after a warm-up of three rounds: 20 s in
// `npm test` (about a minute in all on an idle machine), 30 minutes with
// `npm run soak`.
import { writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

import type { Frame, Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';

import { probeRecording } from '../../src/record/probe.ts';
import type { RecordFormat } from '../../src/record/types.ts';
import { fixtureText, useBrowserApp } from './harness.ts';
import { DECODE_SCRIPT, type DecodedFrameStats, decodeVideoFrames } from './video-frames.ts';

const app = useBrowserApp();
const SOAK_MS = Number(process.env.SINEW_SOAK_MS) || 20_000;
const WIDGETS = 8;
/**
 * Heap growth allowed between the first and the last measurement (caches warm up once). Measured
 * (after a forced collection): +1.3 to +1.6 MB in the 20 s soak; +6.0 MB after 196 rounds and +6.1 MB
 * after 317 in two 30-minute soaks: it levels off. A leak of 20 kB a round would pass 12 MB in
 * 30 minutes.
 */
const MAX_HEAP_GROWTH_MB = 12;
/**
 * WebGL objects of one kind (buffers, textures, programs, ...) allowed to be alive at the end beyond
 * those alive at the start, over all frames' live contexts. Measured since settle() waits for every
 * view's layers and muscles: equal counts of every kind after 6 rounds (37 buffers, 15 textures, 12
 * programs, 18 vertex arrays at both). A leak of one object per round passes this in the short run
 * and fails the 30-minute one (about 150 rounds).
 */
const MAX_GL_OBJECT_GROWTH = 16;
/** Every APP_EVERY-th round uses the app instead of a widget. */
const APP_EVERY = 3;

const CLIPS = [
  'asf="clips/02/02.asf" amc="clips/02/02_01.amc"',
  'asf="clips/09/09-run.asf" amc="clips/09/09_01.amc"',
  'asf="clips/02/02.asf" amc="clips/02/02_05.amc"',
];
/** Good loads of a widget: a clip other than its own, by URL (the bundled clips). */
const GOOD_LOADS = [
  { asf: 'clips/09/09-run.asf', amc: 'clips/09/09_01.amc' },
  { asf: 'clips/02/02.asf', amc: 'clips/02/02_01.amc' },
];
/** The good drop on the app (the same each time, so the app shows it at both measurements). */
const APP_DROP = [
  { name: '09-run.asf', text: fixtureText('cmu/09/09-run.asf') },
  { name: '09_01.amc', text: fixtureText('cmu/09/09_01.amc') },
];
const BAD_DROP = [
  { name: '09-run.asf', text: fixtureText('cmu/09/09-run.asf') },
  { name: '09_bad.amc', text: ':FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0\n' },
];
const VIEWS = ['muscles', 'markers', 'sticks', 'skeleton', 'muscles-only'] as const;
const COLOURS = ['length', 'velocity', 'off'] as const;
/** Recording formats, in turn: [format, encoder]. */
const RECORDINGS: ReadonlyArray<[RecordFormat, 'auto' | 'ffmpeg']> = [
  ['png', 'auto'],
  ['webm', 'auto'],
  ['mp4', 'ffmpeg'],
];
const REC = { fps: 24, width: 320, height: 180, seconds: 0.25 } as const;
/** Least motion in a video recording: the frames' mean change from the one before (0-255), summed. */
const MIN_MOTION = 0.5;
/**
 * How long one step of a round (a recording, its decoding, a load, the settling) may take before the
 * soak fails naming it. Each takes 0.1-10 s here; a step that never ends must fail with its name and
 * what the players were doing, not run silently into the test's timeout.
 */
const STEP_MS = 90_000;
/** How long the page may take to answer the diagnosis of a stalled step before it is called busy. */
const DIAGNOSE_MS = 10_000;

/**
 * Each page-side step writes where it is to window.__soakAt before each of its awaits, so a stalled
 * step's message says which await it is in. Plain JS for the page (no helper names for tsx to wrap).
 */
const STATE_SCRIPT = `
window.__soakAt = '';
window.__soakState = async () => {
  const players = [];
  for (const p of document.querySelectorAll('sinew-player')) {
    const settled = await Promise.race([
      p.whenViewSettled().then(() => true, () => true),
      new Promise((resolve) => setTimeout(() => resolve(false), 0)),
    ]);
    const m = p.muscleLayer?.(0);
    players.push(
      (p.id || 'player') + ': ' + p.figures.length + ' figures, view ' + p.view + (settled ? '' : ' (layers pending)') +
        (p.paused ? ', paused' : ', playing') + (p.recording ? ', RECORDING' : '') +
        (p.rendererActive ? ', renderer active' : '') + ', ' + p.framesRendered + ' frames drawn' +
        (m ? ', muscles shown ' + m.framesShown + (m.client.running ? ' (one in flight)' : '') : ''),
    );
  }
  return (window.__soakAt ? 'at ' + window.__soakAt + '; ' : '') + players.join('; ');
};
`;

/** `work`'s outcome, or `late()`'s when `work` has not settled within `ms`. */
async function within<T>(work: Promise<T>, ms: number, late: () => Promise<T>): Promise<T> {
  let timer: ReturnType<typeof setTimeout> | undefined;
  const timeout = new Promise<T>((resolve, reject) => {
    timer = setTimeout(() => void late().then(resolve, reject), ms);
  });
  try {
    return await Promise.race([work, timeout]);
  } finally {
    clearTimeout(timer);
  }
}

/** What every frame's players are doing (for a stalled step's message); a page too busy to answer says so. */
async function playersState(page: Page): Promise<string> {
  const parts = await Promise.all(
    page.frames().map(async (f) => {
      const where = f === page.mainFrame() ? 'page' : 'app';
      const state = f
        .evaluate(() => (window as unknown as { __soakState: () => Promise<string> }).__soakState())
        .catch((e: unknown) => `unreadable (${String(e)})`);
      const busy = async () => `no answer within ${DIAGNOSE_MS / 1000} s (its main thread is busy)`;
      return `${where} ${await within(state, DIAGNOSE_MS, busy)}`;
    }),
  );
  return parts.join(' | ');
}

/** Runs one step of the soak, failing after STEP_MS with `what` and the players' state (see STEP_MS). */
function step<T>(page: Page, what: string, work: () => Promise<T>): Promise<T> {
  return within(work(), STEP_MS, async () => {
    throw new Error(`soak: ${what} did not finish within ${STEP_MS / 1000} s. ${await playersState(page)}`);
  });
}

/**
 * Run in every frame before its scripts (plain JS: no helper names for tsx to wrap):
 * - live WebGL objects per context, by wrapping the create and delete calls of both WebGL prototypes;
 *   window.__glCounts() sums them over the contexts not lost (a released context holds nothing);
 * - window.__recordingBytes(blob): a recording's bytes (base64), for probing and demuxing in Node;
 * - window.__pngColours(blob): a PNG decoded as an image bitmap: its size and how many distinct colours
 *   (window.__colourCount of video-frames.ts' DECODE_SCRIPT, which the page also runs);
 * - window.__decodeVideo (video-frames.ts): every frame of a video, decoded by WebCodecs.
 */
const INSTRUMENT = `
(() => {
  const KINDS = ['Buffer', 'Texture', 'Program', 'Shader', 'Framebuffer', 'Renderbuffer', 'VertexArray'];
  const live = new Map();
  const gone = new WeakSet();
  const countsOf = (gl) => {
    let c = live.get(gl);
    if (!c) {
      for (const [other] of live) if (other.isContextLost()) live.delete(other);
      c = Object.fromEntries(KINDS.map((k) => [k, 0]));
      live.set(gl, c);
    }
    return c;
  };
  for (const Ctx of [window.WebGLRenderingContext, window.WebGL2RenderingContext]) {
    if (!Ctx) continue;
    for (const k of KINDS) {
      const create = Ctx.prototype['create' + k];
      const del = Ctx.prototype['delete' + k];
      if (!create || !del) continue;
      Ctx.prototype['create' + k] = function (...a) {
        const o = create.apply(this, a);
        if (o) countsOf(this)[k]++;
        return o;
      };
      Ctx.prototype['delete' + k] = function (o) {
        if (o && !gone.has(o)) {
          gone.add(o);
          countsOf(this)[k]--;
        }
        return del.call(this, o);
      };
    }
  }
  // Contexts the browser took (not those a player gave back through WEBGL_lose_context).
  let lostEvents = 0;
  const given = new WeakSet();
  const watched = new WeakSet();
  const getContext = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (...a) {
    if (!watched.has(this)) {
      watched.add(this);
      this.addEventListener('webglcontextlost', () => given.has(this) || lostEvents++);
    }
    return getContext.apply(this, a);
  };
  for (const Ctx of [window.WebGLRenderingContext, window.WebGL2RenderingContext]) {
    if (!Ctx) continue;
    const getExtension = Ctx.prototype.getExtension;
    Ctx.prototype.getExtension = function (name) {
      const ext = getExtension.call(this, name);
      if (ext && name === 'WEBGL_lose_context' && !ext.__given) {
        const lose = ext.loseContext;
        const canvas = this.canvas;
        ext.__given = true;
        ext.loseContext = () => (given.add(canvas), lose.call(ext));
      }
      return ext;
    };
  }
  window.__glLost = () => lostEvents;
  window.__glCounts = () => {
    const sum = Object.fromEntries([['contexts', 0], ...KINDS.map((k) => [k, 0])]);
    for (const [gl, c] of live) {
      if (gl.isContextLost()) continue;
      sum.contexts++;
      for (const k of KINDS) sum[k] += c[k];
    }
    return sum;
  };
  window.__recordingBytes = async (blob) => {
    const bytes = new Uint8Array(await blob.arrayBuffer());
    let binary = '';
    for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return btoa(binary);
  };
  window.__pngColours = async (blob) => {
    const bitmap = await createImageBitmap(blob);
    try {
      const ctx = new OffscreenCanvas(bitmap.width, bitmap.height).getContext('2d');
      ctx.drawImage(bitmap, 0, 0);
      const data = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      return { width: bitmap.width, height: bitmap.height, colours: window.__colourCount(data) };
    } finally {
      bitmap.close();
    }
  };
})();
`;

type GlCounts = Record<string, number>;

interface Recording {
  format: RecordFormat;
  /** The round and the view it recorded, for the failure message. */
  round: number;
  view: string;
  base64: string;
  width: number;
  height: number;
  /** Distinct colours of the picture (PNG) or of the flattest frame (video), up to 64. */
  colours: number;
  /** Every decoded frame of a video, in presentation order; empty for a PNG. */
  frames: DecodedFrameStats[];
  /** WebGL contexts the browser took in the recording's frame so far (not given back by a player). */
  lostContexts: number;
}

interface RoundResult {
  where: string;
  recording: Recording;
  badRefused: boolean;
  kept: boolean;
  goodLoaded: boolean;
}

function soakPage(): string {
  const players = Array.from(
    { length: WIDGETS },
    (_, i) =>
      `<sinew-player id="w${i}" ${CLIPS[i % CLIPS.length]} loading="lazy" controls loop></sinew-player><div class="gap"></div>`,
  ).join('\n');
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>soak</title>
<style>body { margin: 0; } iframe { display: block; width: 780px; height: 300px; border: 0; }
sinew-player { display: block; width: 360px; height: 240px; } .gap { height: 700px; }</style>
<script type="module" src="./sinew-player.js"></script></head>
<body><iframe id="app" src="./index.html" title="Sinew"></iframe><div class="gap"></div>${players}</body></html>`;
}

async function appFrame(page: Page): Promise<Frame> {
  const handle = await page.waitForSelector('#app');
  const frame = await handle.contentFrame();
  if (!frame) throw new Error('the app iframe has no frame');
  return frame;
}

/** The app's player shows exactly these motions (its drop or link load is done). */
async function appShows(frame: Frame, motions: string[]): Promise<void> {
  await frame.waitForFunction(
    (want) =>
      document
        .querySelector('sinew-player')
        ?.figures?.map((f) => f.amcFile)
        .join() === want.join(),
    motions,
    { timeout: 60_000 },
  );
}

/** Drop files on the app's replace target, as harness.dropFiles does on a page. */
async function dropOnApp(frame: Frame, files: Array<{ name: string; text: string }>): Promise<void> {
  await frame.evaluate((files) => {
    const transfer = new DataTransfer();
    for (const f of files) transfer.items.add(new File([f.text], f.name, { type: 'text/plain' }));
    const init = { bubbles: true, cancelable: true, composed: true, dataTransfer: transfer };
    document.body.dispatchEvent(new DragEvent('dragenter', init));
    const target = document.querySelector('[data-drop="replace"]');
    if (!target) throw new Error('no drop target in the app');
    target.dispatchEvent(new DragEvent('dragover', init));
    target.dispatchEvent(new DragEvent('drop', init));
  }, files);
}

/** Use the player `selector` of `frame`: play, scrub, view and colour, then record. */
async function usePlayer(frame: Frame, selector: string, round: number): Promise<Recording> {
  // Rotated by the round and by its turn among its kind (app rounds are every APP_EVERY-th), so the
  // warm-up has every format and both the app and the widgets see every format, view and colour.
  const turn = round + Math.floor(round / APP_EVERY);
  const [format, encoder] = RECORDINGS[turn % RECORDINGS.length];
  const view = VIEWS[round % VIEWS.length];
  const what = `round ${round}: the ${format} recording of ${selector} in the ${view} view`;
  const got = await step(frame.page(), what, () =>
    frame.evaluate(
      async ({ selector, view, colour, format, encoder, rec, scrub }) => {
        const at = (where: string) => ((window as unknown as { __soakAt: string }).__soakAt = `${selector} ${where}`);
        const p = document.querySelector(selector) as HTMLElementTagNameMap['sinew-player'];
        at('record()');
        p.play();
        p.seek(p.duration * scrub);
        p.view = view;
        p.muscleColor = colour;
        p.seek(p.duration * (1 - scrub));
        p.pause();
        const from = Math.min(p.duration - rec.seconds, p.duration * scrub);
        const blob = await p.record({
          format,
          encoder,
          fps: rec.fps,
          width: rec.width,
          height: rec.height,
          from,
          to: from + rec.seconds,
        });
        at('reading the recording');
        const w = window as unknown as {
          __recordingBytes: (b: Blob) => Promise<string>;
          __pngColours: (b: Blob) => Promise<{ width: number; height: number; colours: number }>;
          __glLost: () => number;
        };
        const result = {
          base64: await w.__recordingBytes(blob),
          picture: format === 'png' ? await w.__pngColours(blob) : null,
          lostContexts: w.__glLost(),
        };
        at('');
        return result;
      },
      {
        selector,
        view,
        colour: COLOURS[turn % COLOURS.length],
        format,
        encoder,
        rec: REC,
        scrub: 0.2 + 0.6 * ((round * 0.37) % 1),
      },
    ),
  );
  const { base64, lostContexts } = got;
  if (got.picture) return { format, round, view, base64, lostContexts, ...got.picture, frames: [] };
  // Every frame, decoded deterministically in the same page (see the file's head for why not a <video>).
  const frames = await step(frame.page(), `${what}: decoding it`, () =>
    decodeVideoFrames(frame, new Uint8Array(Buffer.from(base64, 'base64'))),
  );
  const first = frames[0] ?? { width: 0, height: 0 };
  const colours = Math.min(...frames.map((f) => f.colours));
  return { format, round, view, base64, lostContexts, width: first.width, height: first.height, colours, frames };
}

/** Bring widget k into view, use it, load a bad pair (refused, clip kept) and sometimes a good one. */
async function widgetRound(page: Page, k: number, round: number): Promise<RoundResult> {
  const id = `w${k}`;
  await page.locator(`#${id}`).scrollIntoViewIfNeeded();
  await page.waitForFunction((id) => sinewPlayer(id).figures.length > 0, id, { timeout: 60_000 });
  const recording = await usePlayer(page.mainFrame(), `#${id}`, round);
  const good = round % 2 === 0 ? GOOD_LOADS[(round >> 1) % GOOD_LOADS.length] : null;
  const what = `round ${round}: #${id}'s bad load${good ? ` and its good load of ${good.amc}` : ''}`;
  const loads = await step(page, what, () =>
    page.evaluate(
      async ({ id, good }) => {
        const p = sinewPlayer(id);
        const before = p.figures[0].amcFile;
        let badRefused = false;
        p.addEventListener('error', (e) => e.preventDefault(), { once: true });
        try {
          await p.load({
            asf: { name: 'bad.asf', text: ':bonedata\nbegin\nname x\n' },
            amc: { name: 'bad.amc', text: '1\nroot 0 0 0\n' },
          });
        } catch {
          badRefused = true;
        }
        const kept = p.figures.length === 1 && p.figures[0].amcFile === before;
        let goodLoaded = true;
        if (good) {
          await p.load(good);
          goodLoaded = p.figures.length === 1 && p.figures[0].amcFile === good.amc.split('/').pop();
        }
        return { badRefused, kept, goodLoaded };
      },
      { id, good },
    ),
  );
  return { where: id, recording, ...loads };
}

/** Scroll to the app, use it, drop a bad pair (refused, panel says so, clip kept), then a good one. */
async function appRound(page: Page, frame: Frame, round: number): Promise<RoundResult> {
  await page.evaluate(() => window.scrollTo(0, 0));
  const recording = await usePlayer(frame, 'sinew-player', round);
  const before = await frame.evaluate(() => sinewPlayer().figures.map((f) => f.amcFile));
  await frame.evaluate(() => document.getElementById('errors')!.replaceChildren());
  await dropOnApp(frame, BAD_DROP);
  await frame.waitForFunction(() => (document.getElementById('errors')?.textContent ?? '').includes('09_bad.amc'));
  const kept = (await frame.evaluate(() => sinewPlayer().figures.map((f) => f.amcFile))).join() === before.join();
  await frame.evaluate(() => sinewPlayer().clear());
  await dropOnApp(frame, APP_DROP);
  await appShows(frame, [APP_DROP[1].name]);
  return { where: 'app', recording, badRefused: true, kept, goodLoaded: true };
}

/**
 * The state both measurements are taken in: scrolled to the top, where only the app is near the
 * viewport (the widgets start below a gap); the app paused on its first frame after drawing every
 * view in every muscle colour once (so the one-time GPU objects of each, such as its shader
 * programs, exist at both; each view drawn once its layers are built and its muscles have shown a
 * frame, since those are built in the background), ending in the skeleton view with anatomical
 * colours, drawn and idle; and every widget without a WebGL context (far ones give theirs back).
 */
async function settle(page: Page, frame: Frame): Promise<void> {
  await page.evaluate(() => window.scrollTo(0, 0));
  await step(page, 'settling the app for a measurement', () =>
    frame.evaluate(
      async ({ views, colours }) => {
        const at = (where: string) => ((window as unknown as { __soakAt: string }).__soakAt = `settle: ${where}`);
        const p = sinewPlayer();
        p.pause();
        p.seek(0);
        for (const view of views) {
          p.view = view;
          // Bones and muscles are built in the background: draw each view once its layers exist and
          // its muscles have shown a frame, so both measurements see the same objects.
          at(`the ${view} view's layers`);
          await p.whenViewSettled();
          p.capturePixels();
          const muscles = p.muscleLayer(0);
          at(`the ${view} view's muscles`);
          while (muscles && !(muscles.framesShown > 0 && !muscles.client.running)) await animationFrames(1);
          for (const colour of colours) {
            p.muscleColor = colour;
            p.capturePixels();
          }
        }
        p.view = 'skeleton';
        p.muscleColor = 'off';
        at("the skeleton view's layers, last");
        await p.whenViewSettled();
        p.capturePixels();
        at('the app to stop drawing');
        await untilSteady(() => p.framesRendered);
        at('');
      },
      { views: VIEWS, colours: COLOURS },
    ),
  );
  await page.waitForFunction(
    () => [...document.querySelectorAll('sinew-player')].every((p) => !p.rendererActive),
    null,
    { timeout: 30_000 },
  );
}

async function glCounts(page: Page): Promise<GlCounts> {
  const total: GlCounts = {};
  for (const f of page.frames()) {
    const c = await f.evaluate(() => (window as unknown as { __glCounts?: () => GlCounts }).__glCounts?.() ?? {});
    for (const [k, v] of Object.entries(c)) total[k] = (total[k] ?? 0) + v;
  }
  return total;
}

/** Writes a recording's bytes to the temp folder (for a failure message: look at what was recorded). */
function keepRecording(rec: Recording): string {
  const path = join(tmpdir(), `sinew-soak-round-${rec.round}.${rec.format}`);
  writeFileSync(path, Buffer.from(rec.base64, 'base64'));
  return path;
}

/** Sum over a video's frames of their mean change from the frame before. */
const motionOf = (rec: Recording): number => rec.frames.reduce((sum, f) => sum + f.change, 0);

function expectValid(r: RoundResult): void {
  const rec = r.recording;
  const suspect = rec.colours <= 2 || (rec.format !== 'png' && motionOf(rec) <= MIN_MOTION);
  const what =
    `round ${rec.round}: ${r.where} ${rec.format} of the ${rec.view} view, ${rec.lostContexts} contexts lost so far` +
    (suspect ? `; bytes in ${keepRecording(rec)}` : '');
  expect([rec.width, rec.height], what).toEqual([REC.width, REC.height]);
  // A real picture: the figure on its background, not one flat colour.
  expect(rec.colours, what).toBeGreaterThan(2);
  const info = probeRecording(rec.format, new Uint8Array(Buffer.from(rec.base64, 'base64')));
  expect([info.width, info.height], what).toEqual([REC.width, REC.height]);
  if (rec.format !== 'png') {
    expect(Math.abs(info.frameCount - REC.fps * REC.seconds), what).toBeLessThanOrEqual(1);
    // Every frame the file holds decodes, at its own time k / fps, the size of the first...
    expect(rec.frames.length, what).toBe(info.frameCount);
    rec.frames.forEach((f, k) => {
      expect([f.width, f.height], `${what}, frame ${k}`).toEqual([REC.width, REC.height]);
      expect(Math.abs(f.timestamp - (k * 1e6) / REC.fps), `${what}, frame ${k} time (us)`).toBeLessThanOrEqual(1000);
    });
    // ... and the figure moves in it: the frames are not all one picture.
    expect(motionOf(rec), `${what}: mean change summed over the frames`).toBeGreaterThan(MIN_MOTION);
  }
  expect(r.badRefused, r.where).toBe(true);
  expect(r.kept, r.where).toBe(true);
  expect(r.goodLoaded, r.where).toBe(true);
}

describe(`soak: the app and ${WIDGETS} lazy widgets, ${Math.round(SOAK_MS / 1000)} s of use`, () => {
  it(
    'no error, no growing heap or GPU resources, every recording valid, bad loads refused',
    { timeout: SOAK_MS + 360_000 },
    async () => {
      const s = await app.open('soak.html', {
        pages: { 'soak.html': soakPage() },
        viewport: { width: 800, height: 600 },
        initScript: INSTRUMENT + DECODE_SCRIPT + STATE_SCRIPT,
      });
      const cdp = await s.context.newCDPSession(s.page);
      const heapMb = async (): Promise<number> => {
        await cdp.send('HeapProfiler.collectGarbage');
        const { usedSize } = (await cdp.send('Runtime.getHeapUsage')) as { usedSize: number };
        return usedSize / 1048576;
      };
      await s.page.waitForFunction(() => customElements.get('sinew-player') !== undefined);
      const frame = await appFrame(s.page);
      await appShows(frame, ['60_01.amc']);

      let round = 0;
      let widgetRounds = 0;
      const results: RoundResult[] = [];
      const next = async (): Promise<void> => {
        const r = round++;
        results.push(
          r % APP_EVERY === 0
            ? await appRound(s.page, frame, r)
            : await widgetRound(s.page, widgetRounds++ % WIDGETS, r),
        );
      };
      // Warm-up: the app (its first drop, muscles, ffmpeg's first load) and two widgets.
      while (round < APP_EVERY) await next();
      await settle(s.page, frame);
      const heapStart = await heapMb();
      const glStart = await glCounts(s.page);

      const end = Date.now() + SOAK_MS;
      while (Date.now() < end) await next();
      await settle(s.page, frame);
      const heapEnd = await heapMb();
      const glEnd = await glCounts(s.page);

      for (const r of results) expectValid(r);
      let lost = 0;
      for (const f of s.page.frames())
        lost += await f.evaluate(() => (window as unknown as { __glLost: () => number }).__glLost());
      const formats = new Set(results.map((r) => `${r.where === 'app' ? 'app' : 'widget'} ${r.recording.format}`));
      const videos = results.map((r) => r.recording).filter((rec) => rec.format !== 'png');
      const decoded = videos.reduce((n, rec) => n + rec.frames.length, 0);
      const fewest = Math.min(...videos.map((rec) => rec.colours));
      const least = Math.min(...videos.map(motionOf));
      console.log(
        `soak: ${results.length} rounds (${[...formats].join(', ')}), ${videos.length} videos: ${decoded} frames decoded, ` +
          `fewest colours in a frame ${fewest}, least motion ${least.toFixed(2)}; heap ${heapStart.toFixed(1)} -> ${heapEnd.toFixed(1)} MB, ` +
          `WebGL ${JSON.stringify(glStart)} -> ${JSON.stringify(glEnd)}, ${lost} contexts taken by the browser`,
      );
      expect(heapEnd - heapStart).toBeLessThan(MAX_HEAP_GROWTH_MB);
      expect(glEnd.contexts).toBe(glStart.contexts);
      expect(glStart.contexts).toBe(1); // the app's; every widget gave its context back
      for (const [kind, n] of Object.entries(glEnd)) {
        expect(n - (glStart[kind] ?? 0), `live WebGL ${kind}s`).toBeLessThanOrEqual(MAX_GL_OBJECT_GROWTH);
      }
      s.expectClean();
    },
  );
});
