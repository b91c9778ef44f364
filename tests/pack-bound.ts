// Test helper shared by the link-packing tests (tests/unit/pack.test.ts, tests/browser/share.test.ts):
// how far quantised channels can move the bones.
import type { Skeleton } from '../src/kinematics/types.ts';

/**
 * Upper bound on how far each bone END can move when every rotation channel is off by at most
 * hRot (radians) and every translation channel by at most hT (file units):
 * - rotation distance is bi-invariant, so a bone's global rotation error is at most its parent's
 *   plus the sum of its own Euler angle errors (conjugation by C does not change it);
 * - |R1 - R2| <= rotation angle, so an end moves by at most (parent end error) + angle * length.
 */
export function endErrorBound(skeleton: Skeleton, hRot: number, hT: number): Float64Array {
  const n = skeleton.boneCount;
  const theta = new Float64Array(n);
  const end = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const dofs = skeleton.dofs[i];
    const rot = dofs.filter((d) => d[0] === 'r').length;
    const trans = dofs.filter((d) => d[0] === 't').length;
    const stretch = dofs.includes('l') ? hT : 0;
    const p = skeleton.parents[i];
    theta[i] = (p < 0 ? 0 : theta[p]) + rot * hRot;
    const start = (p < 0 ? 0 : end[p]) + Math.sqrt(trans) * hT;
    end[i] = start + theta[i] * (skeleton.lengths[i] + stretch) + stretch;
  }
  return end;
}
