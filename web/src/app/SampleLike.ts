/** What the page reads from a sample: device time (s), E123 (column-major, 9 values), rates (rad/s) and status bits. */
export interface SampleLike {
  readonly t: number;
  readonly e123: ArrayLike<number>;
  /** Gyro rate x y z, rad/s, sensor axes. */
  readonly gyro: ArrayLike<number>;
  readonly status: number;
}
