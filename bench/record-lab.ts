// Node side of the recording lab: builds tests/browser/pages/record.html with Vite (its own in-process
// build into a temp folder, so it needs neither the app's index.html nor an extra input in
// vite.config.ts), serves it with `vite preview` and opens it in Debian's Chromium through
// playwright-core. Used by tests/browser/record*.test.ts and by bench/record.ts.
import { build, preview, type PreviewServer } from 'vite';
import { chromium, type Browser, type Page } from 'playwright-core';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

const repoRoot = resolve(import.meta.dirname, '..');

/** Flags from ../shared/design/stack-notes.md: software WebGL, no network beyond this machine. */
const chromiumArgs = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  // Every host but this machine fails to resolve: proves that nothing is fetched from a CDN.
  '--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1',
];

export interface RecordLab {
  page: Page;
  browser: Browser;
  server: PreviewServer;
  /** Every URL the page requested (to check that all are same-origin). */
  requests: string[];
  /** Console errors and page errors, for assertion messages. */
  errors: string[];
  close(): Promise<void>;
}

export async function openRecordLab(): Promise<RecordLab> {
  const outDir = await mkdtemp(join(tmpdir(), 'sinew-record-lab-'));
  await build({
    root: repoRoot,
    configFile: false,
    base: './',
    logLevel: 'warn',
    build: {
      outDir,
      emptyOutDir: true,
      target: 'es2022',
      // Same reason as vite.config.ts: the ffmpeg core must stay separate, lazily fetched files.
      assetsInlineLimit: 0,
      sourcemap: false,
      rolldownOptions: { input: { record: resolve(repoRoot, 'tests/browser/pages/record.html') } },
    },
    worker: { format: 'es' },
  });
  const server = await preview({
    root: repoRoot,
    configFile: false,
    base: './',
    logLevel: 'warn',
    build: { outDir },
    preview: { port: 0, host: '127.0.0.1', strictPort: false },
  });
  const url = server.resolvedUrls?.local[0];
  if (!url) throw new Error('vite preview did not report a URL');

  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: chromiumArgs });
  const page = await browser.newPage();
  const requests: string[] = [];
  const errors: string[] = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('response', (r) => {
    if (r.status() >= 400) errors.push(`HTTP ${r.status()} ${r.url()}`);
  });
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  await page.goto(new URL('tests/browser/pages/record.html', url).href);
  await page.waitForFunction(() => (window as unknown as { recordLab?: unknown }).recordLab !== undefined);

  return {
    page,
    browser,
    server,
    requests,
    errors,
    async close() {
      await browser.close();
      await server.close();
      await rm(outDir, { recursive: true, force: true });
    },
  };
}
