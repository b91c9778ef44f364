// docs/player-api.json against the live element (the Node side is tests/unit/player-api.test.ts):
// every documented event is fired by some action on a real player, and every attribute with a
// property reflects both ways.

import { readFileSync } from 'node:fs';
import { join } from 'node:path';

import { describe, expect, it } from 'vitest';

import type { PlayerApi } from '../../scripts/render-api-docs.ts';
import { REPO_ROOT, useBrowserApp, waitForMuscles } from './harness.ts';

const api = JSON.parse(readFileSync(join(REPO_ROOT, 'docs/player-api.json'), 'utf8')) as PlayerApi;
const app = useBrowserApp();

const EVENTS = api.events.map((e) => e.name);

/** A skeleton without CMU bone names: the 'skeleton' view draws it as sticks and says so (notice). */
const STICK_ASF = `:version 1.10
:name stick-figure
:units
  mass 1.0
  length 1.0
  angle deg
:documentation
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name stick
     direction 0 1 0
     length 20
     axis 0 0 0 XYZ
     dof rx ry rz
     limits (-180 180) (-180 180) (-180 180)
  end
:hierarchy
  begin
    root stick
  end
`;
const STICK_AMC = `:FULLY-SPECIFIED
:DEGREES
1
root 0 20 0 0 0 0
stick 0 0 0
2
root 0 20 0 0 0 0
stick 10 0 0
`;

function page(): string {
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>api test</title>
<style>body { margin: 0; } sinew-player { width: 520px; height: 420px; }</style>
<script type="module">import * as sinew from './sinew-player.js'; window.__sinew = sinew;</script></head>
<body><sinew-player id="p"></sinew-player></body></html>`;
}

const RECORD_EVENTS = `
  window.__fired = {};
  for (const type of ${JSON.stringify(EVENTS)}) {
    document.addEventListener(type, (e) => {
      if (e.target && e.target.localName === 'sinew-player') window.__fired[type] = (window.__fired[type] ?? 0) + 1;
    }, true);
  }
`;

describe('<sinew-player> fires every event of docs/player-api.json', () => {
  it('has an action for each documented event', async () => {
    const s = await app.open('api-test.html', {
      pages: { 'api-test.html': page() },
      initScript: RECORD_EVENTS,
      viewport: { width: 800, height: 600 },
    });
    const fired = () => s.page.evaluate(() => (window as unknown as { __fired: Record<string, number> }).__fired);
    await s.page.waitForFunction(() => customElements.get('sinew-player') !== undefined);

    // Loading (load, progress, error, notice), playback, view, camera, range.
    await s.page.evaluate(
      async ({ asf, amc }) => {
        const p = sinewPlayer('p');
        await p.load({ asf: 'clips/02/02.asf', amc: 'clips/02/02_05.amc' });
        await p.load({ asf: 'clips/02/02.asf', amc: 'clips/02/02.asf' }).catch(() => {});
        p.addEventListener('error', (e) => e.preventDefault(), { once: true });
        // The bone layer decides, asynchronously, that it cannot fit the stick figure: a notice.
        const noticed = untilEvent(p, 'notice');
        await p.load({ asf: { name: 'stick.asf', text: asf }, amc: { name: 'stick.amc', text: amc } }, { add: true });
        await noticed;
        p.removeFigure(1);
        p.speed = 2;
        p.loop = true;
        p.loop = false;
        p.loopRange = [0.2, 0.5];
        p.view = 'markers';
        p.setCameraPreset('top', { instant: true });
        p.seek(0.3);
        // Plays to 0.5 and ends there (no loop); frames may be slow in software WebGL.
        const ended = untilEvent(p, 'ended');
        p.play();
        await ended;
        p.pause();
        p.view = 'skeleton';
        p.loopRange = null;
      },
      { asf: STICK_ASF, amc: STICK_AMC },
    );
    // Another module registers a view mode: the players hear of it.
    await s.page.evaluate(() => {
      const mod = (
        window as unknown as {
          __sinew: { registerViewMode: (m: { id: string; label: string; layers: string[] }) => void };
        }
      ).__sinew;
      mod.registerViewMode({ id: 'test-markers', label: 'Test', layers: ['markers'] });
    });

    // Body shape: a new skin shape (bodyshapechange).
    await s.page.evaluate(() => {
      const p = sinewPlayer('p');
      p.bodyShape = { gender: 1, muscle: 0.7, weight: 0.4 };
    });

    // Picking: hover and click the figure's bones where a joint projects.
    await s.page.evaluate(() => {
      const p = sinewPlayer('p');
      p.pause();
      p.seek(1);
      p.setCameraPreset('front', { instant: true });
      p.capturePixels();
    });
    await s.page.waitForFunction(
      () => {
        const p = sinewPlayer('p');
        const r = p.getBoundingClientRect();
        const j = p.projectJoint(0, 2); // a thigh
        return j !== null && p.pickAt(r.left + j.x, r.top + j.y)?.kind === 'bone';
      },
      null,
      { timeout: 20_000 },
    );
    const thigh = await s.page.evaluate(() => {
      const p = sinewPlayer('p');
      const r = p.getBoundingClientRect();
      const j = p.projectJoint(0, 2)!;
      return { x: r.left + j.x, y: r.top + j.y };
    });
    await s.page.mouse.move(thigh.x - 40, thigh.y);
    await s.page.mouse.move(thigh.x, thigh.y, { steps: 4 });
    await s.page.mouse.down();
    await s.page.mouse.up();

    // Muscles: colour, filter, plot, the layer, the whole-clip track, and a click on a muscle.
    await s.page.evaluate(() => {
      const p = sinewPlayer('p');
      p.view = 'muscles-only';
      p.muscleColor = 'length';
      p.muscles = 'lower';
      p.plot = [{ figure: 0, name: 'recfem_r' }];
      p.muscleTrack(0);
    });
    // Look for a muscle once the paused pose's frame is on screen: the worker may answer seconds late
    // on a loaded machine, and a point found on any earlier frame (once, the rest pose's: see
    // repro/muscle-pick-rest-frame.test.ts) may be empty space on it, so every click there misses.
    await waitForMuscles(s.page, 'p');
    const muscle = await s.page.waitForFunction(
      () => {
        const p = sinewPlayer('p');
        p.capturePixels();
        const r = p.getBoundingClientRect();
        for (let y = r.top + 20; y < r.bottom - 60; y += 6) {
          for (let x = r.left + 20; x < r.right - 20; x += 6) {
            if (p.pickAt(x, y)?.kind === 'muscle') return { x, y };
          }
        }
        return null;
      },
      null,
      { timeout: 30_000, polling: 500 },
    );
    const at = (await muscle.jsonValue())!;
    await s.page.mouse.move(at.x, at.y);
    // A press and release more than CLICK_MS apart is a hold, not a click: on a loaded machine the
    // release can reach the page that late, so click until the selection is heard.
    await expect
      .poll(
        async () => {
          await s.page.mouse.click(at.x, at.y);
          return (await fired()).muscleselect ?? 0;
        },
        { timeout: 60_000, interval: 500 },
      )
      .toBeGreaterThan(0);
    await s.page.waitForFunction(
      () => (window as unknown as { __fired: Record<string, number> }).__fired.muscletrack > 0,
      null,
      { timeout: 60_000 },
    );

    const got = await fired();
    const missing = EVENTS.filter((e) => !got[e]);
    expect(missing).toEqual([]);
    s.expectClean();
  });

  it('reflects every attribute that has a property, both ways', async () => {
    const s = await app.open('api-test.html', { pages: { 'api-test.html': page() } });
    await s.page.waitForFunction(() => customElements.get('sinew-player') !== undefined);
    // A value each attribute accepts, and what its property then reads.
    const samples: Record<string, [string, unknown]> = {
      asf: ['clips/02/02.asf', 'clips/02/02.asf'],
      amc: ['clips/02/02_01.amc', 'clips/02/02_01.amc'],
      view: ['markers', 'markers'],
      autoplay: ['', true],
      loop: ['', true],
      speed: ['0.5', 0.5],
      start: ['0.25', 0.25],
      end: ['1.5', 1.5],
      time: ['0.75', 0.75],
      controls: ['', true],
      camera: ['side', 'side'],
      muscles: ['upper,left', 'upper,left'],
      color: ['velocity', 'velocity'],
      plot: [
        'BIClong_r,1:TRIlong_l',
        [
          { figure: 0, name: 'BIClong_r' },
          { figure: 1, name: 'TRIlong_l' },
        ],
      ],
      poster: ['poster.png', 'poster.png'],
      loading: ['lazy', 'lazy'],
      alt: ['A walk', 'A walk'],
      spread: ['', true],
    };
    const reflected = api.attributes.filter((a) => a.property && !a.readonly);
    expect(reflected.map((a) => a.name).sort()).toEqual(Object.keys(samples).sort());
    for (const a of reflected) {
      const [text, value] = samples[a.name];
      const result = await s.page.evaluate(
        ({ name, property, text }) => {
          const fresh = document.createElement('sinew-player') as unknown as Record<string, unknown> & HTMLElement;
          fresh.setAttribute(name, text);
          const fromAttribute = fresh[property];
          const other = document.createElement('sinew-player') as unknown as Record<string, unknown> & HTMLElement;
          other[property] = fromAttribute;
          return { fromAttribute, attributeFromProperty: other.getAttribute(name) };
        },
        { name: a.name, property: a.property!, text },
      );
      expect(result.fromAttribute, `${a.name} -> ${a.property}`).toEqual(value);
      // Booleans write '' (present); others write text that reads back the same.
      expect(result.attributeFromProperty, `${a.property} -> ${a.name}`).toBe(text);
    }
    s.expectClean();
  });
});
