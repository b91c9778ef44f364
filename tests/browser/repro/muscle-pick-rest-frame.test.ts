// widget-api.test.ts once clicked a muscle for 60 s and never heard `muscleselect`. It had looked for
// the muscle while the new muscle layer showed its first frame, the rest pose (which stands at the
// figure's origin, not where the posed bones are), and clicked after the paused pose's frame had
// landed, where that point was empty space. Here the muscle worker's second frame (the paused pose)
// is held back, as a loaded machine holds it: the layer must not show the rest frame meanwhile (no
// muscles away from the body, nothing to pick), and once the pose's frame lands a click on a muscle
// selects it.
import { describe, expect, it } from 'vitest';

import { useBrowserApp, waitForMuscles } from '../harness.ts';

const app = useBrowserApp();

const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>pick repro</title>
<style>body { margin: 0; } sinew-player { width: 520px; height: 420px; }</style>
<script type="module">import './sinew-player.js';</script></head>
<body><sinew-player id="p"></sinew-player></body></html>`;

/** Holds the second muscle frame that reaches the page (the paused pose) until __release(). */
const HOLD_SECOND_FRAME = `
  window.__held = [];
  let frames = 0;
  const add = MessagePort.prototype.addEventListener;
  MessagePort.prototype.addEventListener = function (type, listener, options) {
    if (type !== 'message') return add.call(this, type, listener, options);
    return add.call(this, type, (e) => {
      const d = e.data;
      if (d && d.type === 'frame' && d.rings instanceof Float32Array && ++frames === 2) {
        window.__held.push(() => listener.call(this, e));
        return;
      }
      listener.call(this, e);
    }, options);
  };
  window.__release = () => { for (const deliver of window.__held.splice(0)) deliver(); };
  window.__selected = [];
  document.addEventListener('muscleselect', (e) => window.__selected.push(e.detail.name), true);
`;

type Window_ = { __held: unknown[]; __release(): void; __selected: string[] };

describe('clicking a muscle while its layer shows the rest frame', () => {
  it('shows nothing until the pose lands, then a click selects the muscle', async () => {
    const s = await app.open('pick-repro.html', {
      pages: { 'pick-repro.html': PAGE },
      initScript: HOLD_SECOND_FRAME,
      viewport: { width: 800, height: 600 },
    });
    await s.page.waitForFunction(() => customElements.get('sinew-player') !== undefined);
    await s.page.evaluate(async () => {
      const p = sinewPlayer('p');
      await p.load({ asf: 'clips/02/02.asf', amc: 'clips/02/02_05.amc' });
      p.pause();
      p.seek(1);
      p.setCameraPreset('front', { instant: true });
      p.muscles = 'lower';
      p.view = 'muscles-only';
    });
    // The rest frame is on screen and the paused pose's frame has come back from the worker, held.
    await s.page.waitForFunction(
      () => (window as unknown as Window_).__held.length === 1 && sinewPlayer('p').muscleLayer(0)?.framesShown === 1,
      null,
      { timeout: 60_000 },
    );
    const findMuscle = () =>
      s.page.evaluate(() => {
        const p = sinewPlayer('p');
        p.capturePixels();
        const r = p.getBoundingClientRect();
        for (let y = r.top + 20; y < r.bottom - 60; y += 6) {
          for (let x = r.left + 20; x < r.right - 20; x += 6) {
            const hit = p.pickAt(x, y);
            if (hit?.kind === 'muscle') return { x, y, name: hit.name };
          }
        }
        return null;
      });
    const selected = () => s.page.evaluate(() => (window as unknown as Window_).__selected);
    // Held: the rest frame came back first and is neither drawn nor picked; the pose is in flight.
    const held = await s.page.evaluate(() => {
      const l = sinewPlayer('p').muscleLayer(0)!;
      return { rings: l.rings !== null, running: l.client.running };
    });
    expect(held).toEqual({ rings: false, running: true });
    expect(await findMuscle()).toBeNull();

    await s.page.evaluate(() => (window as unknown as Window_).__release());
    await waitForMuscles(s.page, 'p');
    const onPose = (await findMuscle())!;
    expect(onPose).not.toBeNull();
    await s.page.mouse.click(onPose.x, onPose.y);
    await expect.poll(selected).toEqual([onPose.name]);
    s.expectClean();
  });
});
