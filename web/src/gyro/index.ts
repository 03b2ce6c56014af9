// The gyro library's whole public surface: no DOM, no three.js; runs in the page, a worker or Node.
export { loadCore, loadCoreSync, coreLoaded } from './core.ts';
export { FrameStream, statusFlags } from './stream.ts';
export type { Frame, SampleFrame, InfoFrame, EventFrame, SensorModel, EventKind, StatusFlag, LinkStats } from './stream.ts';
