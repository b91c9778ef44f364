// Share links in the app, end to end in Chromium: a link to hosted files restores time, view, camera
// and speed (read back from the element); the address follows the view without history entries and
// a hand-edited fragment is applied; the Share button's link round-trips; a self-contained link of a
// dropped clip opens with no network and poses within the quantization bound; each failure (404, not
// an ASF, CORS, too large) shows its message while the default clip still plays; ?clip= twice loads
// two figures, with a progress indicator.

import { readFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { join } from 'node:path';

import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { parseAsf } from '../../src/formats/asf.ts';
import { buildSkeleton } from '../../src/kinematics/skeleton.ts';
import { endErrorBound } from '../pack-bound.ts';
import { dropFiles, fixtureText, installPageHelpers, type PageSession, REPO_ROOT, useBrowserApp } from './harness.ts';

const app = useBrowserApp();

interface PlayerState {
  t: number;
  paused: boolean;
  speed: number;
  view: string;
  preset: string | null;
  orbit: { azimuthDeg: number; elevationDeg: number; distance: number; target: number[] } | null;
  loop: number[] | null;
  figures: string[];
}

/** Wait until the page applied its address (ShareUi.ready), then read the element's state. */
async function ready(page: Page): Promise<void> {
  await page.waitForFunction(
    () =>
      Boolean((window as unknown as { sinew?: { app: { share: { ready: unknown } | null } } }).sinew?.app.share?.ready),
    null,
    { timeout: 30_000 },
  );
  await page.evaluate(
    () => (window as unknown as { sinew: { app: { share: { ready: Promise<unknown> } } } }).sinew.app.share.ready,
  );
}

async function readState(page: Page): Promise<PlayerState> {
  return page.evaluate(() => {
    const p = sinewPlayer();
    const o = p.cameraOrbit;
    return {
      t: p.currentTime,
      paused: p.paused,
      speed: p.playbackRate,
      view: p.viewMode,
      preset: p.cameraPreset,
      orbit: o
        ? { azimuthDeg: o.azimuthDeg, elevationDeg: o.elevationDeg, distance: o.distance, target: [...o.target] }
        : null,
      loop: p.loopRange ? [...p.loopRange] : null,
      figures: p.figures.map((f) => f.amcFile),
    };
  });
}

async function openLink(path: string, options?: Parameters<typeof app.open>[1]): Promise<PageSession> {
  const s = await app.open(path, options);
  await ready(s.page);
  return s;
}

async function errorPanel(page: Page): Promise<string> {
  return (await page.textContent('#errors')) ?? '';
}

/** Serves tests/fixtures files on a second local origin, with or without the CORS header. */
function startOtherOrigin(): Promise<{ origin: string; server: Server }> {
  const server = createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://x');
    const [, mode, ...rest] = url.pathname.split('/');
    const cors = mode === 'cors' ? { 'Access-Control-Allow-Origin': '*' } : {};
    if (rest.join('/') === 'huge.amc') {
      // Declares 70 MB; the client must refuse it from the header, before any body arrives.
      res.writeHead(200, { ...cors, 'Content-Type': 'text/plain', 'Content-Length': String(70 * 1024 * 1024) });
      res.write(':FULLY-SPECIFIED\n:DEGREES\n');
      req.socket.setTimeout(5000, () => req.socket.destroy());
      return;
    }
    try {
      const body = readFileSync(join(REPO_ROOT, 'tests/fixtures/cmu', ...rest));
      res.writeHead(200, { ...cors, 'Content-Type': 'text/plain', 'Content-Length': String(body.length) });
      res.end(body);
    } catch {
      res.writeHead(404, cors);
      res.end('not found');
    }
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () =>
      resolve({ origin: `http://127.0.0.1:${(server.address() as AddressInfo).port}`, server }),
    );
  });
}

describe('share links', () => {
  it('a link to hosted files restores time, view, camera preset, speed and loop range', async () => {
    const o = app.server.origin;
    const path = `?asf=${o}/clips/60/60.asf&amc=${o}/clips/60/60_01.amc#t=2.5&speed=0.5&view=markers&cam=side&loop=1-4`;
    const s = await openLink(path);
    const state = await readState(s.page);
    expect(state.figures).toEqual(['60_01.amc']);
    expect(state.paused).toBe(true);
    expect(state.t).toBe(2.5);
    expect(state.speed).toBe(0.5);
    expect(state.view).toBe('markers');
    expect(state.preset).toBe('side');
    expect(state.loop).toEqual([1, 4]);
    // The files came from the given URLs, not the default clip; the address is untouched until the
    // user changes something, and opening added no history entry.
    expect(s.requests.filter((u) => /\.(asf|amc)$/.test(new URL(u).pathname))).toEqual([
      `${o}/clips/60/60.asf`,
      `${o}/clips/60/60_01.amc`,
    ]);
    expect(await s.page.evaluate(() => location.href)).toBe(new URL(path, app.server.url).href);
    // Playing keeps inside the loop range: from 2.5 at 4x for 1 s would reach 6.5 without it.
    const during = await s.page.evaluate(async () => {
      const p = sinewPlayer();
      p.playbackRate = 4;
      p.play();
      const seen: number[] = [];
      const t0 = performance.now();
      while (performance.now() - t0 < 1200) {
        await new Promise((r) => requestAnimationFrame(r));
        seen.push(p.currentTime);
      }
      p.pause();
      return seen;
    });
    expect(Math.min(...during)).toBeGreaterThanOrEqual(1);
    expect(Math.max(...during)).toBeLessThan(4);
    expect(during.some((t, i) => i > 0 && t < during[i - 1])).toBe(true); // it wrapped
    s.expectClean();
  });

  it('an orbit camera in the link is restored as numbers, and stays there', async () => {
    const o = app.server.origin;
    const s = await openLink(
      `?asf=${o}/clips/61/61.asf&amc=${o}/clips/61/61_01.amc#t=7.125&view=sticks&cam=orbit:30,12.5,4.75,0.1,0.9,-0.25`,
    );
    const want = { azimuthDeg: 30, elevationDeg: 12.5, distance: 4.75, target: [0.1, 0.9, -0.25] };
    const check = (state: PlayerState, digits: number) => {
      expect(state.preset).toBeNull();
      expect(state.orbit!.azimuthDeg).toBeCloseTo(want.azimuthDeg, digits);
      expect(state.orbit!.elevationDeg).toBeCloseTo(want.elevationDeg, digits);
      expect(state.orbit!.distance).toBeCloseTo(want.distance, digits);
      state.orbit!.target.forEach((v, i) => expect(v).toBeCloseTo(want.target[i], digits));
    };
    const state = await readState(s.page);
    expect(state).toMatchObject({ figures: ['61_01.amc'], t: 7.125, paused: true, view: 'sticks', speed: 1 });
    check(state, 6);
    // After the camera's transition has run its course (the paused player stops drawing) the camera
    // really sits there: cameraOrbit then reads the camera itself, not where it is heading.
    await s.page.evaluate(() => untilSteady(() => sinewPlayer().framesRendered));
    check(await readState(s.page), 4);
    s.expectClean();
  });

  it('the address follows the view with replaceState (no history entries), and an edited fragment is applied', async () => {
    const s = await openLink('?clip=60_01&lang=en'); // a parameter that is not about clips stays
    const page = s.page;
    const entries = await page.evaluate(() => history.length);
    await page.evaluate(() => {
      const p = sinewPlayer();
      p.pause();
      p.seek(3.2);
      p.playbackRate = 2;
      p.viewMode = 'markers';
      p.setCameraPreset('top', { instant: true });
      p.loopRange = [1.5, 6];
    });
    await expect
      .poll(() => page.evaluate(() => location.hash))
      .toBe('#t=3.2&speed=2&view=markers&cam=top&loop=1.5-6&color=off');
    expect(await page.evaluate(() => [location.search, history.length])).toEqual(['?clip=60_01&lang=en', entries]);
    // Playing: the address holds no time (it would change every frame), still one history entry.
    await page.evaluate(() => sinewPlayer().play());
    await expect
      .poll(() => page.evaluate(() => location.hash))
      .toBe('#speed=2&view=markers&cam=top&loop=1.5-6&color=off');
    expect(await page.evaluate(() => history.length)).toBe(entries);
    // An arrow key turns the view: the preset gives way to the orbit's numbers.
    await page.evaluate(() => sinewPlayer().pause());
    await page.locator('body').click({ position: { x: 5, y: 5 } });
    await page.keyboard.press('ArrowLeft');
    await expect
      .poll(() => page.evaluate(() => location.hash))
      .toMatch(/&cam=orbit:-?[\d.]+,[\d.-]+,[\d.]+,[\d.-]+,[\d.-]+,[\d.-]+&loop=/);
    // The user edits the fragment: it is applied to the player.
    await page.evaluate(() => (location.hash = '#t=0.75&speed=0.25&view=sticks&cam=front'));
    // The view is set at once, the preset a frame later (after the new time is posed): wait for both.
    await expect
      .poll(async () => {
        const { view, preset } = await readState(page);
        return { view, preset };
      })
      .toEqual({ view: 'sticks', preset: 'front' });
    const state = await readState(page);
    expect(state).toMatchObject({ t: 0.75, paused: true, speed: 0.25, preset: 'front' });
    // Loading another sample rewrites the query too, so a reload shows what is on screen.
    await page.evaluate(() => {
      document.querySelector<HTMLButtonElement>('#samples-button')!.click();
      document.querySelector<HTMLButtonElement>('[data-sample="salsa-couple"]')!.click();
    });
    await expect.poll(() => page.evaluate(() => location.search)).toBe('?clip=60_01&clip=61_01&lang=en');
    s.expectClean();
  });

  it("the Share button's link round-trips: a new page shows the same time, view, camera and speed", async () => {
    const s = await openLink('?clip=02_01');
    await s.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: app.server.origin });
    await s.page.evaluate(() => {
      const p = sinewPlayer();
      p.pause();
      p.seek(1.234);
      p.playbackRate = 0.75;
      p.viewMode = 'muscles';
      p.muscleColor = 'velocity';
      p.plot = [
        { figure: 0, name: 'BIClong_r' },
        { figure: 0, name: 'TRIlong_r' },
      ];
      p.setCameraPreset('side', { instant: true });
      p.rotateView(3, -1); // turning leaves the preset: the camera travels as numbers
    });
    // The rotation's transition has run its course once the paused player stops drawing.
    await s.page.evaluate(() => untilSteady(() => sinewPlayer().framesRendered));
    const before = await readState(s.page);
    expect(before.preset).toBeNull();
    await s.page.click('#share-button');
    await expect.poll(() => s.page.textContent('#share-toast')).toBe('Link copied');
    const link = await s.page.evaluate(() => navigator.clipboard.readText());
    expect(link.startsWith(`${app.server.url}?clip=02_01#t=1.234&speed=0.75&view=muscles&cam=orbit:`)).toBe(true);
    expect(link.endsWith('&color=velocity&sel=BIClong_r,TRIlong_r')).toBe(true);

    const other = await openLink(link.slice(app.server.url.length));
    const after = await readState(other.page);
    expect(after).toMatchObject({
      figures: ['02_01.amc'],
      t: 1.234,
      paused: true,
      speed: 0.75,
      view: 'muscles',
      preset: null,
    });
    expect(await other.page.evaluate(() => [sinewPlayer().muscleColor, sinewPlayer().plot])).toEqual([
      'velocity',
      [
        { figure: 0, name: 'BIClong_r' },
        { figure: 0, name: 'TRIlong_r' },
      ],
    ]);
    // Orbit numbers travel with 3 decimals.
    expect(after.orbit!.azimuthDeg).toBeCloseTo(before.orbit!.azimuthDeg, 2);
    expect(after.orbit!.elevationDeg).toBeCloseTo(before.orbit!.elevationDeg, 2);
    expect(after.orbit!.distance).toBeCloseTo(before.orbit!.distance, 2);
    after.orbit!.target.forEach((v, i) => expect(v).toBeCloseTo(before.orbit!.target[i], 2));
    // Same picture: the joints project to the same pixels (within a pixel).
    const project = (page: Page) =>
      page.evaluate(() => {
        const p = sinewPlayer();
        p.capturePixels();
        return Array.from({ length: p.figures[0].boneCount }, (_, b) => p.projectJoint(0, b)!);
      });
    const a = await project(s.page);
    const largestGap = async () => {
      const b = await project(other.page);
      return Math.max(...a.map((j, i) => Math.max(Math.abs(j.x - b[i].x), Math.abs(j.y - b[i].y))));
    };
    // (Once the receiving camera's transition has run.)
    await expect.poll(largestGap, { timeout: 10_000, interval: 200 }).toBeLessThan(1);
    s.expectClean();
    other.expectClean();
  });

  it('without clipboard access the Share button shows the link in a selected read-only field', async () => {
    const s = await openLink('?clip=09_01#t=0.5', {
      initScript: `Object.defineProperty(Navigator.prototype, 'clipboard', { get() { return { writeText: () => Promise.reject(new DOMException('denied', 'NotAllowedError')) }; } });`,
    });
    await s.page.click('#share-button');
    await s.page.waitForSelector('#share-dialog[open]');
    // The field is focused and selected once the clipboard has refused the link (asynchronously).
    const field = await s.page
      .waitForFunction(() => {
        const f = document.querySelector<HTMLInputElement>('#share-link');
        if (!f || document.activeElement !== f) return null;
        return {
          value: f.value,
          readOnly: f.readOnly,
          focused: true,
          start: f.selectionStart,
          end: f.selectionEnd,
        };
      })
      .then((h) => h.jsonValue());
    if (!field) throw new Error('the link field was never focused');
    expect(field.value).toMatch(/\?clip=09_01#t=0\.5&speed=1&view=skeleton&cam=orbit:/);
    expect(field).toMatchObject({ readOnly: true, focused: true, start: 0, end: field.value.length });
    s.expectClean();
  });

  it('a self-contained link of a dropped clip opens with no network, and its poses match within the quantization bound', async () => {
    const asfText = fixtureText('cmu/60/60.asf');
    const amcText = fixtureText('cmu/60/60_01.amc');
    const s = await openLink('');
    await s.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: app.server.origin });
    await dropFiles(s.page, [
      { name: '60.asf', text: asfText },
      { name: '60_01.amc', text: amcText },
    ]);
    await s.page.waitForFunction(() => sinewPlayer().clipData(0)?.origin === null);
    await s.page.evaluate(() => {
      const p = sinewPlayer();
      p.pause();
      p.seek(5);
      p.viewMode = 'sticks';
      p.setCameraPreset('front', { instant: true });
    });
    await s.page.click('#share-button');
    await s.page.waitForSelector('#share-dialog[open] [data-part="self-contained"]:not([hidden])');
    // The default range is a window around the current time.
    expect(await s.page.inputValue('#share-from')).toBe('3.5');
    expect(await s.page.inputValue('#share-to')).toBe('6.5');
    await expect
      .poll(() => s.page.textContent('#share-fit'), { timeout: 20_000 })
      .toMatch(/up to \d+(\.\d+)? s from 3\.5 s fit/);

    // Too long: says so, and how long fits.
    await s.page.fill('#share-from', '4');
    await s.page.fill('#share-to', '12');
    await s.page.click('#share-make');
    await expect
      .poll(() => s.page.textContent('#share-range-status'), { timeout: 20_000 })
      .toMatch(/too long for a link/);
    const status = (await s.page.textContent('#share-range-status'))!;
    const fit = Number(/up to ([\d.]+) s from 4 s fit/.exec(status)![1]);
    expect(fit).toBeGreaterThan(3); // docs/share-links.md: about 3.8 s of 60_01 at full precision
    expect(fit).toBeLessThan(4.5);
    // Take the range that fits: the link is made and copied.
    await s.page.click('#share-use-fit');
    await expect.poll(() => s.page.textContent('#share-link-status'), { timeout: 20_000 }).toMatch(/^Link copied/);
    const link = await s.page.inputValue('#share-link');
    expect(await s.page.evaluate(() => navigator.clipboard.readText())).toBe(link);
    const fragment = link.slice(link.indexOf('#') + 1);
    expect(fragment.length).toBeLessThanOrEqual(32_000);
    expect(link.startsWith(`${app.server.url}#t=1&speed=1&view=sticks&cam=front&color=off&data=`)).toBe(true);

    // Open it with every request refused but the page's own document and scripts.
    const offline = await app.browser.newContext({ viewport: { width: 1024, height: 640 } });
    await installPageHelpers(offline);
    const allowed: string[] = [];
    const refused: string[] = [];
    await offline.route('**/*', (route) => {
      const url = new URL(route.request().url());
      const own =
        url.origin === app.server.origin &&
        (url.pathname === '/' || url.pathname === '/index.html' || /^\/assets\/[^/]+\.(js|css)$/.test(url.pathname));
      (own ? allowed : refused).push(url.pathname);
      return own ? route.continue() : route.abort('internetdisconnected');
    });
    try {
      const page = await offline.newPage();
      await page.goto(link, { waitUntil: 'load' });
      await ready(page);
      const state = await readState(page);
      expect(state).toMatchObject({ figures: ['60_01.amc'], t: 1, paused: true, view: 'sticks', preset: 'front' });
      expect(refused.filter((p) => /\.(asf|amc)$|\/clips\//.test(p))).toEqual([]);
      expect(allowed.some((p) => p.endsWith('.js'))).toBe(true);
      expect(await errorPanel(page)).toBe('');

      // Poses: packed time s is original time 4 + s. Compare every bone end at several times.
      // The packed clip is as long as the range that fit (the status rounds it to centiseconds).
      const packedDuration = await page.evaluate(() => sinewPlayer().duration);
      expect(packedDuration).toBeCloseTo(fit, 1);
      const times = [0, 0.25, 1, 1.5, 2.2, packedDuration];
      const original = await s.page.evaluate(
        (ts) => ts.map((t) => Array.from(sinewPlayer().jointPositions(0, 4 + t)!)),
        times,
      );
      const packed = await page.evaluate((ts) => ts.map((t) => Array.from(sinewPlayer().jointPositions(0, t)!)), times);
      const asf = parseAsf(asfText, '60.asf');
      const skeleton = buildSkeleton(asf);
      const metresPerUnit = 0.0254 / asf.units.length;
      // Full precision: 0.01 degree and 0.1 mm steps, so values are within half a step.
      const bound = endErrorBound(skeleton, ((0.005 * Math.PI) / 180) * 1.0001, (0.05e-3 / metresPerUnit) * 1.0001);
      let worst = 0;
      times.forEach((_, k) => {
        for (let b = 0; b < skeleton.boneCount; b++) {
          const d = Math.hypot(
            original[k][3 * b] - packed[k][3 * b],
            original[k][3 * b + 1] - packed[k][3 * b + 1],
            original[k][3 * b + 2] - packed[k][3 * b + 2],
          );
          worst = Math.max(worst, d);
          expect(d).toBeLessThanOrEqual(bound[b] * metresPerUnit + 2e-6); // + float32 rounding of metres
        }
      });
      expect(worst).toBeLessThan(1e-3); // measured about 0.3 mm (docs/share-links.md)
      // The check has teeth: one frame off in time breaks the bound somewhere.
      const shifted = await page.evaluate(
        (ts) => ts.map((t) => Array.from(sinewPlayer().jointPositions(0, t + 1 / 120)!)),
        times,
      );
      let beyond = -Infinity;
      times.slice(0, -1).forEach((_, k) => {
        for (let b = 0; b < skeleton.boneCount; b++) {
          const d = Math.hypot(
            original[k][3 * b] - shifted[k][3 * b],
            original[k][3 * b + 1] - shifted[k][3 * b + 1],
            original[k][3 * b + 2] - shifted[k][3 * b + 2],
          );
          beyond = Math.max(beyond, d - bound[b] * metresPerUnit);
        }
      });
      expect(beyond).toBeGreaterThan(0);
    } finally {
      await offline.close();
    }
    s.expectClean();
  });

  describe('failures show their message and the default clip still plays', () => {
    let other: { origin: string; server: Server };
    beforeAll(async () => {
      other = await startOtherOrigin();
    });
    afterAll(async () => {
      other.server.closeAllConnections();
      await new Promise((r) => other.server.close(r));
    });

    async function failing(path: string): Promise<{ s: PageSession; text: string; state: PlayerState }> {
      const s = await openLink(path);
      const text = await errorPanel(s.page);
      return { s, text, state: await readState(s.page) };
    }

    it('not found (404)', async () => {
      // (vite preview answers a missing path with the app's index.html and 200: that case is the
      // web-page message below, so the 404 comes from the other server.)
      const o = other.origin;
      const { text, state } = await failing(`?asf=${o}/cors/60/60.asf&amc=${o}/cors/60/nope_01.amc#t=1`);
      expect(text).toContain('Could not load nope_01.amc');
      expect(text).toContain(`The motion file (AMC) was not found at ${o}/cors/60/nope_01.amc (HTTP 404).`);
      expect(state.figures).toEqual(['60_01.amc']); // the default clip
      expect(state.t).toBe(1); // the fragment still applies
    });

    it('not an ASF / AMC (swapped files, a web page)', async () => {
      const o = app.server.origin;
      const swapped = await failing(`?asf=${o}/clips/60/60_01.amc&amc=${o}/clips/60/60_01.amc`);
      expect(swapped.text).toMatch(
        /is not an ASF file: it looks like an AMC motion file; the asf= link must point at the skeleton/,
      );
      expect(swapped.state.figures).toEqual(['60_01.amc']);
      const html = await failing(`?asf=${o}/clips/60/60.asf&amc=${o}/clips/60/missing.amc`);
      expect(html.text).toContain(
        `${o}/clips/60/missing.amc is not an AMC file: a web page (HTML) came back instead of the file`,
      );
    });

    it('refused by the host (no CORS header), while the same host with the header loads', async () => {
      const { s, text, state } = await failing(
        `?asf=${other.origin}/cors/60/60.asf&amc=${other.origin}/cors/60/60_01.amc&asf=${other.origin}/plain/61/61.asf&amc=${other.origin}/plain/61/61_01.amc`,
      );
      expect(text).toContain('Could not load 61.asf');
      expect(text).toContain(`its host (${other.origin}) did not allow this page to load it`);
      expect(text).toContain(
        `"Access-Control-Allow-Origin: *" (or "Access-Control-Allow-Origin: ${app.server.origin}")`,
      );
      // The pair whose host sends the header loaded (it is not the default clip).
      expect(state.figures).toEqual(['60_01.amc']);
      expect(await s.page.evaluate(() => sinewPlayer().clipData(0)!.origin)).toEqual({
        kind: 'url',
        asf: `${other.origin}/cors/60/60.asf`,
        amc: `${other.origin}/cors/60/60_01.amc`,
      });
      expect(s.requests.some((u) => u.endsWith('/clips/60/60_01.amc'))).toBe(false);
    });

    it('too large (by Content-Length, refused before downloading)', async () => {
      const { text, state } = await failing(`?asf=${other.origin}/cors/60/60.asf&amc=${other.origin}/cors/huge.amc`);
      expect(text).toContain(
        `The motion file (AMC) at ${other.origin}/cors/huge.amc is 70.0 MB; files up to 64.0 MB can be opened.`,
      );
      expect(state.figures).toEqual(['60_01.amc']);
    });

    it('a bad fragment value is reported and the rest applies; a damaged self-contained clip is refused', async () => {
      const { text, state } = await failing('?clip=02_05#speed=9&view=markers&data=AQAAAAAA');
      expect(text).toContain('This link has a problem');
      expect(text).toContain('speed: "9" is not a speed from 0.1 to 4');
      expect(text).toContain('The clip in this link cannot be opened');
      expect(state.figures).toEqual(['02_05.amc']);
      expect(state.view).toBe('markers');
    });
  });

  it('?clip=60_01&clip=61_01 loads two figures, with a progress indicator while fetching', async () => {
    const s = await app.open('about:blank');
    // Hold the second motion back until the indicator was seen with bytes received (no timer: a
    // busy machine cannot make the window too short).
    let release: () => void = () => {};
    const held = new Promise<void>((r) => (release = r));
    await s.page.route('**/clips/61/61_01.amc', async (route) => {
      await held;
      await route.continue();
    });
    await s.page.goto(`${app.server.url}?clip=60_01&clip=61_01`);
    // While 61_01.amc is held back, the others have arrived: bytes received are shown.
    await s.page.waitForFunction(() =>
      /… [1-9][\d.]* (KB|MB)/.test(document.querySelector('#share-progress:not([hidden])')?.textContent ?? ''),
    );
    const label = (await s.page.textContent('#share-progress'))!;
    expect(label).toMatch(/^Loading 60\.asf, 60_01\.amc, 61\.asf, 61_01\.amc… [1-9][\d.]* (KB|MB)$/);
    release();
    await ready(s.page);
    expect(await s.page.isHidden('#share-progress')).toBe(true);
    const state = await readState(s.page);
    expect(state.figures).toEqual(['60_01.amc', '61_01.amc']);
    expect(state.paused).toBe(false); // no t in the link: it plays
    s.expectClean();
  });
});
