// The muscles in the app (built, served by vite preview, software WebGL): the worker is the path the
// page uses and the main thread takes over without Worker; the Muscles card switches the colour by
// state (pixels change, the legend follows), hovering a muscle shows its human name and length,
// clicking selects it into the plot, whose cursor follows scrubbing, and the side / region filters
// hide muscles (pixels and picking).

import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';

import type { PickDetail } from '../../src/embed/sinew-player.ts';
import { BELLY_FIRST, BELLY_LAST, MUSCLE_STRIDE, RING, RING_STRIDE } from '../../src/muscles/shape-layout.ts';
import { type OpenOptions, type PageSession, pauseAt, useBrowserApp, waitForPlayer } from './harness.ts';

const app = useBrowserApp();

/** The punch clip (02_05) from the samples menu, shown in `view`, paused at `seconds` with the muscles settled. */
async function openPunch(
  view: 'muscles' | 'muscles-only',
  seconds: number,
  options: OpenOptions = {},
): Promise<PageSession> {
  const s = await app.open('', options);
  await waitForPlayer(s.page);
  await s.page.click('#samples-button');
  await s.page.click('[data-sample="02_05"]');
  await s.page.waitForFunction(() => sinewPlayer().figures[0]?.amcFile === '02_05.amc', null, { timeout: 30_000 });
  await s.page.evaluate((v) => (sinewPlayer().viewMode = v), view);
  await s.page.waitForFunction(() => sinewPlayer().muscleLayer(0) !== null, null, {
    timeout: 60_000,
  });
  await showAt(s.page, seconds);
  return s;
}

/** Pause at `seconds`, then wait until the muscles on screen are that pose's (no frame in flight). */
async function showAt(page: Page, seconds: number): Promise<void> {
  await pauseAt(page, seconds);
  await page.waitForFunction(
    () => {
      const l = sinewPlayer().muscleLayer(0);
      return !!l && l.framesShown > 1 && !l.client.running;
    },
    null,
    { timeout: 30_000 },
  );
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

interface PixelCounts {
  /** Anatomical muscle red. */
  red: number;
  /** The state scales' ends: blue (shorter), orange (longer), green (concentric), purple (eccentric). */
  blue: number;
  orange: number;
  green: number;
  purple: number;
}

/** Classifies the live canvas' pixels (rendered now). */
async function countPixels(page: Page): Promise<PixelCounts> {
  return page.evaluate(() => {
    const shot = sinewPlayer().capturePixels()!;
    const d = shot.data;
    const c = { red: 0, blue: 0, orange: 0, green: 0, purple: 0 };
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i],
        g = d[i + 1],
        b = d[i + 2];
      // muscle red #a5312b has g/r and b/r near 0.3; the length scale's orange #ff7a2e near 0.48 and 0.18
      if (r > 70 && g < r * 0.42 && b < r * 0.45) c.red++;
      if (b > 110 && b > r + 40 && b > g + 10) c.blue++;
      if (r > 140 && g >= r * 0.42 && g < r * 0.75 && b < r * 0.4) c.orange++;
      if (g > 110 && g > r + 40 && g > b + 20) c.green++;
      if (r > 100 && b > 110 && g < r * 0.7 && g < b * 0.7) c.purple++;
    }
    return c;
  });
}

/**
 * A viewport point (CSS px) where the player picks muscle `name`: points of its belly rings (the ring
 * buffer on screen, src/muscles/shape-layout.ts: each ring's centre, then its rim along +-u and +-w at
 * 0.8 of the semi-axes) projected with the player's own camera, from the middle ring outwards, until
 * one is not hidden behind another muscle.
 */
async function musclePoint(page: Page, name: string): Promise<{ x: number; y: number }> {
  const mid = (BELLY_FIRST + BELLY_LAST) >> 1;
  const order = Array.from(
    { length: BELLY_LAST - BELLY_FIRST + 1 },
    (_, i) => mid + (i % 2 ? (i + 1) / 2 : -i / 2),
  ).filter((k) => k >= BELLY_FIRST && k <= BELLY_LAST);
  const layout = { name, order, stride: MUSCLE_STRIDE, ring: RING_STRIDE, R: RING };
  const at = await page.evaluate(({ name, order, stride, ring, R }) => {
    const p = sinewPlayer();
    const layer = p.muscleLayer(0)!;
    const e = layer.elementIndex(name);
    const rings = layer.rings!;
    const stage = (
      p as unknown as {
        stage: { project(v: { x: number; y: number; z: number }, o: { x: number; y: number }): boolean };
      }
    ).stage;
    const rect = p.getBoundingClientRect();
    const out = { x: 0, y: 0 };
    const c = (k: number, d: number) => rings[e * stride + k * ring + d];
    for (const k of order) {
      const o = e * stride + k * ring;
      // the ring's axes: u stored, w = t x u with t from the neighbouring rings' centres
      const t = [0, 1, 2].map((d) => c(k + 1, d) - c(k - 1, d));
      const u = [rings[o + R.ux], rings[o + R.uy], rings[o + R.uz]];
      const w = [t[1] * u[2] - t[2] * u[1], t[2] * u[0] - t[0] * u[2], t[0] * u[1] - t[1] * u[0]];
      const wl = Math.hypot(w[0], w[1], w[2]) || 1;
      const a = 0.8 * rings[o + R.a];
      const b = (0.8 * rings[o + R.b]) / wl;
      const offsets = [[0, 0, 0], u.map((x) => a * x), u.map((x) => -a * x), w.map((x) => b * x), w.map((x) => -b * x)];
      for (const d of offsets) {
        const v = { x: rings[o + R.cx] + d[0], y: rings[o + R.cy] + d[1], z: rings[o + R.cz] + d[2] };
        if (!stage.project(v, out)) continue;
        const x = rect.left + out.x;
        const y = rect.top + out.y;
        if (p.pickAt(x, y)?.name === name) return { x, y };
      }
    }
    return null;
  }, layout);
  if (!at) throw new Error(`musclePoint: ${name} is hidden everywhere in this view`);
  return at;
}

describe('muscles in the app', () => {
  it('rebuilds the muscles in the module worker, and draws them', async () => {
    const workers: string[] = [];
    const s = await app.open();
    s.page.on('worker', (w) => workers.push(w.url()));
    await waitForPlayer(s.page);
    await s.page.evaluate(() => (sinewPlayer().viewMode = 'muscles'));
    await s.page.waitForFunction(() => sinewPlayer().muscleLayer(0) !== null, null, {
      timeout: 60_000,
    });
    await showAt(s.page, 2);
    expect(await s.page.evaluate(() => sinewPlayer().muscleClientMode)).toBe('worker');
    expect(workers.some((u) => /muscle-worker/.test(u))).toBe(true);
    expect((await countPixels(s.page)).red).toBeGreaterThan(1500);
    s.expectClean();
  });

  it('without Worker (deleted before the app loads) the main thread draws the muscles', async () => {
    const s = await openPunch('muscles', 2, { initScript: 'delete window.Worker;' });
    expect(await s.page.evaluate(() => typeof Worker)).toBe('undefined');
    expect(await s.page.evaluate(() => sinewPlayer().muscleClientMode)).toBe('main');
    expect((await countPixels(s.page)).red).toBeGreaterThan(3000);
    // ...and they follow the motion there too: another pose, other pixels.
    await showAt(s.page, 1743 / 120); // the right elbow at its straightest
    const before = await s.page.evaluate(() => sinewPlayer().muscleState('BIClong_r')!.length);
    await showAt(s.page, 262 / 120); // ... and most flexed
    const after = await s.page.evaluate(() => sinewPlayer().muscleState('BIClong_r')!.length);
    expect(after).toBeLessThan(before - 0.02);
    s.expectNoForeignRequests();
  });

  it('colours by length and by shortening velocity from the Muscles card, with a legend', async () => {
    const s = await openPunch('muscles-only', 2.0);
    const off = await countPixels(s.page);
    expect(off.red).toBeGreaterThan(3000);
    await s.page.click('#muscle-panel [data-color="length"]');
    expect(await s.page.getAttribute('sinew-player', 'color')).toBe('length');
    await expect.poll(() => s.page.textContent('#muscle-panel .muscle-legend')).toContain('shorter than rest');
    const length = await countPixels(s.page);
    // No muscle keeps the anatomical red; some are clearly shorter (blue) or longer (orange) than at rest.
    expect(length.red).toBeLessThan(off.red * 0.1);
    expect(length.blue + length.orange).toBeGreaterThan(500);

    // Velocity needs the whole clip's lengths (centred differences): wait for the track.
    await s.page.click('#muscle-panel [data-color="velocity"]');
    await s.page.waitForFunction(() => sinewPlayer().muscleTrack(0)?.complete === true, null, { timeout: 60_000 });
    // 1.25 s: mid-punch, two dozen muscles shortening or lengthening by more than 0.6 rest lengths a second.
    await showAt(s.page, 1.25);
    await expect.poll(() => s.page.textContent('#muscle-panel .muscle-legend')).toContain('concentric (shortening)');
    const velocity = await countPixels(s.page);
    expect(velocity.red).toBeLessThan(off.red * 0.1);
    expect(velocity.green + velocity.purple).toBeGreaterThan(300);
    expect(velocity.green).toBeGreaterThan(50);
    expect(velocity.purple).toBeGreaterThan(50);

    await s.page.click('#muscle-panel [data-color="off"]');
    await showAt(s.page, 2.0);
    const back = await countPixels(s.page);
    expect(Math.abs(back.red - off.red)).toBeLessThan(off.red * 0.02);
    s.expectClean();
  });

  it('hovering a muscle shows its human name and current length; a click selects it into the plot', async () => {
    const s = await openPunch('muscles-only', 2.0);
    const name = 'vaslat_r';
    const at = await musclePoint(s.page, name);
    const picked = await s.page.evaluate(({ x, y }) => sinewPlayer().pickAt(x, y), at);
    expect(picked?.kind).toBe('muscle');
    expect(picked?.name).toBe(name);
    await s.page.mouse.move(at.x - 3, at.y);
    await s.page.mouse.move(at.x, at.y);
    const tooltip = () =>
      s.page.evaluate(() => {
        const tip = sinewPlayer().shadowRoot!.querySelector<HTMLElement>('.pick-tooltip');
        return tip && !tip.hidden ? tip.textContent : null;
      });
    await expect.poll(tooltip, { timeout: 10_000 }).toMatch(/^Vastus lateralis \(right\) · \d+\.\d cm$/);
    const cm = Number(/(\d+\.\d) cm/.exec((await tooltip())!)![1]);
    const state = await s.page.evaluate((n) => sinewPlayer().muscleState(n)!, name);
    expect(cm).toBeCloseTo(state.length * 100, 1);

    // A press and release more than CLICK_MS apart is a hold, not a click: on a loaded machine the
    // release can reach the page that late, so click until the selection is heard (read in the page,
    // so no click follows one that was heard).
    await s.page.evaluate(() => {
      const w = window as unknown as { __selected?: PickDetail };
      sinewPlayer().addEventListener('muscleselect', (e) => (w.__selected = e.detail), { once: true });
    });
    const heard = () => s.page.evaluate(() => (window as unknown as { __selected?: PickDetail }).__selected ?? null);
    await expect
      .poll(
        async () => {
          if (!(await heard())) await s.page.mouse.click(at.x, at.y);
          return heard();
        },
        { timeout: 60_000, interval: 500 },
      )
      .toMatchObject({ name, title: 'Vastus lateralis (right)' });
    expect(await s.page.getAttribute('sinew-player', 'plot')).toBe(name);
    await expect.poll(() => s.page.textContent('#muscle-panel .plot-legend')).toContain('Vastus lateralis (right)');
    // Selected muscles glow (texel alpha).
    expect(
      await s.page.evaluate((n) => {
        const l = sinewPlayer().muscleLayer(0)!;
        return l.elementGlow(l.elementIndex(n));
      }, name),
    ).toBeGreaterThan(0.5);
    s.expectClean();
  });

  it('the plot draws the selected lengths over the clip with a cursor that follows scrubbing (biceps vs triceps)', async () => {
    const s = await openPunch('muscles', 0.5);
    await s.page.evaluate(
      () =>
        (sinewPlayer().plot = [
          { figure: 0, name: 'BIClong_r' },
          { figure: 0, name: 'TRIlat_r' },
        ]),
    );
    await s.page.waitForFunction(() => sinewPlayer().muscleTrack(0)?.complete === true, null, { timeout: 60_000 });
    await expect
      .poll(() => s.page.textContent('#muscle-panel .plot-legend'))
      .toContain('Triceps brachii, lateral head (right)');

    /** Plot canvas: columns holding the first curve's colour, the cursor's column, the legend's numbers. */
    const readPlot = () =>
      s.page.evaluate(() => {
        const canvas = document.querySelector<HTMLCanvasElement>('#muscle-panel .plot-canvas')!;
        const g = canvas.getContext('2d')!;
        const { data, width, height } = g.getImageData(0, 0, canvas.width, canvas.height);
        let curveColumns = 0;
        let cursor = -1;
        let cursorRun = 0;
        for (let x = 0; x < width; x++) {
          let curve = false;
          let white = 0;
          for (let y = 0; y < height; y++) {
            const i = (y * width + x) * 4;
            const r = data[i],
              gg = data[i + 1],
              b = data[i + 2];
            // #5ab4e9, the first curve's colour
            if (Math.abs(r - 0x5a) < 30 && Math.abs(gg - 0xb4) < 30 && Math.abs(b - 0xe9) < 30) curve = true;
            if (r > 150 && gg > 150 && b > 150) white++; // the cursor (the plot paints its own dark background)
          }
          if (curve) curveColumns++;
          if (white > cursorRun) {
            cursorRun = white;
            cursor = x;
          }
        }
        const values = [...document.querySelectorAll('#muscle-panel .plot-value')].map((v) => v.textContent);
        return { width, curveColumns, cursor: cursor / width, values };
      });

    const redraw = () =>
      s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    await showAt(s.page, 0.5);
    await redraw();
    const early = await readPlot();
    // The curve spans the clip: most of the plot's columns.
    expect(early.curveColumns).toBeGreaterThan(early.width * 0.6);
    const duration = await s.page.evaluate(() => sinewPlayer().duration);
    // Scrub with the player's scrubber (the transport bar's range input) to the flexion frame.
    await s.page.evaluate(() => {
      const scrub = sinewPlayer().shadowRoot!.querySelector<HTMLInputElement>('.scrub')!;
      scrub.value = String(262 / 120);
      scrub.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await redraw();
    const late = await readPlot();
    // The cursor moved right by the time scrubbed over the clip's duration (plot area ~ the canvas).
    expect(late.cursor - early.cursor).toBeGreaterThan(((262 / 120 - 0.5) / duration) * 0.8);
    expect(late.values).not.toEqual(early.values);

    // Biceps vs triceps during the punch: flexed (2.18 s) vs extended (frame 1743, 14.5 s).
    const at = (t: number) =>
      s.page.evaluate((t) => {
        const p = sinewPlayer();
        const track = p.muscleTrack(0)!;
        const layer = p.muscleLayer(0)!;
        return {
          biceps: track.lengthAt(layer.elementIndex('BIClong_r'), t),
          triceps: track.lengthAt(layer.elementIndex('TRIlat_r'), t),
        };
      }, t);
    const flexed = await at(262 / 120);
    const extended = await at(1743 / 120);
    expect(flexed.biceps).toBeLessThan(extended.biceps - 0.02);
    expect(flexed.triceps).toBeGreaterThan(extended.triceps + 0.005);
    // The legend shows the track's values at the cursor (cm, one decimal).
    expect(late.values[0]).toBe(`${(flexed.biceps * 100).toFixed(1)} cm`);
    s.expectClean();
  });

  it('the left/right and arms/torso/legs filters hide muscles (pixels and picking)', async () => {
    const s = await openPunch('muscles-only', 2.0);
    const all = (await countPixels(s.page)).red;
    const at = await musclePoint(s.page, 'vaslat_r');
    expect((await s.page.evaluate(({ x, y }) => sinewPlayer().pickAt(x, y), at))?.name).toBe('vaslat_r');

    await s.page.click('#muscle-panel [data-filter="right"]');
    expect(await s.page.getAttribute('sinew-player', 'muscles')).toBe('left');
    await showAt(s.page, 2.0);
    const left = (await countPixels(s.page)).red;
    expect(left).toBeLessThan(all * 0.7);
    expect(left).toBeGreaterThan(all * 0.3);
    expect((await s.page.evaluate(({ x, y }) => sinewPlayer().pickAt(x, y), at))?.name).not.toBe('vaslat_r');

    await s.page.click('#muscle-panel [data-filter="lower"]');
    await s.page.click('#muscle-panel [data-filter="trunk"]');
    expect(await s.page.getAttribute('sinew-player', 'muscles')).toBe('left,upper');
    await showAt(s.page, 2.0);
    const leftUpper = (await countPixels(s.page)).red;
    expect(leftUpper).toBeLessThan(left * 0.7);
    expect(leftUpper).toBeGreaterThan(200);

    await s.page.click('#muscle-panel [data-filter="left"]');
    await showAt(s.page, 2.0);
    expect((await countPixels(s.page)).red).toBeLessThan(50);

    // The attribute drives the card too: a page script showing only the biceps of both arms.
    await s.page.evaluate(() => (sinewPlayer().muscles = 'biceps_brachii'));
    await showAt(s.page, 2.0);
    const biceps = (await countPixels(s.page)).red;
    expect(biceps).toBeGreaterThan(50);
    expect(biceps).toBeLessThan(all * 0.15);
    expect(await s.page.isChecked('#muscle-panel [data-filter="left"]')).toBe(true);
    s.expectClean();
  });
});
