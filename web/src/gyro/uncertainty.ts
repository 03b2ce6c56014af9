// The attitude's uncertainty, on the WASM core (core-wasm/src/reconstruct/uncertainty.rs): every
// sample's 1-sigma inclination error (per horizontal axis, calibrated on BROAD: README "Attitude
// uncertainty"), and the stretches of a recording where it exceeds a limit.
import { coreMemory, coreReconstructUncertainty } from './core.ts';
import { toReconstructError, type BiasMode } from './reconstruct.ts';

/** Values per sample of {@link reconstructUncertainty}: inclination std (deg), heading-rate std (deg/s). */
export const UNCERTAINTY_STRIDE = 2;

/**
 * The uncertainty of every sample's 6d attitude, for the same samples as `reconstruct(time, gyro,
 * accel, { mode: '6d', bias })`: n × {@link UNCERTAINTY_STRIDE} values, the inclination's std in
 * degrees and the std of the bias about the vertical in deg/s (how fast heading may drift). `bias`
 * 'offline' (default) gives the smoothed reconstruction's. Throws a ReconstructError as
 * `reconstruct` does (a bad sample, wrong lengths, no accelerometer).
 */
export function reconstructUncertainty(time: Float64Array, gyro: Float64Array, accel: Float64Array, bias: BiasMode = 'offline'): Float64Array {
  coreMemory(); // throws with a clear message before loading
  try {
    return coreReconstructUncertainty(time, gyro, accel, '6d', bias);
  } catch (err) {
    throw toReconstructError(err);
  }
}

/** A run of samples whose uncertainty exceeds the limit: first and last index (inclusive), and its largest value. */
export interface UncertainStretch {
  from: number;
  to: number;
  peak: number;
}

/**
 * The stretches where `values[k * stride]` exceeds `limit`, in order. Stretches closer than
 * `join` samples are one (so a value that dips under the limit for a moment does not split it).
 */
export function uncertainStretches(values: ArrayLike<number>, limit: number, stride = 1, join = 0): UncertainStretch[] {
  const out: UncertainStretch[] = [];
  const n = Math.floor(values.length / stride);
  for (let k = 0; k < n; k++) {
    const v = values[k * stride]!;
    if (!(v > limit)) continue;
    const last = out[out.length - 1];
    if (last && k - last.to <= join + 1) {
      last.to = k;
      last.peak = Math.max(last.peak, v);
    } else {
      out.push({ from: k, to: k, peak: v });
    }
  }
  return out;
}
