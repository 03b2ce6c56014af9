// The page's own timing, for `npm run bench -- web` (through the test hook): per drawn frame,
// the time from the oldest sample it shows reaching the page to the end of the draw, the draw's
// duration, and the main-thread work spent on the page's behalf since the previous draw
// (decoding chunks: frames, registration, plot buffers) plus the draw. Preallocated rings; a
// sample or a frame allocates nothing.

/** Frames kept: over a minute at 60 Hz. */
const CAPACITY = 4096;

export interface TimingSnapshot {
  /** Frames drawn since the page loaded; the arrays hold the last min(frames, 4096), oldest first. */
  frames: number;
  /** Oldest undrawn sample's arrival (its chunk reached the page) to the end of the draw showing it; NaN when the frame showed no new sample. */
  latency_ms: number[];
  /** The draw alone (orbit update + three.js render). */
  draw_ms: number[];
  /** Decoding since the previous draw plus this draw. */
  work_ms: number[];
}

export class FrameTiming {
  private readonly latency = new Float64Array(CAPACITY);
  private readonly draw = new Float64Array(CAPACITY);
  private readonly work = new Float64Array(CAPACITY);
  private frames = 0;
  private pendingAt_ms = Number.NaN;
  private decode_ms = 0;

  /** A sample was decoded from a chunk that arrived at `arrivedAt_ms` (NaN: not from a live chunk). */
  sampleArrived(arrivedAt_ms: number): void {
    if (Number.isNaN(this.pendingAt_ms)) this.pendingAt_ms = arrivedAt_ms;
  }

  /** A chunk was decoded from `start_ms` to `end_ms`. */
  decoded(start_ms: number, end_ms: number): void {
    this.decode_ms += end_ms - start_ms;
  }

  /** The scene drew (AttitudeScene.onDrawn: an animation frame or present()). */
  readonly drawn = (start_ms: number, end_ms: number): void => {
    const i = this.frames % CAPACITY;
    this.latency[i] = end_ms - this.pendingAt_ms;
    this.draw[i] = end_ms - start_ms;
    this.work[i] = this.decode_ms + (end_ms - start_ms);
    this.frames++;
    this.pendingAt_ms = Number.NaN;
    this.decode_ms = 0;
  };

  snapshot(): TimingSnapshot {
    const n = Math.min(this.frames, CAPACITY);
    const first = this.frames - n;
    const pick = (a: Float64Array): number[] => {
      const out: number[] = new Array(n);
      for (let k = 0; k < n; k++) out[k] = a[(first + k) % CAPACITY];
      return out;
    };
    return { frames: this.frames, latency_ms: pick(this.latency), draw_ms: pick(this.draw), work_ms: pick(this.work) };
  }
}
