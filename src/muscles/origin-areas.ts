// Muscles whose fleshy origin runs along a bone far beyond the model's first site (the paper's
// multi-attachment idea, section 3.4: a muscle attached over an area, not at a point). MyoSuite's
// (Rajagopal 2016's) vasti start their paths at mid-femur, a line of action, while the muscles arise
// along the whole shaft: "The Vastus lateralis ... arises by a broad aponeurosis, which is attached to
// the upper part of the intertrochanteric line, to the anterior and inferior borders of the greater
// trochanter, to the lateral lip of the gluteal tuberosity, and to the upper half of the lateral lip of
// the linea aspera"; "The Vastus medialis ... arises from the lower half of the intertrochanteric
// line, the medial lip of the linea aspera, ..."; "The Vastus intermedius ... arises from the front and
// lateral surfaces of the body of the femur in its upper two-thirds"; the vastus medialis and
// intermedius part "as far as the lower part of the intertrochanteric line, where, however, the two
// muscles are frequently continuous" (Gray H, Anatomy of the Human Body, 20th ed., 1918, pages
// 470-471). So all three reach up to the lower end of the intertrochanteric line, at the lesser
// trochanter (the vastus lateralis higher still, to the greater trochanter: the level taken is the one
// the three share). The model marks the lesser trochanter: the psoas major's tendon is inserted into
// it (Gray, the iliopsoas), its path's last site (psoas-P4, on the femur).
// The arm has the same defect: MyoSuite's brachialis and the triceps' lateral and medial heads start
// at mid-humerus (0.60, 0.43 and 0.47 of the way from the shoulder to the elbow; their bellies, at
// 0.66, 0.49 and 0.52, the brachialis' thickest over the elbow), while "The Brachialis ... arises from
// the lower half of the front of the humerus, commencing above at the insertion of the Deltoideus,
// which it embraces by two angular processes"; of the Triceps brachii, "The lateral head arises from
// the posterior surface of the body of the humerus, between the insertion of the Teres minor and the
// upper part of the groove for the radial nerve", "The medial head arises from the posterior surface
// of the body of the humerus, below the groove for the radial nerve; it is narrow and pointed above,
// and extends from the insertion of the Teres major to within 2.5 cm. of the trochlea" (Gray, pages
// 444-445). The model marks each of those insertions with the inserted muscle's humeral site, its
// path's first (those paths run from the humerus to the trunk): the middle deltoid's (DELT2-P1, the
// deltoid's lowest, at 0.47), the teres minor's (TMIN-P1, 0.04) and the teres major's (TMAJ-P1, 0.19).
//
// The origin area of such a muscle is the line from the top of its origin O to its path's first site
// P1, both on P1's body (femur, humerus): O is P1 moved along the body's long axis (its frame's y:
// OpenSim's and MyoSuite's femur and humerus frames run from the hip or shoulder centre at their
// origin down to the knee or elbow centre on -y) to
// the landmark's level, then onto the bone's surface when the bones are known (its distance field,
// bone-field.ts): P1 sits on the shaft's surface, a point at its offset from the axis higher up may
// be inside the bone or a few centimetres off it, as the shaft turns towards the neck.
// The belly then covers that line (shape.ts: the fleshy origin carries no tendon; the whole free
// tendon is at the insertion); the actuator's length, fibres and strain stay MuJoCo's (the line is
// fixed on one bone, so it adds a constant length that changes with no joint).
import type { BodyModel } from '../anatomy/body-model.ts';
import { type BoneField, SAMPLE_FLOATS, sampleBoneField } from './bone-field.ts';
import type { MuscleSet } from './muscle-set.ts';
import { splitSide } from './myo-names.ts';

/** Floats per muscle in MuscleSystem.origins: O's body (-1: no origin area), O x y z (body frame, model metres), |O - P1|. */
export const ORIGIN = { body: 0, x: 1, y: 2, z: 3, length: 4 } as const;
export const ORIGIN_STRIDE = 5;

/**
 * Per muscle (base name): the muscle (base name) whose path's first or last site marks the top of its
 * origin (see the header): MuJoCo's paths run origin to insertion, so a muscle inserted into the bone
 * marks it with its last site, one that arises from it with its first; the shoulder's muscles run from
 * the humerus to the trunk, their insertions first.
 */
const ORIGIN_TOP: ReadonlyMap<string, { muscle: string; site: 'first' | 'last' }> = new Map([
  ['vaslat', { muscle: 'psoas', site: 'last' }],
  ['vasmed', { muscle: 'psoas', site: 'last' }],
  ['vasint', { muscle: 'psoas', site: 'last' }],
  ['BRA', { muscle: 'DELT2', site: 'first' }],
  ['TRIlat', { muscle: 'TMIN', site: 'first' }],
  ['TRImed', { muscle: 'TMAJ', site: 'first' }],
]);

/** Newton steps that take O onto the bone's surface (its distance field; a few millimetres each). */
const SURFACE_STEPS = 8;

export class OriginAreaError extends Error {
  override readonly name = 'OriginAreaError';
}

/** The sites of a tendon's path, in order. */
function pathSites(model: BodyModel, tendon: number): number[] {
  return model.tendons[tendon].objects.flatMap((o) => (o.kind === 'site' ? [o.site] : []));
}

/** p (body frame, 3 floats) moved onto the surface of grid g's bone along the field's gradient. */
function ontoBone(field: BoneField, g: number, p: Float64Array): void {
  const io = new Float64Array(SAMPLE_FLOATS);
  for (let i = 0; i < SURFACE_STEPS; i++) {
    io.set(p, 0);
    io[3] = 1;
    sampleBoneField(field, g, io, 0);
    const d = io[0];
    const gg = io[1] * io[1] + io[2] * io[2] + io[3] * io[3];
    if (!(gg > 0)) return;
    for (let c = 0; c < 3; c++) p[c] -= (d * io[1 + c]) / gg;
  }
}

/**
 * Every muscle's origin area (ORIGIN_STRIDE floats each, see the header), body -1 where it has none;
 * `bones`: the model's bone field, to put the top of the area on its bone.
 */
export function originAreas(model: BodyModel, set: MuscleSet, bones?: BoneField): Float64Array {
  const out = new Float64Array(set.muscles.length * ORIGIN_STRIDE);
  set.muscles.forEach((muscle, m) => {
    out[m * ORIGIN_STRIDE + ORIGIN.body] = -1;
    const top = ORIGIN_TOP.get(splitSide(muscle.name)[0]);
    if (top === undefined) return;
    const landmark = model.muscles.find((x) => x.name === `${top.muscle}_${muscle.side}`);
    const first = pathSites(model, muscle.tendon)[0];
    const mark = landmark ? pathSites(model, landmark.tendon).at(top.site === 'first' ? 0 : -1) : undefined;
    if (first === undefined || mark === undefined || model.siteBody[mark] !== model.siteBody[first])
      throw new OriginAreaError(`${muscle.name}: no ${top.muscle}_${muscle.side} site on its first site's body`);
    const body = model.siteBody[first];
    const s = model.sitePos;
    const p = Float64Array.of(s[3 * first], s[3 * mark + 1], s[3 * first + 2]);
    const g = bones?.gridOf[body] ?? -1;
    if (bones && g >= 0) ontoBone(bones, g, p);
    const o = m * ORIGIN_STRIDE;
    out[o + ORIGIN.body] = body;
    out.set(p, o + ORIGIN.x);
    out[o + ORIGIN.length] = Math.hypot(p[0] - s[3 * first], p[1] - s[3 * first + 1], p[2] - s[3 * first + 2]);
  });
  return out;
}
