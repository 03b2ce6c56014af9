/** What the page reads from a sample: device time (s), E123 (column-major, 9 values) and status bits. */
export interface SampleLike {
  readonly t: number;
  readonly e123: ArrayLike<number>;
  readonly status: number;
}
