// What the reference-image tests (anatomy, muscles, skin) share: a test page opened with its requests
// and errors recorded, at its first loaded figure, and the comparison with the committed reference
// images in tests/browser/reference/ (SINEW_UPDATE_REFERENCES=1 writes them from this run; look at
// them before committing).

import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

import type { Browser, Page } from 'playwright-core';

import { type AppServer, installPageHelpers, REPO_ROOT } from './harness.ts';
import { type ImageStats, imageStats } from './image-compare.ts';

const REFERENCE_DIR = join(REPO_ROOT, 'tests/browser/reference');
const UPDATE = process.env.SINEW_UPDATE_REFERENCES === '1';
/** The size every reference image has. */
export const SHOT_VIEWPORT = { width: 480, height: 640 };

export interface ScreenshotPage {
  page: Page;
  /** Page errors and console errors, in order. */
  errors: string[];
  /** Requests to anywhere but the test server (data: URLs aside): there must be none. */
  foreign(): string[];
}

/**
 * Opens `pagePath?query` of `server` at the reference size, with the page helpers (harness.ts), and
 * waits for its player's first figure. `beforeLoad` runs before the page loads (init scripts). The
 * caller closes `page`.
 */
export async function openScreenshotPage(
  browser: Browser,
  server: AppServer,
  pagePath: string,
  query: string,
  beforeLoad?: (page: Page) => Promise<unknown>,
): Promise<ScreenshotPage> {
  const page = await browser.newPage({ viewport: SHOT_VIEWPORT });
  try {
    await installPageHelpers(page);
    await beforeLoad?.(page);
    const requests: string[] = [];
    const errors: string[] = [];
    page.on('request', (r) => requests.push(r.url()));
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push(m.text());
    });
    await page.goto(new URL(`${pagePath}?${query}`, server.url).href);
    await page.waitForFunction(() => document.querySelector('sinew-player')!.figures.length > 0, null, {
      timeout: 60_000,
    });
    const foreign = () => requests.filter((u) => !u.startsWith(server.origin) && !u.startsWith('data:'));
    return { page, errors, foreign };
  } catch (error) {
    await page.close();
    throw error;
  }
}

/** Pixel statistics of `png` against the reference image `name`.png (./image-compare.ts). */
export async function compareWithReference(browser: Browser, name: string, png: Buffer): Promise<ImageStats> {
  const file = join(REFERENCE_DIR, `${name}.png`);
  if (UPDATE) {
    mkdirSync(REFERENCE_DIR, { recursive: true });
    writeFileSync(file, png);
  }
  if (!existsSync(file))
    throw new Error(`${file} is missing: run with SINEW_UPDATE_REFERENCES=1 and look at the images`);
  return imageStats(browser, png, readFileSync(file));
}
