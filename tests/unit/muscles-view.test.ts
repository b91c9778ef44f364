// The player-side muscle pieces that need no GPU: human names, the `muscles` selection text, the
// whole-clip length track (main thread and through the batch worker's handler on a MessageChannel:
// the same numbers as the live evaluator), its velocities, and the layer uploading only what a
// filter leaves shown.
import { beforeAll, describe, expect, it } from 'vitest';

import type { AmcData } from '../../src/formats/types.ts';
import { computePose, createPose } from '../../src/kinematics/index.ts';
import { createMuscleEvaluator, createMuscleFrame } from '../../src/muscles/evaluate.ts';
import { METRIC, METRIC_STRIDE } from '../../src/muscles/shape-layout.ts';
import { formatMuscleSelection, parseMuscleSelection } from '../../src/render/muscle-filter.ts';
import { muscleLabel } from '../../src/render/muscle-names.ts';
import { computeMuscleTrack } from '../../src/render/muscle-series.ts';
import type { MuscleLengthsWorkerLike } from '../../src/workers/muscle-lengths.ts';
import {
  createMuscleLengthsHandler,
  type MuscleLengthsReply,
  type MuscleLengthsRequest,
} from '../../src/workers/muscle-lengths-protocol.ts';
import { channelWorker } from './channel-worker.ts';
import { loadMotion, type MuscleSubject, muscleSubject } from './muscle-subject.ts';

let motion: AmcData;
let subject: MuscleSubject;

beforeAll(() => {
  subject = muscleSubject('02', '02.asf');
  const full = loadMotion('02', '02.asf', '02_05.amc');
  // The first 240 frames (2 s: the first punches) keep the test quick.
  const frames = 240;
  motion = { ...full, frameCount: frames, data: full.data.subarray(0, frames * full.channelCount) };
});

/** The batch worker's handler behind a MessageChannel (channel-worker.ts); it hangs after `answers` replies. */
function lengthsWorker(answers = Infinity): MuscleLengthsWorkerLike & { posted: number } {
  let answered = 0;
  return channelWorker<MuscleLengthsRequest, MuscleLengthsReply>((post) =>
    createMuscleLengthsHandler((m, t) => answered++ < answers && post(m, t)),
  );
}

describe('muscle names', () => {
  it('labels every muscle with its readable title and side', () => {
    const { elements } = subject.system;
    const byName = new Map(elements.map((e) => [e.name, e]));
    expect(muscleLabel(byName.get('BIClong_r')!)).toBe('Biceps brachii, long head (right)');
    expect(muscleLabel(byName.get('TRIlat_l')!)).toBe('Triceps brachii, lateral head (left)');
    expect(muscleLabel(byName.get('DELT2_l')!)).toBe('Deltoid, middle part (left)');
    expect(muscleLabel(byName.get('PECM3_r')!)).toBe('Pectoralis major, costal part (right)');
    expect(muscleLabel(byName.get('glmax1_r')!)).toBe('Gluteus maximus, superior part (right)');
    expect(muscleLabel(byName.get('IL_R5_l')!)).toBe('Iliocostalis, rib 5 fascicle (left)');
    for (const e of elements) expect(muscleLabel(e), e.name).toMatch(/^[A-Z][A-Za-z0-9 ,.()-]+ \((left|right)\)$/);
  });
});

describe('muscle selection text', () => {
  const shown = (text: string) => {
    const { filter } = parseMuscleSelection(text, subject.system.elements);
    return subject.system.elements.filter((e) => {
      const side = e.side === 'r' ? filter.right !== false : filter.left !== false;
      return side && filter[e.region] !== false && (filter.only ? filter.only(e.name) : true);
    });
  };
  it('combines sides, regions, groups and names', () => {
    const all = subject.system.elements.length;
    expect(shown('')).toHaveLength(all);
    expect(shown('all')).toHaveLength(all);
    expect(shown('none')).toHaveLength(0);
    const rightArm = shown('upper,right');
    expect(rightArm).toHaveLength(63);
    expect(rightArm.every((e) => e.side === 'r' && e.region === 'upper')).toBe(true);
    expect(shown('trunk')).toHaveLength(210);
    expect(
      shown('biceps_brachii')
        .map((e) => e.name)
        .sort(),
    ).toEqual(['BIClong_l', 'BIClong_r', 'BICshort_l', 'BICshort_r']);
    expect(
      shown('Biceps_Brachii, left')
        .map((e) => e.name)
        .sort(),
    ).toEqual(['BIClong_l', 'BICshort_l']);
    expect(
      shown('BIClong_r triceps_brachii_r')
        .map((e) => e.name)
        .sort(),
    ).toEqual(['BIClong_r', 'TRIlat_r', 'TRIlong_r', 'TRImed_r']);
    expect(
      shown('delt1')
        .map((e) => e.name)
        .sort(),
    ).toEqual(['DELT1_l', 'DELT1_r']);
    expect(
      shown('quadriceps,right')
        .map((e) => e.name)
        .sort(),
    ).toEqual(['recfem_r', 'vasint_r', 'vaslat_r', 'vasmed_r']);
    expect(shown('rotator_cuff')).toHaveLength(8);
    expect(parseMuscleSelection('bicep, upper', subject.system.elements).unknown).toEqual(['bicep']);
  });

  it('writes checkbox choices back, keeping the names', () => {
    expect(formatMuscleSelection({ left: true, right: true, upper: true, lower: true, trunk: true })).toBe('');
    expect(formatMuscleSelection({ left: true, right: false, upper: true, lower: true, trunk: true })).toBe('left');
    expect(
      formatMuscleSelection(
        { left: true, right: false, upper: true, lower: false, trunk: false },
        'right,biceps_brachii',
      ),
    ).toBe('left,upper,biceps_brachii');
    expect(formatMuscleSelection({ left: false, right: false, upper: true, lower: true })).toBe('none');
    expect(formatMuscleSelection({ left: true, right: true, upper: false, lower: false, trunk: false })).toBe('none');
    const back = parseMuscleSelection(
      formatMuscleSelection({ left: false, right: true, upper: false, lower: true, trunk: true }),
      [],
    );
    expect([back.left, back.right, back.upper, back.lower, back.trunk]).toEqual([false, true, false, true, true]);
  });
});

describe('whole-clip muscle track', () => {
  /** Path lengths of every frame straight from the evaluator, the way the live view computes them. */
  function direct(): Float32Array {
    const { system, skeleton } = subject;
    const evaluator = createMuscleEvaluator(system);
    const frame = createMuscleFrame(system);
    const pose = createPose(skeleton, 'meters');
    const world = new Float32Array(system.inputLength);
    const n = system.elements.length;
    const out = new Float32Array(motion.frameCount * n);
    for (let f = 0; f < motion.frameCount; f++) {
      computePose(skeleton, motion, f, pose);
      subject.place(pose, world);
      evaluator.evaluate(world, frame);
      for (let e = 0; e < n; e++) out[f * n + e] = frame.metrics[e * METRIC_STRIDE + METRIC.length]!;
    }
    return out;
  }

  it("holds the live evaluator's lengths for every frame, on the main thread and through the worker", async () => {
    const expected = direct();
    const main = computeMuscleTrack({
      system: subject.system,
      place: subject.place,
      skeleton: subject.skeleton,
      motion,
      client: { worker: false },
    });
    expect(main.mode).toBe('main');
    const worker = lengthsWorker();
    const viaWorker = computeMuscleTrack({
      system: subject.system,
      place: subject.place,
      skeleton: subject.skeleton,
      motion,
      client: { worker: () => worker },
    });
    expect(viaWorker.mode).toBe('worker');
    const [a, b] = await Promise.all([main.done, viaWorker.done]);
    expect(a.complete && b.complete).toBe(true);
    expect(Array.from(a.lengths)).toEqual(Array.from(expected));
    expect(Array.from(b.lengths)).toEqual(Array.from(expected));
    expect(viaWorker.mode).toBe('worker');
    // batches, not a trip per frame (init + 64 + 128 + the rest)
    expect(worker.posted).toBeLessThanOrEqual(4);
  });

  it('redoes on the main thread the batches a worker took with it when it hung, with the same lengths', async () => {
    const expected = direct();
    const worker = lengthsWorker(1);
    const job = computeMuscleTrack({
      system: subject.system,
      place: subject.place,
      skeleton: subject.skeleton,
      motion,
      client: { worker: () => worker, deadAfterMs: 500, restarts: 0 },
    });
    const track = await job.done;
    expect(job.mode).toBe('main');
    // init, then two batches out at once; the first came back and a third went out, then the two
    // still out were lost with the worker
    expect(worker.posted).toBe(4);
    expect(Array.from(track.lengths)).toEqual(Array.from(expected));
  });

  it('interpolates lengths in time and gives shortening velocities by centred differences', async () => {
    const track = await computeMuscleTrack({
      system: subject.system,
      place: subject.place,
      skeleton: subject.skeleton,
      motion,
      client: { worker: false },
    }).done;
    const e = subject.system.elements.findIndex((x) => x.name === 'BIClong_r');
    const n = track.elementCount;
    const L = (f: number) => track.lengths[f * n + e];
    expect(track.lengthAt(e, 100 / 120)).toBe(L(100));
    expect(track.lengthAt(e, 100.5 / 120)).toBeCloseTo((L(100) + L(101)) / 2, 6);
    expect(track.strainAt(e, 1)).toBeCloseTo(track.lengthAt(e, 1) / track.restLengths[e] - 1, 9);
    // centred difference over +-4 frames (1/30 s at 120 Hz), in rest lengths per second, positive = shortening
    const f = 150;
    expect(track.velocityAt(e, f / 120)).toBeCloseTo((-(L(f + 4) - L(f - 4)) * 120) / (8 * track.restLengths[e]), 9);
    // over the first punch the biceps both shortens and lengthens
    let shortening = 0;
    let lengthening = 0;
    for (let k = 0; k < track.frameCount; k++) {
      const v = track.velocityAt(e, k / 120);
      if (v > 0.2) shortening++;
      if (v < -0.2) lengthening++;
    }
    expect(shortening).toBeGreaterThan(5);
    expect(lengthening).toBeGreaterThan(5);
    expect(track.covers(1)).toBe(true);
  });
});
