// The skin: MakeHuman's body fitted to a CMU skeleton and deformed by dual-quaternion skinning.
// Pure (no three.js, no DOM): runs in Node (CLI, tests), workers and the page.

export * from './asset.ts';
export * from './bind.ts';
export * from './bulge.ts';
export * from './dq.ts';
export * from './fit.ts';
export * from './mesh.ts';
export * from './pose.ts';
export * from './shape.ts';
export * from './skin-muscles.ts';
export * from './volume.ts';
