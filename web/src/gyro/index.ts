// The gyro library's whole public surface: no DOM, no three.js; runs in the page, a worker or Node.
export { loadCore, loadCoreSync, coreLoaded } from './core.ts';
export { FrameStream, statusFlags, STAT_SLOTS } from './stream.ts';
export type { Frame, SampleFrame, InfoFrame, EventFrame, SensorModel, EventKind, StatusFlag, LinkStats, StatCounts, StatSlot } from './stream.ts';
export { registerInto, identityInto } from './register.ts';
export * from './links/index.ts';
export {
  reconstruct, registerAt, relativeAttitude, indexAtTime, ReconstructError,
  RECORD_STRIDE, RECORD_QUAT, RECORD_FLAGS, reconFlags, RECONSTRUCT_MODES, BIAS_MODES, RODRIGUES_VARIANTS,
} from './reconstruct.ts';
export type { ReconstructMode, BiasMode, ReconstructOptions } from './reconstruct.ts';
export { reconstructUncertainty, uncertainStretches, UNCERTAINTY_STRIDE } from './uncertainty.ts';
export type { UncertainStretch } from './uncertainty.ts';
export { AttitudeStream, STREAM_SAMPLE_STRIDE } from './attitude-stream.ts';
export type { AttitudeStreamOptions } from './attitude-stream.ts';
export { rodriguesStep, orthonormalise, integrateGyro, GAP_MAX_S, ORTH_EVERY } from './rodrigues.ts';
export type { RodriguesVariant } from './rodrigues.ts';
export * from './session/index.ts';
export { analyseGait, rateAbout, GaitError, GAIT_NO_WALKING } from './gait.ts';
export type { GaitInput, GaitOptions, GaitStep, GaitStats, GaitBout, GaitSegment, GaitComparison, GaitMounting, GaitResult } from './gait.ts';
export * from './import/index.ts';
