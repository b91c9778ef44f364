// Measured muscle volumes: the lower limb's, from Handsfield GG, Meyer CH, Hart JM, Abel MF, Blemker SS
// (2014) "Relationships of 35 lower limb muscles to height and body mass quantified using MRI",
// J Biomech 47(3):631-638. Per muscle, a linear regression on the total unilateral lower-limb muscle
// volume (the paper's supplementary table; the coefficients below were transcribed from public code
// that reproduces it, not read from the paper itself, and agree with the volumes Rajagopal's peak
// forces imply within about 3 %):
//   V_total = 47 * height * mass + 1285          cm^3, height in m, mass in kg
//   V       = b1 * V_total + b2                  cm^3
// taken at MyoSuite's reference subject, whose legs are Rajagopal et al. 2016's: 1.70 m, 75.337 kg
// (V_total = 7304 cm^3). Rajagopal et al. set their peak forces from these volumes (F0 = SIGMA V / L0),
// so V matches the model's F0 L0 / SIGMA with Rajagopal's own optimal fibre lengths within a few per
// cent (vastus lateralis: 857 cm^3 here, 853 implied). MyoSuite's muscles that are parts of one of
// these muscles (glmax1..3) share its volume (muscle-set.ts).

/** Rajagopal et al. 2016's reference subject: height (m) and mass (kg). */
export const REFERENCE_HEIGHT_M = 1.7;
export const REFERENCE_MASS_KG = 75.337;

/** Handsfield's muscles: regression slope b1 and intercept b2 (cm^3), and MyoSuite's parts of each. */
const HANDSFIELD_2014: ReadonlyArray<readonly [muscle: string, b1: number, b2: number, parts: readonly string[]]> = [
  ['gluteus maximus', 0.123, -25.4, ['glmax1', 'glmax2', 'glmax3']],
  ['adductor magnus', 0.0793, -4.7, ['addmagDist', 'addmagIsch', 'addmagMid', 'addmagProx']],
  ['gluteus medius', 0.0478, -16.9, ['glmed1', 'glmed2', 'glmed3']],
  ['psoas', 0.055, -117, ['psoas']],
  ['iliacus', 0.0248, 0.383, ['iliacus']],
  ['sartorius', 0.0256, -18.2, ['sart']],
  ['adductor longus', 0.0259, -21.9, ['addlong']],
  ['gluteus minimus', 0.0129, 12.6, ['glmin1', 'glmin2', 'glmin3']],
  ['adductor brevis', 0.0137, 6.2, ['addbrev']],
  ['gracilis', 0.0138, 6.07, ['grac']],
  ['tensor fasciae latae', 0.0136, -31.5, ['tfl']],
  ['piriformis', 0.00372, 16.2, ['piri']],
  ['vastus lateralis', 0.125, -55.7, ['vaslat']],
  ['vastus medialis', 0.0631, -16.3, ['vasmed']],
  ['vastus intermedius', 0.0273, 76.5, ['vasint']],
  ['rectus femoris', 0.0371, 4.97, ['recfem']],
  ['semimembranosus', 0.0319, 18.2, ['semimem']],
  ['biceps femoris, long head', 0.0256, 24.3, ['bflh']],
  ['semitendinosus', 0.0285, -16.8, ['semiten']],
  ['biceps femoris, short head', 0.016, -13.8, ['bfsh']],
  ['soleus', 0.0507, 78.2, ['soleus']],
  ['medial gastrocnemius', 0.0348, 9.42, ['gasmed']],
  ['lateral gastrocnemius', 0.0199, 8.21, ['gaslat']],
  ['tibialis anterior', 0.0161, 20.3, ['tibant']],
  ['peroneals (brevis and longus)', 0.0194, -7.43, ['perbrev', 'perlong']],
  ['tibialis posterior', 0.0104, 30.8, ['tibpost']],
  ['extensors (EDL and EHL)', 0.0132, 8.7, ['edl', 'ehl']],
  ['flexor hallucis longus', 0.0137, -18.9, ['fhl']],
  ['flexor digitorum longus', 0.00259, 11.6, ['fdl']],
];

export interface MeasuredVolume {
  /** Handsfield's muscle: 'gluteus maximus'. */
  muscle: string;
  /** Its volume at the reference subject, m^3 (all of MyoSuite's parts together). */
  volume: number;
}

/** Total unilateral lower-limb muscle volume at the reference subject, m^3 (Handsfield 2014). */
export const REFERENCE_TOTAL_VOLUME = (47 * REFERENCE_HEIGHT_M * REFERENCE_MASS_KG + 1285) * 1e-6;

const BY_PART = new Map<string, MeasuredVolume>();
for (const [muscle, b1, b2, parts] of HANDSFIELD_2014) {
  const entry = { muscle, volume: b1 * REFERENCE_TOTAL_VOLUME + b2 * 1e-6 };
  for (const p of parts) BY_PART.set(p, entry);
}

/** The measured muscle a MyoSuite muscle (without its side: 'glmax1') is part of, or null. */
export function measuredVolume(baseName: string): MeasuredVolume | null {
  return BY_PART.get(baseName) ?? null;
}
