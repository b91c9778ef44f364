// Browser test harness: the built app (dist/) served by `vite preview` in this process, Debian's
// Chromium driven by playwright-core, and a record of every console error and every request so a
// test can prove the page stayed on its own origin.
//
//   import { useBrowserApp } from './harness';
//   const app = useBrowserApp();                    // beforeAll: preview + browser; afterAll: close
//   it('...', async () => {
//     const s = await app.open();                   // new page on the app ('' = index.html)
//     await waitForPlayer(s.page);                   // default clip loaded
//     ...
//     s.expectClean();                               // no console error, no foreign request
//     await s.close();
//   });
//
// Code that runs in the page (page.evaluate, waitForFunction) reaches the player with
// `sinewPlayer()` (the first <sinew-player>) or `sinewPlayer('a')` (the one with id="a"), and waits
// for its events and states with `untilEvent(player, 'ended')`, `animationFrames(n)` and
// `untilSteady(() => player.framesRendered)`: page-side helpers that every page and frame opened
// here has (installPageHelpers). Tests wait for these, never for a fixed time.
//
// `npm run test:browser` builds first (vite build). No browser = the tests FAIL (never skip).

import { existsSync, readFileSync } from 'node:fs';
import { mkdtemp, rm } from 'node:fs/promises';
import type { AddressInfo } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import { type Browser, type BrowserContext, chromium, type ConsoleMessage, type Page } from 'playwright-core';
import { build, preview, type PreviewServer } from 'vite';
import { afterAll, afterEach, beforeAll } from 'vitest';

import type { SinewPlayer, SinewPlayerEventMap } from '../../src/embed/sinew-player.ts';
import { fixturePath } from '../fixture-path.ts';

export const REPO_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const DIST = join(REPO_ROOT, 'dist');

/** Chromium flags verified with this stack (software WebGL, no network but localhost). */
export const CHROMIUM_ARGS: readonly string[] = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  // Every host but the local server fails to resolve: a CDN request cannot succeed unnoticed.
  '--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1',
];

/** The Chromium binary: $SINEW_CHROMIUM or /usr/bin/chromium. Throws (the tests fail) if missing. */
export function chromiumPath(): string {
  const path = process.env.SINEW_CHROMIUM || '/usr/bin/chromium';
  if (!existsSync(path)) {
    throw new Error(
      `No Chromium at ${path}. Browser tests need it: apt-get install -y chromium, or set SINEW_CHROMIUM ` +
        'to a Chromium binary. (They fail rather than skip, so a missing browser is never mistaken for a pass.)',
    );
  }
  return path;
}

export interface AppServer {
  /** Base URL ending in '/', e.g. http://127.0.0.1:41234/ */
  url: string;
  origin: string;
  close(): Promise<void>;
}

/** Serve dist/ with `vite preview` on a free port of 127.0.0.1. */
export async function startPreview(): Promise<AppServer> {
  if (!existsSync(join(DIST, 'index.html'))) {
    throw new Error(`${DIST}/index.html is missing: build first (npm run test:browser runs vite build).`);
  }
  const server: PreviewServer = await preview({
    root: REPO_ROOT,
    logLevel: 'error',
    preview: { host: '127.0.0.1', port: 0, strictPort: false, open: false },
  });
  const address = server.httpServer.address() as AddressInfo | null;
  if (!address || typeof address === 'string') throw new Error('vite preview did not report a port');
  const origin = `http://127.0.0.1:${address.port}`;
  return {
    url: `${origin}/`,
    origin,
    close: () => server.close(),
  };
}

/**
 * Builds one test page (an HTML file under tests/browser/pages/) on its own into a temp folder and
 * serves it with `vite preview`: the app's build has no such pages. `url` is the server's base URL;
 * open e.g. new URL('tests/browser/pages/x.html', url). close() stops the server and removes the build.
 */
export async function serveTestPage(htmlPath: string): Promise<AppServer> {
  const outDir = await mkdtemp(join(tmpdir(), 'sinew-test-page-'));
  try {
    await build({
      root: REPO_ROOT,
      configFile: false,
      base: './',
      logLevel: 'warn',
      build: {
        outDir,
        emptyOutDir: true,
        target: 'es2022',
        // As in vite.config.ts: the ffmpeg core and the anatomy asset stay separate, lazily fetched files.
        assetsInlineLimit: 0,
        sourcemap: false,
        chunkSizeWarningLimit: 4000,
        rolldownOptions: { input: { page: resolve(REPO_ROOT, htmlPath) } },
      },
      worker: { format: 'es' },
    });
    const server = await preview({
      root: REPO_ROOT,
      configFile: false,
      base: './',
      logLevel: 'warn',
      build: { outDir },
      preview: { port: 0, host: '127.0.0.1', strictPort: false },
    });
    const url = server.resolvedUrls?.local[0];
    if (!url) throw new Error('vite preview did not report a URL');
    return {
      url,
      origin: new URL(url).origin,
      async close() {
        await server.close();
        await rm(outDir, { recursive: true, force: true });
      },
    };
  } catch (e) {
    await rm(outDir, { recursive: true, force: true });
    throw e;
  }
}

declare global {
  /**
   * Page side only (installed by installPageHelpers; calling it in Node throws a ReferenceError):
   * the page's first <sinew-player>, or the one with this id. Throws naming what is missing.
   */
  function sinewPlayer(id?: string): SinewPlayer;
  /**
   * Page side only: the next `type` event of `target` (for which `until` holds, when given). Start
   * waiting before the action that causes it.
   */
  function untilEvent<K extends keyof SinewPlayerEventMap>(
    target: SinewPlayer,
    type: K,
    until?: (event: SinewPlayerEventMap[K]) => boolean,
  ): Promise<SinewPlayerEventMap[K]>;
  /** Page side only: resolves after `n` of the page's animation frames (the frames a player draws in). */
  function animationFrames(n: number): Promise<void>;
  /**
   * Page side only: resolves once `read()` has returned the same value (compared as JSON) for
   * `frames` animation frames in a row: e.g. `untilSteady(() => p.framesRendered)` waits until a
   * paused player has finished its camera move and stopped drawing.
   */
  function untilSteady(read: () => unknown, frames?: number): Promise<void>;
}

/** Gives every page and frame of `target` the page-side helpers above, before any page script runs. */
export async function installPageHelpers(target: Page | BrowserContext): Promise<void> {
  // Run by tsx (tests/browser/screenshot.ts), the helpers below carry esbuild's keepNames calls
  // (__name(fn, 'name')), which the page lacks: give it one that keeps the function as it is.
  await target.addInitScript('globalThis.__name ??= (f) => f;');
  await target.addInitScript(() => {
    (globalThis as { sinewPlayer?: (id?: string) => Element }).sinewPlayer = (id) => {
      const element = id === undefined ? document.querySelector('sinew-player') : document.getElementById(id);
      if (!element) throw new Error(`no ${id === undefined ? '<sinew-player>' : `element #${id}`} in ${location.href}`);
      return element;
    };
    (globalThis as { untilEvent?: unknown }).untilEvent = (
      target: EventTarget,
      type: string,
      until: (event: Event) => boolean = () => true,
    ) =>
      new Promise<Event>((resolve) => {
        const listener = (event: Event) => {
          if (!until(event)) return;
          target.removeEventListener(type, listener);
          resolve(event);
        };
        target.addEventListener(type, listener);
      });
    const frames = (n: number) =>
      new Promise<void>((resolve) => {
        const next = () => (--n <= 0 ? resolve() : requestAnimationFrame(next));
        requestAnimationFrame(next);
      });
    (globalThis as { animationFrames?: unknown }).animationFrames = frames;
    (globalThis as { untilSteady?: unknown }).untilSteady = async (read: () => unknown, n = 10) => {
      let last = JSON.stringify(read());
      for (let same = 0; same < n;) {
        await frames(1);
        const now = JSON.stringify(read());
        same = now === last ? same + 1 : 0;
        last = now;
      }
    };
  });
}

export async function launchBrowser(): Promise<Browser> {
  return chromium.launch({ executablePath: chromiumPath(), headless: true, args: [...CHROMIUM_ARGS] });
}

export interface OpenOptions {
  viewport?: { width: number; height: number };
  deviceScaleFactor?: number;
  /** Run before any page script (e.g. to stub something). */
  initScript?: string;
  /**
   * Extra HTML pages on the app's origin, by path relative to its base URL (e.g. a test page that
   * imports sinew-player.js as any site would): served by the browser context, not the server.
   */
  pages?: Record<string, string>;
}

export interface PageSession {
  page: Page;
  context: BrowserContext;
  /** Console messages of type 'error' and uncaught page errors, as text. */
  consoleErrors: string[];
  /** Every console message, "type: text". */
  consoleMessages: string[];
  /** Every request URL the context made (page, workers), in order. */
  requests: string[];
  /** Requests that went anywhere but the app's origin (data: and blob: URLs are not requests out). */
  foreignRequests(): string[];
  /** Throws listing the offenders if any request left the app's origin. */
  expectNoForeignRequests(): void;
  /** Throws listing them if the console had errors. */
  expectNoConsoleErrors(): void;
  /** Both of the above. */
  expectClean(): void;
  close(): Promise<void>;
}

export async function openPage(
  browser: Browser,
  server: AppServer,
  path = '',
  options: OpenOptions = {},
): Promise<PageSession> {
  const context = await browser.newContext({
    viewport: options.viewport ?? { width: 1024, height: 640 }, // software WebGL: keep the pixel count modest
    deviceScaleFactor: options.deviceScaleFactor ?? 1,
  });
  await installPageHelpers(context);
  const consoleErrors: string[] = [];
  const consoleMessages: string[] = [];
  const requests: string[] = [];
  context.on('request', (request) => requests.push(request.url()));
  for (const [path, html] of Object.entries(options.pages ?? {})) {
    await context.route(new URL(path, server.url).href, (route) =>
      route.fulfill({ contentType: 'text/html; charset=utf-8', body: html }),
    );
  }
  const page = await context.newPage();
  if (options.initScript) await page.addInitScript(options.initScript);
  page.on('console', (message: ConsoleMessage) => {
    consoleMessages.push(`${message.type()}: ${message.text()}`);
    if (message.type() === 'error') {
      const where = message.location();
      consoleErrors.push(`${message.text()}${where?.url ? ` (${where.url}:${where.lineNumber})` : ''}`);
    }
  });
  page.on('pageerror', (error) => consoleErrors.push(`uncaught: ${error.stack ?? error.message}`));
  const foreignRequests = () =>
    requests.filter((u) => {
      if (u.startsWith('data:') || u.startsWith('blob:')) return false;
      try {
        return new URL(u).origin !== server.origin;
      } catch {
        return true;
      }
    });
  const session: PageSession = {
    page,
    context,
    consoleErrors,
    consoleMessages,
    requests,
    foreignRequests,
    expectNoForeignRequests() {
      const foreign = foreignRequests();
      if (foreign.length) throw new Error(`requests left ${server.origin}:\n  ${foreign.join('\n  ')}`);
    },
    expectNoConsoleErrors() {
      if (consoleErrors.length) throw new Error(`console errors:\n  ${consoleErrors.join('\n  ')}`);
    },
    expectClean() {
      session.expectNoConsoleErrors();
      session.expectNoForeignRequests();
    },
    close: () => context.close(),
  };
  await page.goto(new URL(path, server.url).href, { waitUntil: 'load' });
  return session;
}

export interface BrowserApp {
  readonly server: AppServer;
  readonly browser: Browser;
  /** A fresh page (own context) on `path` relative to the app's base URL; closed after the test. */
  open(path?: string, options?: OpenOptions): Promise<PageSession>;
}

/** Vitest helper: one preview server and one browser per test file, closed after the file. */
export function useBrowserApp(): BrowserApp {
  let server: AppServer | null = null;
  let browser: Browser | null = null;
  const sessions: PageSession[] = [];
  beforeAll(async () => {
    chromiumPath(); // fail before starting anything when there is no browser
    server = await startPreview();
    browser = await launchBrowser();
  });
  // Each test's pages close after it: a playing page left open keeps a CPU core busy rendering.
  afterEach(async () => {
    for (const s of sessions.splice(0)) await s.close().catch(() => {});
  });
  afterAll(async () => {
    for (const s of sessions.splice(0)) await s.close().catch(() => {});
    await browser?.close();
    await server?.close();
  });
  return {
    get server() {
      if (!server) throw new Error('useBrowserApp: the server is not started (use it inside tests)');
      return server;
    },
    get browser() {
      if (!browser) throw new Error('useBrowserApp: the browser is not started (use it inside tests)');
      return browser;
    },
    async open(path = '', options = {}) {
      const s = await openPage(this.browser, this.server, path, options);
      sessions.push(s);
      return s;
    },
  };
}

/** Text of a file under tests/fixtures (e.g. 'cmu/60/60_01.amc'). */
export function fixtureText(relativePath: string): string {
  return readFileSync(fixturePath(relativePath), 'utf8');
}

/** Wait until the page's <sinew-player> has `count` figures loaded (default: at least one). */
export async function waitForPlayer(page: Page, count?: number, timeout = 30_000): Promise<void> {
  await page.waitForFunction(
    (n) => {
      const p = document.querySelector('sinew-player');
      if (!p || !('figures' in p)) return false;
      const figures = (p as unknown as { figures: unknown[] }).figures.length;
      return n === null ? figures > 0 : figures === n;
    },
    count ?? null,
    { timeout },
  );
}

/**
 * Wait until figure 0's muscles of the player with id `id` (default: the first player) show the pose
 * on screen: a frame of a pose has landed (framesShown counts the rest frame too) and none is in flight.
 */
export async function waitForMuscles(page: Page, id?: string, timeout = 60_000): Promise<void> {
  await page.waitForFunction(
    (id) => {
      const l = sinewPlayer(id ?? undefined).muscleLayer(0);
      return !!l && l.framesShown > 1 && !l.client.running;
    },
    id ?? null,
    { timeout },
  );
}

/** Pause the player and show media time `seconds`, drawn (so pixels and projections agree). */
export async function pauseAt(page: Page, seconds: number): Promise<void> {
  await page.evaluate((t) => {
    const p = document.querySelector('sinew-player')!;
    p.pause();
    p.seek(t);
    p.capturePixels(); // renders synchronously
  }, seconds);
}

export interface DroppedFile {
  name: string;
  text: string;
}

/**
 * Drop files on an element the way a user does: dragenter/dragover/drop with a DataTransfer holding
 * real File objects built in the page. `selector` is where the drop lands (default: the replace
 * target of the app's drop overlay, which dragenter reveals).
 */
export async function dropFiles(page: Page, files: DroppedFile[], selector = '[data-drop="replace"]'): Promise<void> {
  await page.evaluate(
    ({ files, selector }) => {
      const transfer = new DataTransfer();
      for (const f of files) transfer.items.add(new File([f.text], f.name, { type: 'text/plain' }));
      // No named helper functions in here: tsx (esbuild keepNames) would wrap them in a __name()
      // call that does not exist in the page.
      const init = { bubbles: true, cancelable: true, composed: true, dataTransfer: transfer };
      document.body.dispatchEvent(new DragEvent('dragenter', init));
      const target = document.querySelector(selector);
      if (!target) throw new Error(`dropFiles: nothing matches ${selector}`);
      target.dispatchEvent(new DragEvent('dragover', init));
      target.dispatchEvent(new DragEvent('drop', init));
    },
    { files, selector },
  );
}

export interface PixelSample {
  x: number;
  y: number;
  rgba: [number, number, number, number];
}

/**
 * Read the live canvas (rendered now) and return, for each CSS point, the pixel that differs most
 * from `background` within `radius` device pixels (so a thin bone still counts if it passes nearby).
 */
export async function samplePlayerPixels(
  page: Page,
  points: Array<{ x: number; y: number }>,
  radius = 2,
  background: [number, number, number] = [0x16, 0x18, 0x1d],
): Promise<PixelSample[]> {
  return page.evaluate(
    ({ points, radius, background }) => {
      const p = document.querySelector('sinew-player')!;
      const shot = p.capturePixels();
      if (!shot) throw new Error('samplePlayerPixels: the player cannot render');
      const scaleX = shot.width / p.clientWidth;
      const scaleY = shot.height / p.clientHeight;
      return points.map(({ x, y }) => {
        const cx = Math.round(x * scaleX);
        const cy = Math.round(y * scaleY);
        let best: [number, number, number, number] = [0, 0, 0, 0];
        let bestDiff = -1;
        for (let dy = -radius; dy <= radius; dy++) {
          for (let dx = -radius; dx <= radius; dx++) {
            const px = Math.min(shot.width - 1, Math.max(0, cx + dx));
            const py = Math.min(shot.height - 1, Math.max(0, cy + dy));
            const i = (py * shot.width + px) * 4;
            const d = shot.data;
            const diff =
              Math.abs(d[i] - background[0]) + Math.abs(d[i + 1] - background[1]) + Math.abs(d[i + 2] - background[2]);
            if (diff > bestDiff) {
              bestDiff = diff;
              best = [d[i], d[i + 1], d[i + 2], d[i + 3]];
            }
          }
        }
        return { x, y, rgba: best };
      });
    },
    { points, radius, background },
  );
}

/** Projected joints of one figure (CSS px), from the element's own camera. */
export async function projectJoints(
  page: Page,
  figure = 0,
): Promise<Array<{ bone: number; x: number; y: number; visible: boolean }>> {
  return page.evaluate((figure) => {
    const p = document.querySelector('sinew-player')!;
    const n = p.figures[figure]?.boneCount ?? 0;
    const out: Array<{ bone: number; x: number; y: number; visible: boolean }> = [];
    for (let bone = 0; bone < n; bone++) {
      const j = p.projectJoint(figure, bone);
      if (j) out.push({ bone, ...j });
    }
    return out;
  }, figure);
}
