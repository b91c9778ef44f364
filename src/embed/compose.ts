// One helper that stacks feature mixins on a base class, in list order, keeping the full type: the
// composed class has every feature's members, and a feature listed before a feature it needs (one of
// those its constraint names) is a type error at that feature's place in the list.

import type { PlayerConstructor } from './player-base.ts';

// eslint-disable-next-line @typescript-eslint/no-explicit-any
type AnyConstructor = abstract new (...args: any[]) => object;

/** A feature mixin: takes the class so far and returns it extended (`ViewFeature`, ...). */
// eslint-disable-next-line @typescript-eslint/no-explicit-any
type Mixin = (base: any) => AnyConstructor;

/** What a mixin given the class so far (instances `Instance`) returns; never when its needs are not met. */
type Applied<Instance extends object, M> = M extends (base: PlayerConstructor<Instance>) => infer Next
  ? Next extends AnyConstructor
    ? Next
    : never
  : never;

/** The instance type of a class with instances `Instance` extended by `Mixins`, left to right. */
export type Composed<Instance extends object, Mixins extends readonly unknown[]> = Mixins extends readonly [
  infer First,
  ...infer Rest,
]
  ? Composed<Instance & InstanceType<Applied<Instance, First>>, Rest>
  : Instance;

/** `Mixins` with the first one whose needs are not met replaced by an error the compiler shows there. */
type Checked<
  Instance extends object,
  Mixins extends readonly unknown[],
  Done extends readonly unknown[] = [],
> = Mixins extends readonly [infer First, ...infer Rest]
  ? [Applied<Instance, First>] extends [never]
    ? [...Done, 'this feature needs a feature listed after it: move it down', ...Rest]
    : Checked<Instance & InstanceType<Applied<Instance, First>>, Rest, [...Done, First]>
  : Done;

/** `base` extended by each of `mixins` in turn: compose(B, A1, A2) is A2(A1(B)). */
export function compose<Instance extends object, const Mixins extends readonly Mixin[]>(
  base: PlayerConstructor<Instance>,
  ...mixins: Mixins & Checked<Instance, Mixins>
): PlayerConstructor<Composed<Instance, Mixins>> {
  let composed: AnyConstructor = base;
  for (const mixin of mixins) composed = mixin(composed);
  return composed as PlayerConstructor<Composed<Instance, Mixins>>;
}
