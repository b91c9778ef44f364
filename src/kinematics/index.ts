// Forward kinematics into Float32 pose buffers (conventions in fk.ts and types.ts).
export { buildSkeleton } from './skeleton.ts';
export { unitScale, createPose, restPose, computePose, computePoseAtTime } from './fk.ts';
export type * from './types.ts';
