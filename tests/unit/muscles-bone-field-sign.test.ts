// The sign of the bones' distance fields (src/muscles/bone-field.ts) on the shipped meshes, 5 of
// which are open (the ribcage between its ribs, the skull, the cervical spine, the scapulae): no
// node marked inside a bone it is not in, judged by the generalized winding number
// (tests/unit/bone-inside.ts), and none marked outside one it is in.
import { describe, expect, it } from 'vitest';

import { isClosed } from '../../scripts/anatomy/mesh-repair.ts';
import { boneFieldOf } from '../../src/muscles/bone-field.ts';
import { signErrors } from './bone-inside.ts';
import { bodyModel, boneAsset } from './muscle-subject.ts';

const model = bodyModel();
const bones = boneAsset();
const field = boneFieldOf(model, bones);

describe('bone field sign', () => {
  it('marks no node inside a bone that it is outside of by winding number', () => {
    const rows = signErrors(model, bones, field, 1, () => false);
    // Measured with a ray along +x alone (its parity): 90 such nodes, up to 6.1 cm from any bone, in 5
    // bodies (torso 72, scapula 5 a side, neck 4, head 4; 136 in 9 while the ulnae and tibiae were
    // open, 11 and 12 a side); with the majority of the six rays along -x, +x, -y, +y, -z, +z, none.
    expect(rows.filter((r) => r.falseInside > 0)).toEqual([]);
    // The nodes in bones are still there (5801: the bones' volume at 1 cm^3 a node, and the skull's
    // cavity, which its winding number counts in).
    expect(rows.reduce((sum, r) => sum + r.inside, 0)).toBeGreaterThan(5500);
  });

  it('marks no node outside an open mesh that is inside it by winding number', () => {
    // Every second node along each axis, in the bodies with an open mesh (on closed ones every ray
    // crosses an even number of times, so all six agree with the parity along +x).
    const open = new Set(bones.header.meshes.flatMap((m, i) => (isClosed(bones.geometry(i).indices) ? [] : [m.body])));
    // 5 meshes on 5 bodies: the ribcage (torso), cervical spine (neck), skull (head) and scapulae.
    expect(open.size).toBe(5);
    const rows = signErrors(model, bones, field, 2, (body) => open.has(body));
    expect(rows.filter((r) => r.falseOutside > 0)).toEqual([]);
    expect(rows.reduce((sum, r) => sum + r.judged, 0)).toBeGreaterThan(1000);
  });
});
