// The replay's plain data types: what the test hook (testHook.ts) reports. No DOM, no imports,
// so the benchmarks and specs can name them without compiling the page.

/** none: the session has no raw gyro samples; running; ready; failed (see `problem`). */
export type OfflineState = 'none' | 'running' | 'ready' | 'failed';

/** What the attitude view shows: the device's attitude, the offline reconstruction, or the device with the reconstruction as a ghost. */
export type ReplayView = 'device' | 'offline' | 'both';

/** What the test hook and the bar read. */
export interface ReplaySnapshot {
  name: string;
  source: string;
  /** Frame index shown, 0-based, and the number of frames. */
  index: number;
  count: number;
  /** Device time of the frame shown, from the session's first sample, s. */
  t_s: number;
  duration_s: number;
  playing: boolean;
  speed: number;
  /** Loop range as frame indices, or null. */
  loop: [number, number] | null;
  view: ReplayView;
  offline: OfflineState;
  /** The ghost attitude on screen (registered), column-major, or null. */
  ghostE123: number[] | null;
  /** performance.now() at the end of the session's first draw (timeOrigin = navigation start), or NaN. */
  firstDrawn_ms: number;
}
