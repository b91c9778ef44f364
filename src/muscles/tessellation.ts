// Mesh resolution of every muscle shape, in one place. Changing a number here changes the packed
// layout (vertex counts) but nothing else: the volume corrections are derived from these values.

// The whole catalogue is uploaded to the GPU every frame (positions + normals, ~19k vertices at these
// settings, ~350 KB), so vertex counts are kept to what smooth normals make look round.

/** Ellipsoid belly: vertices around the axis (a multiple of 4, so the x and y axes carry vertices). */
export const ELLIPSOID_SEGMENTS = 16;
/** Ellipsoid belly: latitude bands from pole to pole (rings = bands - 1, plus two pole vertices; even, so the equator is a ring). */
export const ELLIPSOID_BANDS = 12;

/** Cone chain (multi-attachment): vertices around the axis. */
export const CONE_SIDES = 16;
/** Cone chain: rings per path segment (the segment's end ring included). */
export const CONE_RINGS_PER_SEGMENT = 3;

/** Tendon cord: vertices around the axis. */
export const TENDON_SIDES = 6;
/** Tendon cord: rings along the cord (both end rings included), evenly spaced in arc length. */
export const TENDON_RINGS = 5;

/** Tendon cord radius = this share of the belly's rest minor radius b, clamped to the range below. */
export const TENDON_RADIUS_SHARE = 0.22;
/** Cord radius limits in metres (scaled with the subject like every other length). */
export const TENDON_RADIUS_MIN_M = 0.0015;
export const TENDON_RADIUS_MAX_M = 0.005;

/** Mitre stretch limit at sharp bends of a swept tube (1 / cos of half the turn angle). */
export const MITRE_MAX_STRETCH = 3;
