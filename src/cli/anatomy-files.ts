// The anatomy the app ships (public/anatomy/, built by npm run build:anatomy and build:skin), where
// the CLI reads it: the same files the page fetches.
import { fileURLToPath } from 'node:url';

const shipped = (name: string): string => fileURLToPath(new URL(`../../public/anatomy/${name}`, import.meta.url));

/** The MyoSuite bone meshes (the bone layer's, and the bone field the muscles lie on). */
export const BONES_FILE = shipped('myosuite-bones.bin');
/** The MyoSuite body model: bodies, sites, wrapping objects, tendons, muscles. */
export const BODY_MODEL_FILE = shipped('myofullbody.json');
/** The MakeHuman skin. */
export const SKIN_FILE = shipped('sinew-skin.bin');
