/** Window over which the sample rate is measured, in device seconds. */
const WINDOW_S = 1;

/**
 * Measures the sample rate from device timestamps: samples per second over windows of at least
 * one second. A timestamp that goes backward (a device restart) starts a new window.
 */
export class RateMeter {
  /** Last measured rate in Hz; NaN until a full window has been seen. */
  rate_hz = Number.NaN;
  private windowStart_s = Number.NaN;
  private last_s = Number.NaN;
  private count = 0;

  /** Counts one sample taken at device time `t_s`. */
  add(t_s: number): void {
    if (!(t_s >= this.last_s)) {
      // first sample, or time went back: restart the window here
      this.windowStart_s = t_s;
      this.count = 0;
    } else {
      this.count++;
      const span_s = t_s - this.windowStart_s;
      if (span_s >= WINDOW_S) {
        this.rate_hz = this.count / span_s;
        this.windowStart_s = t_s;
        this.count = 0;
      }
    }
    this.last_s = t_s;
  }

  /** Forgets everything (a new session). */
  reset(): void {
    this.rate_hz = Number.NaN;
    this.windowStart_s = Number.NaN;
    this.last_s = Number.NaN;
    this.count = 0;
  }
}
