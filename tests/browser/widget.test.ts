// <sinew-player> as a widget on someone else's page: pages that import dist/sinew-player.js (served
// by the test browser on the app's origin, see OpenOptions.pages) with several players, lazy ones,
// off-screen ones; the element's attributes, toBlob, the error message, keyboard and touch, and
// ffmpeg fetched only once a recording starts.

import { createServer } from 'node:http';
import type { AddressInfo } from 'node:net';

import { describe, expect, it } from 'vitest';

import { installPageHelpers, type PageSession, useBrowserApp } from './harness.ts';
import { imageStats } from './image-compare.ts';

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
      if (type === 'load') (window.__loadTimes ??= {})[t.id] = t.currentTime;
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
  return app.open('widget-test.html', {
    pages: { 'widget-test.html': widgetPage(body, style) },
    initScript: COUNT_EVENTS,
    viewport,
  });
}

function events(s: PageSession, id: string): Promise<Record<string, number>> {
  return s.page.evaluate(
    (id) => (window as unknown as { __events: Record<string, Record<string, number>> }).__events[id] ?? {},
    id,
  );
}

async function waitLoaded(s: PageSession, id: string, timeout = 30_000): Promise<void> {
  // `figures` is undefined until the module has defined the element.
  await s.page.waitForFunction((id) => (sinewPlayer(id).figures?.length ?? 0) > 0, id, { timeout });
}

const WALK = 'asf="clips/02/02.asf" amc="clips/02/02_01.amc"';
const RUN = 'asf="clips/09/09-run.asf" amc="clips/09/09_01.amc"';

describe('<sinew-player> from dist/sinew-player.js', () => {
  it('plays two players on one page, each firing load and timeupdate', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="a" ${WALK} autoplay loop></sinew-player><sinew-player id="b" ${RUN} autoplay loop speed="0.5"></sinew-player>`,
    );
    await waitLoaded(s, 'a');
    await waitLoaded(s, 'b');
    const t0 = await s.page.evaluate(() => ['a', 'b'].map((id) => sinewPlayer(id).currentTime));
    await s.page.waitForFunction(
      (t0) => ['a', 'b'].every((id, i) => sinewPlayer(id).framesRendered > 3 && sinewPlayer(id).currentTime !== t0[i]),
      t0,
    );
    const after = await s.page.evaluate(() =>
      ['a', 'b'].map((id) => {
        const p = sinewPlayer(id);
        return {
          t: p.currentTime,
          paused: p.paused,
          frames: p.framesRendered,
          figures: p.figures.map((f) => f.amcFile),
          speed: p.speed,
        };
      }),
    );
    expect(after[0].figures).toEqual(['02_01.amc']);
    expect(after[1].figures).toEqual(['09_01.amc']);
    expect(after[1].speed).toBe(0.5);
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
    const s = await openWidgetPage(
      `<sinew-player id="a" ${WALK} autoplay loop></sinew-player><div style="height: 3000px"></div><p id="bottom">end</p>`,
    );
    await waitLoaded(s, 'a');
    await s.page.waitForFunction(() => !sinewPlayer('a').paused);
    await s.page.evaluate(() => window.scrollTo(0, 2500));
    await s.page.waitForFunction(() => sinewPlayer('a').paused);
    const off = await s.page.evaluate(async () => {
      const p = sinewPlayer('a');
      await untilSteady(() => p.framesRendered); // the frame that shows the paused pose may still be on its way
      const t = p.currentTime;
      const frames = p.framesRendered;
      await animationFrames(30);
      return { advanced: p.currentTime - t, drawn: p.framesRendered - frames };
    });
    expect(off).toEqual({ advanced: 0, drawn: 0 });
    expect((await events(s, 'a')).pause).toBe(1);
    await s.page.evaluate(() => window.scrollTo(0, 0));
    await s.page.waitForFunction(() => !sinewPlayer('a').paused);
    // A player the reader paused stays paused when it comes back.
    await s.page.evaluate(() => sinewPlayer('a').pause());
    // The visibility observer reports within a frame or two of a scroll; 10 frames each way.
    await s.page.evaluate(async () => {
      window.scrollTo(0, 2500);
      await animationFrames(10);
      window.scrollTo(0, 0);
      await animationFrames(10);
    });
    expect(await s.page.evaluate(() => sinewPlayer('a').paused)).toBe(true);
    s.expectClean();
  });

  it('an autoplay player that loads off-screen does not play there; it starts when scrolled into view', async () => {
    const s = await openWidgetPage(
      `<div style="height: 3000px"></div><sinew-player id="below" ${WALK} autoplay loop></sinew-player>`,
    );
    await waitLoaded(s, 'below');
    // Two rendered frames after the load: the viewport observer has reported by then.
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const off = await s.page.evaluate(() => {
      const p = sinewPlayer('below');
      return { paused: p.paused, time: p.currentTime };
    });
    expect(off).toEqual({ paused: true, time: 0 });
    expect((await events(s, 'below')).play ?? 0).toBe(0);
    await s.page.evaluate(() => document.getElementById('below')!.scrollIntoView());
    // (coming near rebuilds the released WebGL stage first: seconds on a loaded software-GL machine)
    await s.page.waitForFunction(() => !sinewPlayer('below').paused, null, { timeout: 30_000 });
    expect((await events(s, 'below')).play).toBe(1);
    s.expectClean();
  });

  it('a lazy player far down the page fetches nothing and has no WebGL context until it comes near', async () => {
    const s = await openWidgetPage(
      `<div style="height: 2400px"></div><sinew-player id="lazy" ${RUN} loading="lazy" poster="favicon.svg" autoplay loop></sinew-player>`,
    );
    await s.page.waitForFunction(() => customElements.get('sinew-player') !== undefined);
    await s.page.waitForLoadState('networkidle'); // any eager fetch would have started (and ended)
    const before = await s.page.evaluate(() => {
      const p = sinewPlayer('lazy');
      const poster = p.shadowRoot!.querySelector<HTMLImageElement>('img.poster');
      return {
        active: p.rendererActive,
        figures: p.figures.length,
        loading: p.loading,
        poster: poster && !poster.hidden ? new URL(poster.src).pathname : null,
      };
    });
    expect(before).toEqual({ active: false, figures: 0, loading: 'lazy', poster: '/favicon.svg' });
    const heavy = (u: string) => /clips\/|anatomy\/|muscle-worker|ffmpeg/.test(u);
    expect(s.requests.filter(heavy)).toEqual([]);
    // 2400 px down, 640 px viewport: scrolling to 1600 puts it 160 px below the fold, inside the 200 px margin.
    await s.page.evaluate(() => window.scrollTo(0, 1600));
    await waitLoaded(s, 'lazy');
    await s.page.waitForFunction(() => sinewPlayer('lazy').rendererActive);
    expect(s.requests.filter((u) => u.endsWith('/clips/09/09_01.amc'))).toHaveLength(1);
    // In view and drawn: the poster has made way for the clip.
    await s.page.evaluate(() => window.scrollTo(0, 2400));
    await s.page.waitForFunction(
      () => sinewPlayer('lazy').shadowRoot!.querySelector<HTMLImageElement>('img.poster')!.hidden,
    );
    s.expectClean();
  });

  it('toBlob gives a PNG of the frame on screen, the size of the view, once its bones have loaded', async () => {
    const s = await openWidgetPage(`<sinew-player id="a" ${WALK} view="sticks" time="1" camera="side"></sinew-player>`);
    await waitLoaded(s, 'a');
    // Hold the bone meshes' download, switch to the skeleton view and ask for a picture at once.
    let release = () => {};
    const held = new Promise<void>((resolve) => (release = resolve));
    let asked = false;
    await s.context.route('**/anatomy/myosuite-bones.bin', async (route) => {
      asked = true;
      await held;
      await route.continue();
    });
    type Window2 = { __blob: Promise<Blob>; __blobDone: boolean };
    await s.page.evaluate(() => {
      const w = window as unknown as Window2;
      const p = sinewPlayer('a');
      p.view = 'skeleton';
      w.__blobDone = false;
      w.__blob = p.toBlob().finally(() => (w.__blobDone = true));
    });
    await expect.poll(() => asked, { timeout: 30_000 }).toBe(true);
    expect(await s.page.evaluate(() => (window as unknown as Window2).__blobDone)).toBe(false);
    release();
    const shot = await s.page.evaluate(async () => {
      const p = sinewPlayer('a');
      const blob = await (window as unknown as Window2).__blob;
      const head = Array.from(new Uint8Array(await blob.slice(0, 8).arrayBuffer()));
      const bitmap = await createImageBitmap(blob);
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext('2d')!;
      ctx.drawImage(bitmap, 0, 0);
      const data = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      // Pixels far from the background (#16181d): the figure and the lit floor.
      let figure = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (Math.abs(data[i] - 0x16) + Math.abs(data[i + 1] - 0x18) + Math.abs(data[i + 2] - 0x1d) > 150) figure++;
      }
      // The same frame read back from WebGL, for comparison.
      const live = p.capturePixels()!;
      let differing = 0;
      for (let i = 0; i < live.data.length; i += 4) if (Math.abs(live.data[i] - data[i]) > 8) differing++;
      return {
        type: blob.type,
        head,
        width: bitmap.width,
        height: bitmap.height,
        figure,
        differing,
        time: p.currentTime,
        liveW: live.width,
        liveH: live.height,
      };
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

  it("a recording waits for its view's layers: muscles recorded while their model downloads are there", async () => {
    const s = await openWidgetPage(`<sinew-player id="a" ${WALK} view="sticks" time="1" camera="side"></sinew-player>`);
    await waitLoaded(s, 'a');
    // Hold the body model's download until the recording has asked for the muscles view.
    let release = () => {};
    const held = new Promise<void>((resolve) => (release = resolve));
    let asked = false;
    await s.context.route('**/anatomy/myofullbody.json', async (route) => {
      asked = true;
      await held;
      await route.continue();
    });
    type Window2 = { __first: Promise<number[]>; __firstDone: boolean; __pixels: (b: Blob) => Promise<number[]> };
    await s.page.evaluate(() => {
      const w = window as unknown as Window2;
      w.__pixels = async (blob) => {
        const bitmap = await createImageBitmap(blob);
        const ctx = new OffscreenCanvas(bitmap.width, bitmap.height).getContext('2d')!;
        ctx.drawImage(bitmap, 0, 0);
        return Array.from(ctx.getImageData(0, 0, bitmap.width, bitmap.height).data);
      };
      w.__firstDone = false;
      w.__first = sinewPlayer('a')
        .record({ format: 'png', width: 320, height: 240, view: 'muscles-only' })
        .then(w.__pixels)
        .finally(() => (w.__firstDone = true));
    });
    await expect.poll(() => asked, { timeout: 30_000 }).toBe(true);
    expect(await s.page.evaluate(() => (window as unknown as Window2).__firstDone)).toBe(false);
    release();
    const [first, again] = await s.page.evaluate(async () => {
      const w = window as unknown as Window2;
      const first = await w.__first;
      const blob = await sinewPlayer('a').record({ format: 'png', width: 320, height: 240, view: 'muscles-only' });
      return [first, await w.__pixels(blob)];
    });
    // The held recording shows what one made with the model already here shows: the muscles.
    let differing = 0;
    for (let i = 0; i < first.length; i += 4) if (Math.abs(first[i] - again[i]) > 8) differing++;
    expect(first.length).toBe(320 * 240 * 4);
    expect(differing).toBeLessThan(320 * 240 * 0.002); // without the muscles: ~1,500 (2 %)
    s.expectClean();
  });

  it('a pause() asked for while an autoplay is held off-screen holds: scrolled into view, it stays paused', async () => {
    const s = await openWidgetPage(
      `<div style="height: 3000px"></div><sinew-player id="below" ${WALK} autoplay loop></sinew-player>`,
    );
    await waitLoaded(s, 'below');
    await s.page.evaluate(() => {
      const p = sinewPlayer('below');
      p.pause(); // as a link's `t` does
      p.seek(0.5);
      p.scrollIntoView();
    });
    await s.page.waitForFunction(() => sinewPlayer('below').rendererActive, null, { timeout: 30_000 });
    // Two rendered frames on screen: the viewport observer has reported by then.
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const on = await s.page.evaluate(() => {
      const p = sinewPlayer('below');
      return { paused: p.paused, time: p.currentTime };
    });
    expect(on).toEqual({ paused: true, time: 0.5 });
    expect((await events(s, 'below')).play ?? 0).toBe(0);
    s.expectClean();
  });

  it('takes its attributes: view, camera and speed reflect; start/end bound playback; time is where it starts', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="a" ${WALK} view="sticks" camera="front" speed="2" start="1" end="1.6" time="1.2" loop autoplay></sinew-player>` +
        `<sinew-player id="b" ${RUN} start="0.5" end="0.8" autoplay></sinew-player>`,
    );
    await waitLoaded(s, 'a');
    const firstShown = await s.page.evaluate(
      () => (window as unknown as { __loadTimes: Record<string, number> }).__loadTimes.a,
    );
    expect(firstShown).toBeGreaterThanOrEqual(1.2);
    expect(firstShown).toBeLessThan(1.3);
    // Sample the looping range for a while: never outside [1, 1.6], and it wraps.
    const seen = await s.page.evaluate(async () => {
      const p = sinewPlayer('a');
      let min = Infinity;
      let max = -Infinity;
      const end = performance.now() + 1500;
      // Read between frames as well as at them: the clock runs on between ticks, the time shown must not
      // (setTimeout 0 yields to the task queue between two animation frames; it waits for no time).
      for (let i = 0; performance.now() < end; i++) {
        await new Promise((r) => (i % 2 ? requestAnimationFrame(r) : setTimeout(r, 0)));
        min = Math.min(min, p.currentTime);
        max = Math.max(max, p.currentTime);
      }
      return {
        min,
        max,
        paused: p.paused,
        view: p.viewMode,
        preset: p.cameraPreset,
        rate: p.playbackRate,
        range: p.loopRange,
      };
    });
    expect(seen.min).toBeGreaterThanOrEqual(1);
    expect(seen.max).toBeLessThanOrEqual(1.6);
    expect(seen.max - seen.min).toBeGreaterThan(0.45); // at 2x for 1.5 s it went round
    expect(seen).toMatchObject({ paused: false, view: 'sticks', preset: 'front', rate: 2, range: [1, 1.6] });

    // Without loop, the range end is the end: paused there, `ended` fired.
    await s.page.waitForFunction(() => sinewPlayer('b').paused, null, { timeout: 10_000 });
    expect(await s.page.evaluate(() => sinewPlayer('b').currentTime)).toBe(0.8);
    expect((await events(s, 'b')).ended).toBe(1);

    const reflected = await s.page.evaluate(() => {
      const p = sinewPlayer('a');
      p.view = 'markers';
      const viewAttr = p.getAttribute('view');
      p.setAttribute('view-mode', 'sticks'); // the older name still works
      const fromAlias = p.view;
      p.speed = 0.25;
      const speedAttr = p.getAttribute('speed');
      p.setAttribute('speed', '9'); // clamped, and the attribute says what is used
      const clamped = [p.playbackRate, p.getAttribute('speed')];
      p.camera = 'side';
      const camera = [p.getAttribute('camera'), p.cameraPreset];
      p.setAttribute('camera', 'orbit:30,10,4,0.5,0.9,0');
      p.end = Infinity;
      p.start = 0;
      return {
        viewAttr,
        fromAlias,
        speedAttr,
        clamped,
        camera,
        endAttr: p.hasAttribute('end'),
        range: p.loopRange,
        loading: p.loading,
        alt: p.alt,
      };
    });
    expect(reflected).toEqual({
      viewAttr: 'markers',
      fromAlias: 'sticks',
      speedAttr: '0.25',
      clamped: [4, '4'],
      camera: ['side', 'side'],
      endAttr: false,
      range: null, // start 0 and no end: the whole clip
      loading: 'eager',
      alt: '',
    });
    await expect
      .poll(() => s.page.evaluate(() => sinewPlayer('a').cameraOrbit))
      .toMatchObject({
        azimuthDeg: expect.closeTo(30, 1),
        elevationDeg: expect.closeTo(10, 1),
        distance: expect.closeTo(4, 2),
      });
    s.expectClean();
  });

  it('shows a failed load as text over its view, unless the page handles the error event', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="own" asf="clips/02/02.asf" amc="clips/02/02.asf"></sinew-player>` +
        `<sinew-player id="handled" asf="clips/02/02.asf" amc="clips/02/02.asf"></sinew-player>` +
        `<script>document.getElementById('handled').addEventListener('error', (e) => e.preventDefault());</script>`,
    );
    await s.page.waitForFunction(() => (window as unknown as { __errors: unknown[] }).__errors.length === 2);
    const errors = await s.page.evaluate(
      () => (window as unknown as { __errors: Array<{ id: string; detail: Record<string, unknown> }> }).__errors,
    );
    for (const e of errors) {
      // An ASF given as the motion: the fetch path (the app's, src/share/fetch-clip.ts) says so.
      expect(e.detail).toMatchObject({ type: 'fetch', code: 'not-amc', file: '02.asf' });
      expect(e.detail.message).toContain('looks like an ASF skeleton file');
    }
    const shown = await s.page.evaluate(() =>
      ['own', 'handled'].map((id) => {
        const p = sinewPlayer(id);
        const box = p.shadowRoot!.querySelector('.error');
        return { message: p.errorMessage, elements: box ? box.children.length : -1 };
      }),
    );
    expect(shown[0].message).toContain('02.asf');
    expect(shown[0].message).toBe(errors.find((e) => e.id === 'own')!.detail.message);
    expect(shown[0].elements).toBe(0); // plain text, no markup
    expect(shown[1].message).toBe('');
    // A good load clears the message.
    await s.page.evaluate(() =>
      sinewPlayer('own').load({
        asf: 'clips/02/02.asf',
        amc: 'clips/02/02_01.amc',
      }),
    );
    expect(await s.page.evaluate(() => sinewPlayer('own').errorMessage)).toBe('');
    // The parse errors are the point of this test; nothing else went wrong.
    expect(s.consoleErrors).toEqual([]);
    s.expectNoForeignRequests();
  });

  it('asf/amc URLs go through the app fetch path: a web page instead of the motion is named as such', async () => {
    const s = await openWidgetPage(`<sinew-player id="a" asf="clips/02/02.asf" amc="index.html"></sinew-player>`);
    await s.page.waitForFunction(() => (window as unknown as { __errors: unknown[] }).__errors.length === 1);
    const [e] = await s.page.evaluate(
      () => (window as unknown as { __errors: Array<{ detail: Record<string, unknown> }> }).__errors,
    );
    expect(e.detail).toMatchObject({ type: 'fetch', code: 'html', file: 'index.html' });
    expect(e.detail.message).toContain('a web page (HTML) came back instead of the file');
    s.expectNoForeignRequests();
  });

  it('is focusable and named by alt; Space plays and pauses, arrows turn the view, a touch drag orbits', async () => {
    const s = await openWidgetPage(`<sinew-player id="a" ${WALK} alt="Walking, for the keyboard test"></sinew-player>`);
    await waitLoaded(s, 'a');
    // Chromium's own accessibility tree (the element's role and name come from ElementInternals).
    const cdp = await s.context.newCDPSession(s.page);
    const { nodes } = (await cdp.send('Accessibility.getFullAXTree')) as {
      nodes: Array<{ role?: { value: string }; name?: { value: string } }>;
    };
    expect(
      nodes.filter((n) => n.role?.value === 'application' && n.name?.value === 'Walking, for the keyboard test'),
    ).toHaveLength(1);
    await s.page.keyboard.press('Tab');
    expect(await s.page.evaluate(() => document.activeElement?.id)).toBe('a');
    await s.page.keyboard.press('Space');
    expect(await s.page.evaluate(() => sinewPlayer('a').paused)).toBe(false);
    await s.page.keyboard.press('Space');
    expect(await s.page.evaluate(() => sinewPlayer('a').paused)).toBe(true);
    const azimuth = () => s.page.evaluate(() => sinewPlayer('a').cameraOrbit!.azimuthDeg);
    // Paused, the player draws only while its camera moves: it has settled when drawing stops.
    const settled = () => s.page.evaluate(() => untilSteady(() => sinewPlayer('a').framesRendered));
    await settled(); // the opening camera move
    const before = await azimuth();
    await s.page.keyboard.press('ArrowRight');
    await settled();
    const turned = await azimuth();
    expect(Math.abs(((turned - before + 540) % 360) - 180)).toBeCloseTo(15, 0);

    // One finger dragged across the view orbits the camera (touch input through the DevTools protocol).
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 1 });
    const box = (await s.page.locator('#a').boundingBox())!;
    const y = box.y + box.height / 2;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: box.x + 100, y }] });
    for (let k = 1; k <= 10; k++) {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: box.x + 100 + k * 18, y }] });
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await settled();
    const dragged = await azimuth();
    expect(Math.abs(((dragged - turned + 540) % 360) - 180)).toBeGreaterThan(10);
    s.expectClean();
  });

  it('fetches ffmpeg.wasm only once a recording needs it', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="a" ${RUN} autoplay loop></sinew-player>`,
      'sinew-player { width: 320px; height: 240px; }',
    );
    await waitLoaded(s, 'a');
    await s.page.waitForLoadState('networkidle'); // what the page fetches by itself, it has fetched
    const ffmpeg = () => s.requests.filter((u) => /ffmpeg/.test(u));
    expect(ffmpeg()).toEqual([]);
    // PNG and MP4 (WebCodecs in Chromium) need no ffmpeg.
    const png = await s.page.evaluate(
      async () =>
        (
          await sinewPlayer('a').record({
            format: 'png',
            width: 64,
            height: 48,
          })
        ).type,
    );
    expect(png).toBe('image/png');
    expect(ffmpeg()).toEqual([]);
    const gif = await s.page.evaluate(async () => {
      const p = sinewPlayer('a');
      const blob = await p.record({ format: 'gif', from: 0, to: 0.2, fps: 24, width: 64, height: 48 });
      return { type: blob.type, size: blob.size, head: new TextDecoder().decode(await blob.slice(0, 6).arrayBuffer()) };
    });
    expect(gif.type).toBe('image/gif');
    expect(gif.head).toBe('GIF89a');
    expect(ffmpeg().some((u) => /ffmpeg-core-[\w-]+\.wasm$/.test(u))).toBe(true);
    expect((await events(s, 'a')).progress).toBeGreaterThan(2); // load bytes, then recorded frames
    s.expectClean();
  });

  it('gives its WebGL context back when far away, and comes back with the same view', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="a" ${WALK} autoplay loop camera="orbit:40,12,4,0,0.9,0"></sinew-player><div style="height: 4000px"></div>`,
    );
    await waitLoaded(s, 'a');
    await s.page.waitForFunction(() => sinewPlayer('a').rendererActive);
    // The camera move to the orbit has finished (the player plays on, so its frames do not stop).
    await s.page.evaluate(() => untilSteady(() => sinewPlayer('a').cameraOrbit));
    const orbit = await s.page.evaluate(() => sinewPlayer('a').cameraOrbit);
    await s.page.evaluate(() => window.scrollTo(0, 3000));
    await s.page.waitForFunction(() => !sinewPlayer('a').rendererActive, null, { timeout: 10_000 });
    expect(await s.page.evaluate(() => sinewPlayer('a').paused)).toBe(true);
    await s.page.evaluate(() => window.scrollTo(0, 0));
    await s.page.waitForFunction(() => {
      const p = sinewPlayer('a');
      return p.rendererActive && !p.paused && p.figures.length === 1;
    });
    const back = await s.page.evaluate(() => sinewPlayer('a').cameraOrbit);
    expect(back!.azimuthDeg).toBeCloseTo(orbit!.azimuthDeg, 3);
    expect(back!.elevationDeg).toBeCloseTo(orbit!.elevationDeg, 3);
    expect(back!.distance).toBeCloseTo(orbit!.distance, 3);
    s.expectClean();
  });

  it('draws again after its WebGL context is lost: restored by the browser, or rebuilt when it is not', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="a" ${WALK} time="1" camera="front"></sinew-player>`,
      'sinew-player { width: 480px; height: 320px; }',
    );
    await waitLoaded(s, 'a');
    const player = s.page.locator('#a');
    const bone = async () => (await imageStats(app.browser, await player.screenshot(), null)).bone;
    await s.page.waitForFunction(() => sinewPlayer('a').framesRendered > 0);
    const before = await bone();
    expect(before).toBeGreaterThan(0.005); // the figure's bones are on screen
    /** Loses the canvas' context through WEBGL_lose_context; `restore` gives it back at once. */
    const lose = (restore: boolean) =>
      s.page.evaluate((restore) => {
        const p = sinewPlayer('a');
        const canvas = p.shadowRoot!.querySelector('canvas')!;
        const ext = canvas.getContext('webgl2')!.getExtension('WEBGL_lose_context')!;
        (window as unknown as { lostCanvas: HTMLCanvasElement }).lostCanvas = canvas;
        // Restored in a task of its own, after the loss event's dispatch (not a wait: no time passes).
        if (restore)
          canvas.addEventListener('webglcontextlost', () => setTimeout(() => ext.restoreContext(), 0), { once: true });
        const frames = p.framesRendered;
        ext.loseContext();
        return frames;
      }, restore);
    const drawnAgain = (frames: number, sameCanvas: boolean) =>
      s.page.waitForFunction(
        ([frames, same]) => {
          const p = sinewPlayer('a');
          const canvas = p.shadowRoot!.querySelector('canvas');
          const lost = (window as unknown as { lostCanvas: HTMLCanvasElement }).lostCanvas;
          return (
            p.framesRendered > frames && (canvas === lost) === same && !canvas!.getContext('webgl2')!.isContextLost()
          );
        },
        [frames, sameCanvas] as const,
        { timeout: 30_000 },
      );
    // A GPU reset: the browser restores the context; three.js rebuilds its state and the player redraws.
    await drawnAgain(await lose(true), true);
    expect(await bone()).toBeGreaterThan(before * 0.8);
    // Reclaimed for good (as when a page has more than ~16 contexts): a new canvas and stage.
    await drawnAgain(await lose(false), false);
    expect(await bone()).toBeGreaterThan(before * 0.8);
    s.expectClean();
  });

  it('runs the muscles of several players in one worker', async () => {
    const s = await openWidgetPage(
      `<sinew-player id="a" ${WALK} view="muscles" time="1"></sinew-player><sinew-player id="b" ${RUN} view="muscles-only" time="0.5"></sinew-player>`,
      'sinew-player { width: 320px; height: 240px; }',
    );
    await s.page.waitForFunction(
      () =>
        ['a', 'b'].every((id) => {
          const p = sinewPlayer(id);
          return p.muscleClientMode === 'worker' && (p.muscleState?.('recfem_r')?.length ?? 0) > 0; // undefined until defined
        }),
      null,
      { timeout: 30_000 },
    );
    // Both players' muscles were built from the worker's frames (each a different clip and pose).
    const drawn = await s.page.evaluate(() =>
      ['a', 'b'].map((id) => {
        const p = sinewPlayer(id);
        return p.muscleState('recfem_r')?.length ?? NaN;
      }),
    );
    expect(drawn[0]).toBeGreaterThan(0.2);
    expect(drawn[1]).toBeGreaterThan(0.2);
    expect(drawn[0]).not.toBe(drawn[1]);
    const muscleWorkers = s.page.workers().filter((w) => /muscle-worker/.test(w.url()));
    expect(muscleWorkers).toHaveLength(1);
    s.expectClean();
  });

  it('works from another origin: the module, its asset and its workers (muscles, plot, ffmpeg) load on a page elsewhere, and it records there', async () => {
    // The page comes from a second server (another port: another origin) and imports the module
    // from the app's server, which allows local origins by CORS (vite preview's default).
    const home = app.server.origin;
    const html = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>elsewhere</title>
<script type="module" src="${home}/sinew-player.js"></script></head><body>
<sinew-player id="a" style="width:400px;height:300px" asf="${home}/clips/02/02.asf" amc="${home}/clips/02/02_01.amc" view="muscles" time="1" plot="recfem_r"></sinew-player>
<script>addEventListener('muscletrack', (e) => { if (e.detail.complete) window.trackDone = e.detail; });</script></body></html>`;
    const elsewhere = createServer((_req, res) => res.writeHead(200, { 'content-type': 'text/html' }).end(html));
    await new Promise<void>((resolve) => elsewhere.listen(0, '127.0.0.1', resolve));
    const page = `http://127.0.0.1:${(elsewhere.address() as AddressInfo).port}/`;
    const context = await app.browser.newContext({ viewport: { width: 800, height: 600 } });
    await installPageHelpers(context);
    try {
      const errors: string[] = [];
      const tab = await context.newPage();
      tab.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
      tab.on('pageerror', (e) => errors.push(e.message));
      // Every worker the page starts, including ones that have ended by the time we look (the plot's
      // worker closes when its client is done with it).
      const started: string[] = [];
      tab.on('worker', (w) => started.push(w.url()));
      await tab.goto(page);
      await tab
        .waitForFunction(() => customElements.get('sinew-player') !== undefined, null, { timeout: 10_000 })
        .catch(() => {
          throw new Error(`the module did not load: ${errors.join('; ')}`);
        });
      await tab.waitForFunction(
        () => {
          const p = sinewPlayer('a');
          return p.figures.length === 1 && (p.muscleState('recfem_r')?.length ?? 0) > 0;
        },
        null,
        { timeout: 30_000 },
      );
      expect(await tab.evaluate(() => sinewPlayer('a').muscleClientMode)).toBe('worker');
      // The plot's whole-clip track was computed in its worker, not on the main thread.
      await tab.waitForFunction(() => (window as unknown as { trackDone?: unknown }).trackDone !== undefined, null, {
        timeout: 60_000,
      });
      expect(await tab.evaluate(() => (window as unknown as { trackDone: { mode: string } }).trackDone.mode)).toBe(
        'worker',
      );
      // ffmpeg.wasm runs from there too: its worker starts like the others and imports the core by CORS.
      const mp4 = await tab.evaluate(async () => {
        const p = sinewPlayer('a');
        const blob = await p.record({
          format: 'mp4',
          encoder: 'ffmpeg',
          fps: 24,
          width: 320,
          height: 180,
          from: 0,
          to: 0.25,
        });
        return { type: blob.type, head: Array.from(new Uint8Array(await blob.slice(4, 8).arrayBuffer())) };
      });
      expect(mp4).toEqual({ type: 'video/mp4', head: [0x66, 0x74, 0x79, 0x70] }); // 'ftyp'
      // All three workers started from same-origin blobs that import the module's worker files; the blob
      // URLs were revoked once the workers existed (a revoked URL no longer fetches).
      const blobs = started.filter((u) => /^blob:/.test(u));
      expect(blobs).toHaveLength(3); // muscles, lengths, ffmpeg
      expect(errors).toEqual([]); // before the fetches below, which log ERR_FILE_NOT_FOUND
      expect(
        await tab.evaluate(
          (urls) =>
            Promise.all(
              urls.map((u) =>
                fetch(u).then(
                  () => 'alive',
                  () => 'revoked',
                ),
              ),
            ),
          blobs,
        ),
      ).toEqual(['revoked', 'revoked', 'revoked']);
    } finally {
      await context.close();
      await new Promise((resolve) => elsewhere.close(resolve));
    }
  });
});
