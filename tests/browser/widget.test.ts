// <sinew-player> as a widget on someone else's page: pages that import dist/sinew-player.js (served
// by the test browser on the app's origin, see OpenOptions.pages) with several players, lazy ones,
// off-screen ones; the attributes of issue 6, toBlob, the error message, keyboard and touch, and
// ffmpeg fetched only once a recording starts.

import { describe, expect, it } from 'vitest';
import { useBrowserApp, type PageSession } from './harness';

const app = useBrowserApp();

/** Counts of the players' events by element id, recorded from before any page script runs. */
const COUNT_EVENTS = `
  window.__events = {};
  window.__errors = [];
  for (const type of ['load', 'error', 'timeupdate', 'play', 'pause', 'progress', 'ended']) {
    document.addEventListener(type, (e) => {
      const t = e.target;
      if (!t || t.localName !== 'sinew-player') return;
      const c = (window.__events[t.id] ??= {});
      c[type] = (c[type] ?? 0) + 1;
      if (type === 'error') window.__errors.push({ id: t.id, detail: e.detail });
    }, true);
  }
`;

/** A page that loads the widget module the way any site would, with `body` as its content. */
function widgetPage(body: string, style = ''): string {
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>widget test</title>
<style>body { margin: 0; background: #fff; } sinew-player { width: 400px; height: 300px; } ${style}</style>
<script type="module" src="./sinew-player.js"></script></head><body>${body}</body></html>`;
}

async function openWidgetPage(body: string, style = '', viewport = { width: 1024, height: 640 }): Promise<PageSession> {
  return app.open('widget-test.html', { pages: { 'widget-test.html': widgetPage(body, style) }, initScript: COUNT_EVENTS, viewport });
}

function events(s: PageSession, id: string): Promise<Record<string, number>> {
  return s.page.evaluate((id) => (window as unknown as { __events: Record<string, Record<string, number>> }).__events[id] ?? {}, id);
}

async function waitLoaded(s: PageSession, id: string, timeout = 30_000): Promise<void> {
  await s.page.waitForFunction((id) => (document.getElementById(id) as HTMLElementTagNameMap['sinew-player']).figures.length > 0, id, { timeout });
}

const WALK = 'asf="clips/02/02.asf" amc="clips/02/02_01.amc"';
const RUN = 'asf="clips/09/09-run.asf" amc="clips/09/09_01.amc"';

describe('<sinew-player> from dist/sinew-player.js', () => {
  it('plays two players on one page, each firing load and timeupdate', async () => {
    const s = await openWidgetPage(`<sinew-player id="a" ${WALK} autoplay loop></sinew-player><sinew-player id="b" ${RUN} autoplay loop speed="0.5"></sinew-player>`);
    await waitLoaded(s, 'a');
    await waitLoaded(s, 'b');
    const t0 = await s.page.evaluate(() => ['a', 'b'].map((id) => (document.getElementById(id) as HTMLElementTagNameMap['sinew-player']).currentTime));
    await s.page.waitForTimeout(800);
    const after = await s.page.evaluate(() =>
      ['a', 'b'].map((id) => {
        const p = document.getElementById(id) as HTMLElementTagNameMap['sinew-player'];
        return { t: p.currentTime, paused: p.paused, frames: p.framesRendered, figures: p.figures.map((f) => f.amcFile), speed: p.speed };
      }),
    );
    expect(after[0]!.figures).toEqual(['02_01.amc']);
    expect(after[1]!.figures).toEqual(['09_01.amc']);
    expect(after[1]!.speed).toBe(0.5);
    for (const [i, p] of after.entries()) {
      expect(p.paused).toBe(false);
      expect(p.frames).toBeGreaterThan(3);
      // Looping clips: time moved (modulo the clip) since t0.
      expect(p.t).not.toBe(t0[i]);
    }
    for (const id of ['a', 'b']) {
      const e = await events(s, id);
      expect(e.load).toBe(1);
      expect(e.play).toBeGreaterThanOrEqual(1);
      expect(e.timeupdate).toBeGreaterThan(3);
      expect(e.progress).toBeGreaterThanOrEqual(2); // bytes of both files arrived
      expect(e.error).toBeUndefined();
    }
    s.expectClean();
  });

  it('pauses a player that scrolls out of view and resumes it when it is back', async () => {
    const s = await openWidgetPage(`<sinew-player id="a" ${WALK} autoplay loop></sinew-player><div style="height: 3000px"></div><p id="bottom">end</p>`);
    await waitLoaded(s, 'a');
    await s.page.waitForFunction(() => !(document.getElementById('a') as HTMLElementTagNameMap['sinew-player']).paused);
    await s.page.evaluate(() => window.scrollTo(0, 2500));
    await s.page.waitForFunction(() => (document.getElementById('a') as HTMLElementTagNameMap['sinew-player']).paused, null, { timeout: 5000 });
    const off = await s.page.evaluate(async () => {
      const p = document.getElementById('a') as HTMLElementTagNameMap['sinew-player'];
      const t = p.currentTime;
      const frames = p.framesRendered;
      await new Promise((r) => setTimeout(r, 500));
      return { advanced: p.currentTime - t, drawn: p.framesRendered - frames };
    });
    expect(off).toEqual({ advanced: 0, drawn: 0 });
    expect((await events(s, 'a')).pause).toBe(1);
    await s.page.evaluate(() => window.scrollTo(0, 0));
    await s.page.waitForFunction(() => !(document.getElementById('a') as HTMLElementTagNameMap['sinew-player']).paused, null, { timeout: 5000 });
    // A player the reader paused stays paused when it comes back.
    await s.page.evaluate(() => (document.getElementById('a') as HTMLElementTagNameMap['sinew-player']).pause());
    await s.page.evaluate(() => window.scrollTo(0, 2500));
    await s.page.waitForTimeout(300);
    await s.page.evaluate(() => window.scrollTo(0, 0));
    await s.page.waitForTimeout(300);
    expect(await s.page.evaluate(() => (document.getElementById('a') as HTMLElementTagNameMap['sinew-player']).paused)).toBe(true);
    s.expectClean();
  });

  it('a lazy player far down the page fetches nothing and has no WebGL context until it comes near', async () => {
    const s = await openWidgetPage(`<div style="height: 2400px"></div><sinew-player id="lazy" ${RUN} loading="lazy" autoplay loop></sinew-player>`);
    await s.page.waitForFunction(() => customElements.get('sinew-player') !== undefined);
    await s.page.waitForTimeout(800); // time enough for any eager fetch to have started
    const before = await s.page.evaluate(() => {
      const p = document.getElementById('lazy') as HTMLElementTagNameMap['sinew-player'];
      return { active: p.rendererActive, figures: p.figures.length, loading: p.loading };
    });
    expect(before).toEqual({ active: false, figures: 0, loading: 'lazy' });
    const heavy = (u: string) => /clips\/|anatomy\/|muscle-worker|ffmpeg/.test(u);
    expect(s.requests.filter(heavy)).toEqual([]);
    // 2400 px down, 640 px viewport: scrolling to 1600 puts it 160 px below the fold, inside the 200 px margin.
    await s.page.evaluate(() => window.scrollTo(0, 1600));
    await waitLoaded(s, 'lazy');
    await s.page.waitForFunction(() => (document.getElementById('lazy') as HTMLElementTagNameMap['sinew-player']).rendererActive);
    expect(s.requests.filter((u) => u.endsWith('/clips/09/09_01.amc'))).toHaveLength(1);
    s.expectClean();
  });

  it('toBlob gives a PNG of the frame on screen, the size of the view', async () => {
    const s = await openWidgetPage(`<sinew-player id="a" ${WALK} time="1" camera="side"></sinew-player>`);
    await waitLoaded(s, 'a');
    const shot = await s.page.evaluate(async () => {
      const p = document.getElementById('a') as HTMLElementTagNameMap['sinew-player'];
      const blob = await p.toBlob();
      const head = Array.from(new Uint8Array(await blob.slice(0, 8).arrayBuffer()));
      const bitmap = await createImageBitmap(blob);
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext('2d')!;
      ctx.drawImage(bitmap, 0, 0);
      const data = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      // Pixels far from the background (#16181d): the figure and the lit floor.
      let figure = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (Math.abs(data[i]! - 0x16) + Math.abs(data[i + 1]! - 0x18) + Math.abs(data[i + 2]! - 0x1d) > 150) figure++;
      }
      // The same frame read back from WebGL, for comparison.
      const live = p.capturePixels()!;
      let differing = 0;
      for (let i = 0; i < live.data.length; i += 4) if (Math.abs(live.data[i]! - data[i]!) > 8) differing++;
      return { type: blob.type, head, width: bitmap.width, height: bitmap.height, figure, differing, time: p.currentTime, liveW: live.width, liveH: live.height };
    });
    expect(shot.type).toBe('image/png');
    expect(shot.head).toEqual([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    expect([shot.width, shot.height]).toEqual([400, 300]);
    expect([shot.liveW, shot.liveH]).toEqual([400, 300]);
    expect(shot.time).toBe(1);
    expect(shot.figure).toBeGreaterThan(500);
    expect(shot.differing).toBeLessThan(400 * 300 * 0.01);
    s.expectClean();
  });
});
