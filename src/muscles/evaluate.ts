// Per-frame muscle evaluation, one figure: the body pose's matrices in, every muscle's rings and
// metrics out (shape-layout.ts). Paths first (the tendons through their sites and round their wrap
// surfaces), then the shapes on them (shape.ts). Allocation-free after createMuscleEvaluator; the
// same module runs in the muscle worker, on the main thread and in Node (CLI, tests, bench), so all
// give identical floats. All state lives in the evaluator object: a second evaluator in the same
// thread shares nothing with the first.
import type { MuscleSystem } from './muscle-system.ts';
import { createShapeEvaluator, type MusclePaths, type ShapeOptions } from './shape.ts';
import { createShapeFrame, type ShapeFrame } from './shape-layout.ts';
import { createTendonPathEvaluator, createTendonPathFrame } from './tendon-paths.ts';

export type MuscleFrame = ShapeFrame;
export type EvaluateOptions = ShapeOptions;

export interface MuscleEvaluator {
  readonly system: MuscleSystem;
  /** `world`: the body pose's matrices (system.inputLength floats). Writes every muscle into `out`. */
  evaluate(world: ArrayLike<number>, out: MuscleFrame, options?: EvaluateOptions): MuscleFrame;
  /** The tendons' paths of the last evaluation (refilled by every evaluate()). */
  readonly paths: MusclePaths | null;
  /** The bone contact's [samples taken, samples skipped] since creation (null without bones). */
  readonly contactCounts: Float64Array | null;
}

export function createMuscleFrame(system: MuscleSystem): MuscleFrame {
  return createShapeFrame(system.elements.length);
}

/** Lengths only: every muscle's path length per frame, no shapes (whole-clip tracks, plots, the CLI's lengths). */
export interface MuscleLengthEvaluator {
  readonly system: MuscleSystem;
  /**
   * `world`: the body pose's matrices (system.inputLength floats). Writes muscle e's path length (world
   * units; the very number `evaluate` puts in its metrics) into lengths[offset + e].
   */
  evaluate(world: ArrayLike<number>, lengths: { [i: number]: number }, offset?: number): void;
}

function checkInput(system: MuscleSystem, world: ArrayLike<number>): void {
  if (world.length < system.inputLength) {
    throw new RangeError(`muscle evaluate: ${world.length} input floats, expected ${system.inputLength} (16 per body)`);
  }
}

/**
 * The lengths-only evaluator: the tendons of the muscles (slot e = muscle e) through their sites and
 * wrap surfaces, MuJoCo's lengths straight from the wrapping, without arc samples, rings or radii.
 * Allocation-free after creation.
 */
export function createMuscleLengthEvaluator(system: MuscleSystem): MuscleLengthEvaluator {
  const tendons = createTendonPathEvaluator(system.model, { tendons: system.elements.map((m) => m.tendon) });
  return {
    system,
    evaluate(world, lengths, offset = 0) {
      checkInput(system, world);
      tendons.evaluateLengths(world, lengths, offset);
    },
  };
}

export function createMuscleEvaluator(system: MuscleSystem): MuscleEvaluator {
  const tendons = createTendonPathEvaluator(system.model);
  const frame = createTendonPathFrame(tendons.layout);
  // Slot i is tendon i (every tendon, model order): the frame is the shape evaluator's MusclePaths.
  const paths: MusclePaths = {
    points: frame.points,
    start: tendons.layout.start,
    count: frame.count,
    length: frame.length,
  };
  const shapes = createShapeEvaluator(
    system.set,
    system.bones
      ? { scale: system.scale, origins: system.origins, bones: system.bones }
      : { scale: system.scale, origins: system.origins },
  );
  let last: MusclePaths | null = null;
  return {
    system,
    get paths() {
      return last;
    },
    contactCounts: shapes.contactCounts,
    evaluate(world, out, options) {
      checkInput(system, world);
      tendons.evaluate(world, frame);
      last = paths;
      return shapes.evaluate(paths, out, options, world);
    },
  };
}
