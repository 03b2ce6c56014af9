// Types the test hook and the bench read (no DOM, no code): what recording() returns, and the
// recorder bench's options and result (benchRecorder.ts).

/** The recording in progress, or the last one this page made. */
export interface RecordingState {
  id: string;
  name: string;
  recording: boolean;
  /** Samples taken (saved or pending). */
  samples: number;
  /** Samples committed to IndexedDB. */
  savedSamples: number;
  /** Device time from the first to the last sample taken, s. */
  duration_s: number;
  /** The same, for the committed samples. */
  savedDuration_s: number;
  /** Marks from the Mark button. */
  marks: number;
}

export interface RecorderBenchOptions {
  /** Device seconds to record; default 3600. */
  seconds?: number;
  rate_hz?: number;
}

export interface RecorderBenchResult {
  seconds: number;
  rate_hz: number;
  fed: number;
  stored: number;
  /** Stored samples whose time is not the previous one plus 1/rate (a dropped or doubled sample). */
  discontinuities: number;
  gaps: number;
  chunks: number;
  /** Synchronous main-thread work per chunk (its appends and the write they start), ms. */
  sync_ms: { p50: number; p95: number; max: number };
  /** Transaction callbacks per chunk, ms (mean, and the largest). */
  callbacks_ms: { mean: number; max: number };
  bytes: number;
  wall_s: number;
  load_ms: number;
}
