// The anatomical bones in the real player (software WebGL): front and side views of the ASF rest pose
// and of a salsa frame, compared with committed reference images (tests/browser/reference/), plus
// checks that do not depend on the references: bone-coloured pixels where the figure is, none in the
// 'sticks' view, nothing fetched from another origin, no console error.
//
// Regenerate the references after an intended visual change (and look at them):
//   SINEW_UPDATE_REFERENCES=1 npx vitest run --project browser tests/browser/anatomy.test.ts

import type { Browser } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { type AppServer, launchBrowser, pauseAt, serveTestPage } from './harness.ts';
import { imageStats } from './image-compare.ts';
import { compareWithReference, openScreenshotPage } from './reference-shots.ts';

let server: AppServer;
let browser: Browser;

beforeAll(async () => {
  // The test page is built on its own: the app's build has no such page.
  server = await serveTestPage('tests/browser/pages/anatomy.html');
  browser = await launchBrowser();
});

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

interface Shot {
  png: Buffer;
  foreign: string[];
  errors: string[];
  notices: string[];
}

async function shoot(query: string, seconds: number): Promise<Shot> {
  const { page, errors, foreign } = await openScreenshotPage(
    browser,
    server,
    'tests/browser/pages/anatomy.html',
    query,
  );
  try {
    if (!query.includes('view=sticks'))
      await page.waitForFunction(() => window.anatomyLayers > 0, null, { timeout: 60_000 });
    await pauseAt(page, seconds);
    // The camera preset's transition and the controls' damping are over once the paused player stops drawing.
    await page.evaluate(() => untilSteady(() => sinewPlayer().framesRendered));
    await pauseAt(page, seconds);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const png = await page.screenshot();
    const notices = await page.evaluate(() => window.anatomyNotices);
    return { png, foreign: foreign(), errors, notices };
  } finally {
    await page.close();
  }
}

/** Pixel statistics (bone and amber pixels, differences to a reference): ./image-compare.ts. */
const analyse = (png: Buffer, reference: Buffer | null) => imageStats(browser, png, reference);

const VIEWS = [
  { name: 'rest-front', query: 'rest=1&cam=front', time: 0 },
  { name: 'rest-side', query: 'rest=1&cam=side', time: 0 },
  { name: 'salsa-front', query: 'cam=front', time: 5 },
  { name: 'salsa-side', query: 'cam=side', time: 5 },
];

describe('anatomical bones in the player', () => {
  for (const view of VIEWS) {
    it(`${view.name} matches the reference image`, async () => {
      const shot = await shoot(view.query, view.time);
      expect(shot.errors).toEqual([]);
      expect(shot.notices).toEqual([]);
      expect(shot.foreign).toEqual([]);
      const stats = await compareWithReference(browser, `anatomy-${view.name}`, shot.png);
      // The figure covers a few percent of the 480x640 view: thousands of bone pixels.
      expect(stats.bone).toBeGreaterThan(3000);
      // Software rendering here is deterministic; the tolerance absorbs small driver differences.
      expect(stats.differing).toBeLessThan(0.01);
      expect(stats.meanDiff).toBeLessThan(3);
    });
  }

  it("draws ivory bones in 'skeleton' and the amber stick figure in 'sticks'", async () => {
    const bones = await analyse((await shoot('cam=front', 5)).png, null);
    const sticks = await analyse((await shoot('cam=front&view=sticks', 5)).png, null);
    expect(bones.bone).toBeGreaterThan(3000);
    // The sticks' pale joints and head sphere pass for bone in places; the amber limbs do not.
    expect(sticks.bone).toBeLessThan(bones.bone * 0.3);
    expect(sticks.amber).toBeGreaterThan(1500);
    expect(bones.amber).toBeLessThan(sticks.amber * 0.05);
  });
});
