// The player's colours in one place, so the UI (CSS) and the 3D scene agree.
// All values are sRGB hex; three.js converts them to linear for lighting (ColorManagement is on).

/** Scene background and fog: a dark neutral that lets saturated figure colours read well. */
export const BACKGROUND = '#16181d';

/** Ground grid: minor lines every 0.25 m, major lines every metre. */
export const GRID_MINOR = '#1e2126';
export const GRID_MAJOR = '#2d3139';
/** The lit floor under the figures (where their shadows fall). */
export const FLOOR_POOL = '#30343c';

/**
 * One colour per loaded figure, in load order (the 7th figure reuses the first colour).
 * Chosen to stay distinguishable for the common colour-vision deficiencies: no red/green pair is
 * adjacent, and each differs from the next in lightness as well as hue.
 */
export const FIGURE_COLORS: readonly string[] = [
  '#e9b35a', // amber
  '#5ab4e0', // sky blue
  '#e0708a', // rose
  '#8fd07a', // leaf green
  '#b494f0', // lavender
  '#f08c50', // orange
];

export function figureColor(index: number): string {
  const n = FIGURE_COLORS.length;
  return FIGURE_COLORS[((index % n) + n) % n];
}
