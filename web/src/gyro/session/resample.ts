// Quaternion series onto a uniform time grid by slerp: share links carry motion at a fixed rate
// (100 Hz by default) so their times cost a few bytes rather than one per sample. Grid times
// are whole microseconds t0 + k * period_us; grid points inside a gap (input samples further
// apart than gapMax_s) are left out rather than invented, so a gap stays a gap.
import { slerpInto } from './quat.ts';

/** A uniform-in-time quaternion series: t_s (n), quat (4n, w x y z, w >= 0). */
export interface QuatSeries {
  t_s: Float64Array;
  quat: Float32Array;
}

/** Input samples further apart than this (s) are a gap: no grid point is made inside one. */
export const RESAMPLE_GAP_S = 0.5;

/**
 * Resamples (t_s, quat) at rate_hz from the first sample's time (rounded to 1 µs) to the last.
 * Preconditions: t_s non-decreasing and finite, quat 4n unit quaternions; rate_hz in (0, 1e6].
 */
export function resampleQuat(t_s: ArrayLike<number>, quat: ArrayLike<number>, rate_hz: number, gapMax_s = RESAMPLE_GAP_S): QuatSeries {
  const n = t_s.length;
  if (n === 0) return { t_s: new Float64Array(0), quat: new Float32Array(0) };
  const period_us = Math.max(1, Math.round(1e6 / rate_hz));
  const t0_us = Math.round(t_s[0]! * 1e6);
  const last = t_s[n - 1]!;
  const max = Math.floor((Math.round(last * 1e6) - t0_us) / period_us) + 1;
  const outT = new Float64Array(max);
  const outQ = new Float32Array(4 * max);
  let m = 0;
  let j = 0; // t_s[j] <= t < t_s[j + 1]
  for (let k = 0; k < max; k++) {
    const t = (t0_us + k * period_us) / 1e6;
    while (j + 1 < n && t_s[j + 1]! <= t) j++;
    if (j + 1 >= n) {
      if (t - t_s[n - 1]! > 1e-9) break;
      outT[m] = t;
      slerpInto(outQ, 4 * m, quat, 4 * (n - 1), quat, 4 * (n - 1), 0);
      m++;
      continue;
    }
    const ta = t_s[j]!, tb = t_s[j + 1]!;
    if (tb - ta > gapMax_s && t > ta + 1e-9) continue; // inside a gap
    const u = tb > ta ? Math.min(1, Math.max(0, (t - ta) / (tb - ta))) : 0;
    outT[m] = t;
    slerpInto(outQ, 4 * m, quat, 4 * j, quat, 4 * (j + 1), u);
    m++;
  }
  return { t_s: outT.slice(0, m), quat: outQ.slice(0, 4 * m) };
}
