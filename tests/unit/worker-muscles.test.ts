// The muscle client on both paths: the main-thread fallback (what Node gives: no Worker), and the
// worker protocol driven through a real MessageChannel (transfers detach buffers exactly as a Worker
// does) running the worker's own handler. Results must be identical to a direct evaluation.
import { afterEach, describe, expect, it } from 'vitest';

import { computePose, createPose } from '../../src/kinematics/index.ts';
import { createMuscleEvaluator, createMuscleFrame, type MuscleFrame } from '../../src/muscles/evaluate.ts';
import { MuscleClient } from '../../src/workers/muscle-client.ts';
import { createMuscleWorkerHandler, type MuscleReply, type MuscleRequest } from '../../src/workers/muscle-protocol.ts';
import { type ChannelWorker, channelWorker } from './channel-worker.ts';
import { loadMotion, muscleSubject } from './muscle-subject.ts';

// Five frames of the punch clip (02_05) on subject 02: the body pose's matrices are the input.
const subject = muscleSubject('02', '02.asf');
const { system } = subject;
const motion = loadMotion('02', '02.asf', '02_05.amc');
const fkPose = createPose(subject.skeleton, 'meters');
const poses = [0, 96, 400, 900, 1500].map((f) => {
  computePose(subject.skeleton, motion, f, fkPose);
  return subject.place(fkPose, new Float32Array(system.inputLength));
});

function direct(world: Float32Array, measureVolume = false): MuscleFrame {
  return createMuscleEvaluator(system).evaluate(world, createMuscleFrame(system), { measureVolume });
}

type FakeWorker = ChannelWorker<MuscleRequest, MuscleReply>;

const open: FakeWorker[] = [];
afterEach(() => {
  for (const w of open.splice(0)) w.terminate();
});

/** A Worker stand-in running the muscle worker's own handler (channel-worker.ts), closed after the test. */
function muscleWorker(): FakeWorker {
  const w = channelWorker<MuscleRequest, MuscleReply>(createMuscleWorkerHandler);
  open.push(w);
  return w;
}

function expectSame(a: MuscleFrame, b: MuscleFrame): void {
  // bit-identical: same code on the same float inputs
  expect(Buffer.from(a.rings.buffer).equals(Buffer.from(b.rings.buffer))).toBe(true);
  expect(Buffer.from(a.metrics.buffer).equals(Buffer.from(b.metrics.buffer))).toBe(true);
}

describe('muscle client, main-thread path', () => {
  it('falls back to the main thread where Worker does not exist (Node) and matches a direct evaluation', async () => {
    expect(typeof (globalThis as { Worker?: unknown }).Worker).toBe('undefined');
    const client = new MuscleClient(system);
    expect(client.mode).toBe('main');
    for (const world of poses) {
      const frame = await client.generateAsync(world);
      expectSame(frame, direct(world));
      expect(client.running).toBe(false);
    }
    expect(client.workerEvaluateMs).toBeNaN();
    client.dispose();
  });

  it('ping-pongs two frame sets without allocating new ones', () => {
    const client = new MuscleClient(system, { worker: false });
    const seen = new Set<Float32Array>();
    client.onframe = (frame) => seen.add(frame.rings);
    for (let i = 0; i < 6; i++) expect(client.generate(poses[i % poses.length])).toBe(true);
    expect(seen.size).toBe(2);
    client.dispose();
  });
});

describe('muscle client, worker path (MessageChannel running the worker handler)', () => {
  it('gives results identical to the main thread, with buffers transferred out and re-attached', async () => {
    const worker = muscleWorker();
    const client = new MuscleClient(system, { worker: () => worker, measureVolume: true });
    expect(client.mode).toBe('worker');
    const buffers = new Set<ArrayBufferLike>();
    expect(client.workerEvaluateMs).toBeNaN();
    for (const world of poses) {
      const t0 = performance.now();
      const done = client.generateAsync(world);
      expect(client.running).toBe(true);
      const frame = await done;
      const roundTrip = performance.now() - t0;
      expect(client.running).toBe(false);
      expectSame(frame, direct(world, true));
      buffers.add(frame.rings.buffer);
      // The worker's own time for the evaluation: positive, and within the frame's way there and back.
      expect(client.workerEvaluateMs).toBeGreaterThan(0);
      expect(client.workerEvaluateMs).toBeLessThanOrEqual(roundTrip);
    }
    // every reply brings the buffers back (a transfer makes new ArrayBuffer objects), never more sets
    expect(buffers.size).toBe(poses.length);
    expect(client.mode).toBe('worker');
    client.dispose();
  });

  it('never blocks: while a frame is in flight, newer requests queue and only the newest is computed', async () => {
    const worker = muscleWorker();
    const client = new MuscleClient(system, { worker: () => worker });
    const ids: number[] = [];
    client.onframe = (_f, id) => ids.push(id);
    expect(client.generate(poses[0])).toBe(true);
    expect(client.latest).toBeNull(); // nothing finished yet: the renderer shows nothing new
    expect(client.generate(poses[1])).toBe(false);
    expect(client.generate(poses[2])).toBe(false);
    const last = await client.generateAsync(poses[3]);
    expectSame(last, direct(poses[3]));
    expect(ids).toEqual([1, 2]);
    expect(worker.posted).toBe(3); // init + first + newest
    client.dispose();
  });

  it('replaces a worker that dies mid-frame, redoing that frame on the new one; a second death falls back', async () => {
    const started: FakeWorker[] = [];
    const reasons: string[] = [];
    const client = new MuscleClient(system, {
      worker: () => {
        const w = muscleWorker();
        started.push(w);
        return w;
      },
      onFallback: (r) => reasons.push(r),
    });
    await client.generateAsync(poses[0]);
    let done = client.generateAsync(poses[1]);
    started[0].crash();
    expectSame(await done, direct(poses[1]));
    expect(started).toHaveLength(2); // replaced once: the new worker got init + the redone frame
    expect(client.mode).toBe('worker');
    expect(started[1].posted).toBe(2);
    expect(reasons).toEqual([]);
    done = client.generateAsync(poses[2]);
    started[1].crash();
    expectSame(await done, direct(poses[2]));
    expect(client.mode).toBe('main');
    expect(started).toHaveLength(2);
    expect(reasons).toEqual(['worker error: unknown']);
    expectSame(await client.generateAsync(poses[3]), direct(poses[3]));
    client.dispose();
  });

  it('continues on the main thread when the worker dies mid-frame and no restart is allowed', async () => {
    const worker = muscleWorker();
    const reasons: string[] = [];
    const client = new MuscleClient(system, { worker: () => worker, restarts: 0, onFallback: (r) => reasons.push(r) });
    await client.generateAsync(poses[0]);
    const done = client.generateAsync(poses[1]);
    worker.crash();
    const frame = await done;
    expect(client.mode).toBe('main');
    expect(reasons[0]).toMatch(/worker error/);
    expectSame(frame, direct(poses[1]));
    expectSame(await client.generateAsync(poses[2]), direct(poses[2]));
    client.dispose();
  });

  it('treats a worker that stops answering as dead', async () => {
    const worker = muscleWorker();
    const reasons: string[] = [];
    const client = new MuscleClient(system, {
      worker: () => worker,
      deadAfterMs: 30,
      restarts: 0,
      onFallback: (r) => reasons.push(r),
    });
    await client.generateAsync(poses[0]);
    worker.hang();
    const frame = await client.generateAsync(poses[2]);
    expect(client.mode).toBe('main');
    expect(reasons).toEqual(['worker did not answer within 30 ms']);
    expectSame(frame, direct(poses[2]));
    client.dispose();
  });

  it('falls back when the worker cannot start or reports an error', async () => {
    const reasons: string[] = [];
    const broken = new MuscleClient(system, {
      worker: () => {
        throw new Error('blocked by CSP');
      },
      onFallback: (r) => reasons.push(r),
    });
    expect(broken.mode).toBe('main');
    expect(reasons).toEqual(['worker could not start: blocked by CSP']);
    expectSame(await broken.generateAsync(poses[1]), direct(poses[1]));
    broken.dispose();

    // a worker whose handler never got the init answers with an error reply
    const { port1, port2 } = new MessageChannel();
    const handle = createMuscleWorkerHandler((m, t) => port2.postMessage(m, t));
    port2.onmessage = (ev: MessageEvent<MuscleRequest>) => {
      if (ev.data.type !== 'init') handle(ev.data);
    };
    const target = new EventTarget();
    port1.onmessage = (ev: MessageEvent<MuscleReply>) =>
      target.dispatchEvent(new MessageEvent('message', { data: ev.data }));
    const client = new MuscleClient(system, {
      worker: () => ({
        postMessage: (m: MuscleRequest, t: Transferable[]) => port1.postMessage(m, t),
        addEventListener: (type: string, fn: (e: never) => void) => target.addEventListener(type, fn as EventListener),
        terminate: () => {
          port1.close();
          port2.close();
        },
      }),
      onFallback: (r) => reasons.push(r),
    });
    expectSame(await client.generateAsync(poses[4]), direct(poses[4]));
    expect(client.mode).toBe('main');
    expect(reasons[1]).toMatch(/worker failed: muscle worker: frame before init/);
    client.dispose();
  });
});
