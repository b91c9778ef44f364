// Measured muscle architecture that sets how a muscle's belly and its free tendon share the path
// (muscle-set.ts): the fibres' share of the fleshy belly's length, f = fibre length / belly length.
// A pennate or aponeurotic belly is longer than its fibres: they run from one aponeurosis to the
// other, and the aponeurosis in series with them is part of the Hill model's tendon LT. With f
// measured, a belly at optimal fibre length L0 is L0 / f long and its aponeurosis L0 / f - L0; the
// free tendon is the rest of LT (muscle-set.ts).
//
// A share measured on fibres of one length says nothing about fibres of another: each entry keeps the
// measured muscle's optimal fibre length, and a model muscle takes the share only where its own L0 is
// that length within FIBRE_LENGTH_TOLERANCE (`measuredFibreShare`); elsewhere, and for every muscle
// not listed, muscle-set.ts's rule holds. Only what was read in a source is here.
//   Biceps brachii, long head: "The distal biceps brachii tendon continued as an internal aponeurosis
//   that spanned 34 +- 4 % of the length of the biceps brachii long head muscle on average" (MRI and
//   ultrasound of 12 unimpaired subjects: "Aponeurosis length and fascicle insertion angles of the
//   biceps brachii", abstract, read at discovery.researcher.life). The fibres insert along that
//   aponeurosis, so the fibres span the other 66 % of the belly: f = 1 - 0.34. Its optimal fascicle
//   length, 12.8 cm: Murray WM, Buchanan TS, Delp SL (2000) "The isometric functional capacity of
//   muscles that cross the elbow", J Biomech 33:943-952, abstract (10 specimens; "length change = 56 %
//   of optimal length, 12.8 cm", the fascicle length it calls comparable to the triceps long head's).
//   Gluteus maximus: muscle length 26.95 cm, fibre length 15.69 cm (mean of 18 specimens, fibre length
//   normalised to the optimal sarcomere length 2.7 um): Ward SR, Eng CM, Smallwood LH, Lieber RL
//   (2009) "Are current measurements of lower extremity muscle architecture accurate?", Clin Orthop
//   Relat Res 467:1074-1082, its architecture table (transcribed from public code that reproduces it,
//   not read in the paper). MyoSuite splits it into glmax1..3; the whole muscle's share is each
//   part's. glmax3 has no rigid tendon in the model (its fibres are its whole path, muscle-set.ts),
//   so the share changes nothing there.
//   Abductor pollicis longus: muscle length 16.04 cm, fibre length 5.81 cm (n = 9): Jacobson MD,
//   Raab R, Fazeli BM, Abrams RA, Botte MJ, Lieber RL (1992) "Architectural design of the human
//   intrinsic hand muscles", J Hand Surg Am 17:804-809, table 1. Its fibre length is normalised to a
//   sarcomere length of 2.2 um, so the optimal fibre length (2.7 um) is fibre length * 2.7 / 2.2;
//   transcribed from public code that reproduces the table, not read in the paper.
// Not used, because the transcription cannot be trusted: Lieber RL, Fazeli BM, Botte MJ (1990)
// "Architecture of selected wrist flexor and extensor muscles", J Hand Surg Am 15:244-250, as
// transcribed, gives the extensor carpi radialis longus a muscle length of 9.37 cm for fibres of
// 7.63 cm. 9.37 is 7.63 * 2.7 / 2.2 (9.36), the same fibres at the optimal sarcomere length, so it is
// most likely the optimal fibre length read as the muscle's; a 9.4 cm belly is also far shorter
// than the muscle's fleshy part in any anatomy text.
// Read but not used, because the model's L0 is not the measured fibres' (L0 / optimal fibre length):
// Lieber 1990 (above) ECRB 1.79, ECU 1.48, FCR 1.89, FCU 2.57; Lieber et al. 1992 (J Hand Surg Am 17:787,
// same source) PL 2.65, FDS2-5 2.5-4.5, FDP2-5 2.5-2.9, EDC2-5 2.3-3.4, EDM 2.00, EIP 2.56, EPL 4.59,
// FPL 3.42; Jacobson 1992 EPB 2.62. A share applied to fibres 2-4 times the measured ones would make
// their bellies span the whole path, tendons through the carpal tunnel included.

export interface BellyArchitecture {
  /** The measured muscle: 'biceps brachii, long head'. */
  muscle: string;
  /** Fibre length over belly length at rest. */
  fibreShare: number;
  /** The measured muscle's optimal fibre length, m (the fibres the share was measured on). */
  fibreLength: number;
}

/** Largest relative difference between a model muscle's L0 and the measured optimal fibre length. */
export const FIBRE_LENGTH_TOLERANCE = 0.25;

/** Optimal sarcomere length of human muscle, um, and Lieber's normalisation length (see the header). */
const OPTIMAL_SARCOMERE_UM = 2.7;
const LIEBER_SARCOMERE_UM = 2.2;
/** Optimal fibre length (m) of a fibre length (cm) normalised to a sarcomere length (um). */
const optimal = (fibreCm: number, sarcomereUm: number): number => (fibreCm * 1e-2 * OPTIMAL_SARCOMERE_UM) / sarcomereUm;

/** Per measured muscle: MyoSuite's parts of it (names without the side), fibre share, optimal fibre length. */
const MEASURED: ReadonlyArray<
  readonly [muscle: string, parts: readonly string[], fibreShare: number, fibreLength: number]
> = [
  ['biceps brachii, long head', ['BIClong'], 1 - 0.34, 0.128],
  ['gluteus maximus', ['glmax1', 'glmax2', 'glmax3'], 15.69 / 26.95, optimal(15.69, OPTIMAL_SARCOMERE_UM)],
  ['abductor pollicis longus', ['APL'], 5.81 / 16.04, optimal(5.81, LIEBER_SARCOMERE_UM)],
];

const BY_PART = new Map<string, BellyArchitecture>();
for (const [muscle, parts, fibreShare, fibreLength] of MEASURED)
  for (const p of parts) BY_PART.set(p, { muscle, fibreShare, fibreLength });

/** The measured architecture of a MyoSuite muscle (without its side: 'BIClong'), or null. */
export function bellyArchitecture(baseName: string): BellyArchitecture | null {
  return BY_PART.get(baseName) ?? null;
}

/** The base names of every model muscle with a measured architecture. */
export function measuredArchitectureParts(): string[] {
  return [...BY_PART.keys()];
}

/**
 * The measured fibre share of a model muscle whose optimal fibre length is `fibreLength` (m), or NaN
 * where there is none or its fibres are not the measured ones (see the header).
 */
export function measuredFibreShare(architecture: BellyArchitecture | null, fibreLength: number): number {
  if (!architecture) return Number.NaN;
  const off = Math.abs(fibreLength / architecture.fibreLength - 1);
  return off <= FIBRE_LENGTH_TOLERANCE ? architecture.fibreShare : Number.NaN;
}
