// Startup of the production build in Chromium (software WebGL), the app and the widget separately:
//   startup first frame (app|widget)        ms from navigation start to the first frame drawn with
//                                           the default clip (60_01) loaded; median of ROUNDS fresh
//                                           browser contexts (cold cache)
//   js before first frame gzip (app|widget) KB of JavaScript the page had requested by then
//                                           (modules, chunks, workers), gzip -6 of the built files
//   startup skin ready (app)                ms from navigation start to the first frame the app
//                                           drew in the skin view (a link's #view=skin) with its
//                                           layer built: the skin fitted and bound to the muscles;
//                                           median of ROUNDS cold contexts
//   startup 3 players first frames          ms until all three players of dist/examples/ drew
//   copy webgl to 2d WxH                    ms per frame to copy a player's WebGL canvas into a 2D
//                                           canvas (what one renderer shared by all players would
//                                           add per player and frame)
//   render one player frame WxH             wall ms per frame one of three playing players draws
//   own renderer setup per player           ms a player's first draw costs over a later one (its own
//                                           context, shader programs, uploads): what one shared
//                                           renderer would save for every player after the first
//
//   npm run bench -- --filter startup   (registered in bench/run.ts), or npx tsx bench/startup.ts [--json]
import { mkdtemp, readFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';

import { type Browser, chromium } from 'playwright-core';
import { build, preview } from 'vite';

import { CHROMIUM_ARGS, chromiumPath, REPO_ROOT } from '../tests/browser/harness.ts';
import type { BenchRecord } from './harness.ts';

const ROUNDS = 3;
const VIEWPORT = { width: 1280, height: 800 };
const median = (xs: number[]): number => [...xs].sort((a, b) => a - b)[xs.length >> 1];

/**
 * Runs in the page before its scripts: waits for the first <sinew-player> `load`, then for the first
 * frame drawn after it (checked at every animation frame, so at most one frame late), and stores
 * performance.now() then (ms since navigation start) and the JS resources fetched by that time.
 */
const FIRST_FRAME_PROBE = `
  window.__firstFrame = new Promise((resolve) => {
    document.addEventListener('load', (e) => {
      const p = e.target;
      if (!p || p.localName !== 'sinew-player' || window.__probing) return;
      window.__probing = true;
      const drawn = p.framesRendered;
      const check = () => {
        if (p.framesRendered > drawn) {
          const t = performance.now();
          const js = performance.getEntriesByType('resource').filter((r) => r.startTime <= t && /\\.js(\\?|$)/.test(r.name)).map((r) => r.name);
          resolve({ t, js });
        } else requestAnimationFrame(check);
      };
      requestAnimationFrame(check);
    }, true);
  });
`;

interface FirstFrame {
  t: number;
  js: string[];
}

async function gzipKB(outDir: string, urls: string[], origin: string): Promise<number> {
  let bytes = 0;
  for (const url of new Set(urls)) {
    const u = new URL(url);
    if (u.origin !== origin) throw new Error(`a script from another origin: ${url}`);
    bytes += gzipSync(await readFile(join(outDir, decodeURIComponent(u.pathname)))).length;
  }
  return Math.round(bytes / 102.4) / 10;
}

async function firstFrame(
  browser: Browser,
  url: string,
  pages: Record<string, string> = {},
): Promise<FirstFrame & { size: [number, number] }> {
  const context = await browser.newContext({ viewport: VIEWPORT });
  try {
    for (const [path, html] of Object.entries(pages))
      await context.route(path, (route) => route.fulfill({ contentType: 'text/html', body: html }));
    const page = await context.newPage();
    await page.addInitScript(FIRST_FRAME_PROBE);
    await page.goto(url);
    const result = await page.evaluate<FirstFrame>('window.__firstFrame');
    const size = await page.evaluate(() => {
      const p = document.querySelector('sinew-player')!;
      return [p.clientWidth, p.clientHeight] as [number, number];
    });
    return { ...result, size };
  } finally {
    await context.close();
  }
}

/**
 * Page side: resolves with performance.now() at the first frame drawn once the first player has a
 * clip and its view's layers are all built (whenViewSettled: for the skin, its fit and its binding
 * to the muscles, which needs the bone fields and the muscles' rest frame).
 */
const SKIN_READY_PROBE = `new Promise((resolve) => {
  const check = async () => {
    const p = document.querySelector('sinew-player');
    if (!p || p.figures.length === 0) return requestAnimationFrame(check);
    await p.whenViewSettled();
    const drawn = p.framesRendered;
    const drew = () => (p.framesRendered > drawn ? resolve(performance.now()) : requestAnimationFrame(drew));
    requestAnimationFrame(drew);
  };
  check();
})`;

/** Milliseconds from navigation to the skin view drawn whole (SKIN_READY_PROBE), in a cold context. */
async function skinReady(browser: Browser, url: string): Promise<number> {
  const context = await browser.newContext({ viewport: VIEWPORT });
  try {
    const page = await context.newPage();
    await page.goto(url);
    return await page.evaluate<number>(SKIN_READY_PROBE);
  } finally {
    await context.close();
  }
}

export async function startupBenchSuite(log: (line: string) => void = () => {}): Promise<BenchRecord[]> {
  const outDir = await mkdtemp(join(tmpdir(), 'sinew-startup-'));
  const out: BenchRecord[] = [];
  const add = (name: string, unit: string, value: number, note = '') => {
    out.push({ name, unit, value: Math.round(value * 10) / 10 });
    log(`${name.padEnd(44)} ${value.toFixed(1).padStart(8)} ${unit}${note ? `   ${note}` : ''}`);
  };
  await build({ root: REPO_ROOT, logLevel: 'warn', build: { outDir, emptyOutDir: true, sourcemap: false } });
  const server = await preview({
    root: REPO_ROOT,
    logLevel: 'warn',
    build: { outDir },
    preview: { port: 0, host: '127.0.0.1', strictPort: false, open: false },
  });
  const base = server.resolvedUrls!.local[0];
  const origin = new URL(base).origin;
  const browser = await chromium.launch({ executablePath: chromiumPath(), headless: true, args: [...CHROMIUM_ARGS] });
  try {
    // The app, opening on its default clip.
    const app: FirstFrame[] = [];
    let size: [number, number] = [0, 0];
    for (let r = 0; r < ROUNDS; r++) {
      const f = await firstFrame(browser, base);
      app.push(f);
      size = f.size;
    }
    add(
      'startup first frame (app)',
      'ms',
      median(app.map((f) => f.t)),
      `rounds ${app.map((f) => f.t.toFixed(0)).join(', ')}`,
    );
    add(
      'js before first frame gzip (app)',
      'KB',
      await gzipKB(outDir, app[0].js, origin),
      `${new Set(app[0].js).size} files`,
    );

    // The app opened on a link to the skin view: everything the body needs, downloaded and built.
    const skin: number[] = [];
    for (let r = 0; r < ROUNDS; r++) skin.push(await skinReady(browser, `${base}#view=skin`));
    add('startup skin ready (app)', 'ms', median(skin), `rounds ${skin.map((t) => t.toFixed(0)).join(', ')}`);

    // The widget: a page that imports dist/sinew-player.js, one player of the same size and clip.
    const widgetPage = `<!doctype html><html><head><meta charset="utf-8"><style>body{margin:0}</style>
<script type="module" src="./sinew-player.js"></script></head><body>
<sinew-player style="width:${size[0]}px;height:${size[1]}px" asf="clips/60/60.asf" amc="clips/60/60_01.amc" controls loop autoplay></sinew-player></body></html>`;
    const widget: FirstFrame[] = [];
    for (let r = 0; r < ROUNDS; r++)
      widget.push(
        await firstFrame(browser, `${base}startup-widget.html`, { [`${base}startup-widget.html`]: widgetPage }),
      );
    add(
      'startup first frame (widget)',
      'ms',
      median(widget.map((f) => f.t)),
      `rounds ${widget.map((f) => f.t.toFixed(0)).join(', ')}; ${size[0]}x${size[1]} like the app's`,
    );
    add(
      'js before first frame gzip (widget)',
      'KB',
      await gzipKB(outDir, widget[0].js, origin),
      `${new Set(widget[0].js).size} files`,
    );

    // Three players on one page (the teaching example), and the cost of sharing one renderer.
    const context = await browser.newContext({ viewport: { width: 1100, height: 760 } });
    try {
      const page = await context.newPage();
      await page.goto(`${base}examples/index.html`);
      const all = await page.evaluate<number>(`new Promise((resolve) => {
        const check = () => {
          const ps = Array.from(document.querySelectorAll('sinew-player'));
          if (ps.length === 3 && ps.every((p) => p.figures.length > 0 && p.framesRendered > 1)) resolve(performance.now());
          else requestAnimationFrame(check);
        };
        check();
      })`);
      add('startup 3 players first frames', 'ms', all);
      const probe = await page.evaluate<{
        w: number;
        h: number;
        copy: number;
        render: number;
        setup: number;
      }>(`(async () => {
        const players = Array.from(document.querySelectorAll('sinew-player'));
        const w = players[0].clientWidth, h = players[0].clientHeight;
        // Drawing: frames all three players drew in 2 s of playing, as ms per player-frame.
        const before = players.reduce((n, p) => n + p.framesRendered, 0);
        const t0 = performance.now();
        await new Promise((r) => setTimeout(r, 2000));
        const render = (performance.now() - t0) / (players.reduce((n, p) => n + p.framesRendered, 0) - before);
        for (const p of players) p.pause();
        // Copying: a WebGL canvas of a player's size, cleared (so there is a new frame), copied into a
        // 2D canvas and read back one pixel (so the copy really happened), minus clear + 1-pixel read.
        const source = document.createElement('canvas');
        source.width = w; source.height = h;
        const gl = source.getContext('webgl2');
        const target = document.createElement('canvas');
        target.width = w; target.height = h;
        const g = target.getContext('2d', { willReadFrequently: false });
        const px = new Uint8Array(4);
        const frame = (i) => { gl.clearColor((i % 7) / 7, 0.2, 0.3, 1); gl.clear(gl.COLOR_BUFFER_BIT); };
        const time = (fn) => { for (let i = 0; i < 5; i++) fn(i); const t = performance.now(); for (let i = 0; i < 40; i++) fn(i); return (performance.now() - t) / 40; };
        const base = time((i) => { frame(i); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); });
        const copied = time((i) => { frame(i); g.drawImage(source, 0, 0); g.getImageData(0, 0, 1, 1); });
        // What a player's own renderer costs once: a reconnected player builds its stage again (new
        // WebGL context, shader programs, geometry upload) on its next draw; compare with a draw.
        const p = players[1];
        const parent = p.parentNode, next = p.nextSibling;
        const cold = [], warm = [];
        for (let r = 0; r < 3; r++) {
          p.remove();
          parent.insertBefore(p, next);
          await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
          let t = performance.now();
          p.capturePixels();
          cold.push(performance.now() - t);
          t = performance.now();
          p.capturePixels();
          warm.push(performance.now() - t);
        }
        const mid = (xs) => xs.sort((a, b) => a - b)[1];
        return { w, h, copy: Math.max(0, copied - base), render, setup: mid(cold) - mid(warm) };
      })()`);
      add(`copy webgl to 2d ${probe.w}x${probe.h}`, 'ms', probe.copy, 'per player and frame, on top of rendering');
      add(
        `render one player frame ${probe.w}x${probe.h}`,
        'ms',
        probe.render,
        'wall time per frame drawn, three players playing',
      );
      add(
        'own renderer setup per player',
        'ms',
        probe.setup,
        'WebGL context, shaders, uploads: what a shared renderer would save per extra player',
      );
    } finally {
      await context.close();
    }
  } finally {
    await browser.close();
    await server.close();
    await rm(outDir, { recursive: true, force: true });
  }
  return out;
}

const isMain = process.argv[1] && import.meta.url === new URL(`file://${process.argv[1]}`).href;
if (isMain) {
  const json = process.argv.includes('--json');
  const records = await startupBenchSuite(json ? () => {} : (l) => console.log(l));
  if (json) console.log(JSON.stringify(records, null, 2));
}
