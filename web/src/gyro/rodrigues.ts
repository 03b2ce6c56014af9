// The per-sample Rodrigues step in plain TypeScript: the parity oracle of the WASM core
// (core-wasm/src/attitude.rs) and the baseline of the throughput benchmark. Gyro only, no bias.
// Same rules as the core: the rate of sample k applies over (t[k-1], t[k]]; an interval above
// GAP_MAX_S holds the attitude; re-orthonormalise every ORTH_EVERY steps. sin/cos come from
// Math (the core uses a Taylor series below 0.25 rad: the two agree to rounding).

/** `'exact'`: sin and cos; `'one-sine'`: sin once, cos = sqrt(1 - sin²) (the MCU's variant, up to 90° per step). */
export type RodriguesVariant = 'exact' | 'one-sine';

/** An interval longer than this (s) is a gap: the attitude is held (the core's default `gap_max_s`). */
export const GAP_MAX_S = 0.5;
/** Re-orthonormalise every this many steps (as the core). */
export const ORTH_EVERY = 8;

const HALF_PI = Math.PI / 2;

/**
 * Rotates E123 `e` (9 direction cosines, column-major: e1 e2 e3 = sensor axes in the reference
 * frame) in place by θ = |w|·dt about the reference-frame axis E·w/|w|, for the sensor-frame
 * rate (wx, wy, wz) in rad/s over `dt` s (>= 0). Evaluated as E' = E·M with
 * M = c·I + B·w·wᵀ + A·[w]×, A = sin θ/|w|, B = (1 − cos θ)/|w|² (the paper's update in the
 * sensor frame). A zero rate leaves `e` unchanged. Does not re-orthonormalise. Allocates nothing.
 */
export function rodriguesStep(e: Float64Array, wx: number, wy: number, wz: number, dt: number, variant: RodriguesVariant): void {
  const w2 = wx * wx + wy * wy + wz * wz;
  if (w2 === 0) return;
  const wn = Math.sqrt(w2);
  const theta = wn * dt;
  const s = Math.sin(theta);
  let c: number;
  let oneC: number;
  if (variant === 'one-sine' && theta <= HALF_PI) {
    c = Math.sqrt(Math.max(0, 1 - s * s));
    oneC = c > 0 ? (s * s) / (1 + c) : 1 - c; // 1 - c without cancellation
  } else {
    c = Math.cos(theta);
    oneC = theta < 0.25 ? (s * s) / (1 + c) : 1 - c;
  }
  const a = s / wn;
  const b = oneC / w2;
  const bx = b * wx, by = b * wy, bz = b * wz;
  const ax = a * wx, ay = a * wy, az = a * wz;
  // columns of M
  const m00 = c + bx * wx, m10 = bx * wy + az, m20 = bx * wz - ay;
  const m01 = bx * wy - az, m11 = c + by * wy, m21 = by * wz + ax;
  const m02 = bx * wz + ay, m12 = by * wz - ax, m22 = c + bz * wz;
  for (let i = 0; i < 3; i++) {
    const e0 = e[i]!, e1 = e[3 + i]!, e2 = e[6 + i]!;
    e[i] = e0 * m00 + e1 * m10 + e2 * m20;
    e[3 + i] = e0 * m01 + e1 * m11 + e2 * m21;
    e[6 + i] = e0 * m02 + e1 * m12 + e2 * m22;
  }
}

/**
 * Re-orthonormalises E123 `e` in place: shares the e1·e2 error between e1 and e2, rebuilds
 * e3 = e1 × e2, then rescales each column by (3 − |v|²)/2 (as the core). Allocates nothing.
 */
export function orthonormalise(e: Float64Array): void {
  const h = 0.5 * (e[0]! * e[3]! + e[1]! * e[4]! + e[2]! * e[5]!);
  const a0 = e[0]! - h * e[3]!, a1 = e[1]! - h * e[4]!, a2 = e[2]! - h * e[5]!;
  const b0 = e[3]! - h * e[0]!, b1 = e[4]! - h * e[1]!, b2 = e[5]! - h * e[2]!;
  const c0 = a1 * b2 - a2 * b1, c1 = a2 * b0 - a0 * b2, c2 = a0 * b1 - a1 * b0;
  const fa = 0.5 * (3 - (a0 * a0 + a1 * a1 + a2 * a2));
  const fb = 0.5 * (3 - (b0 * b0 + b1 * b1 + b2 * b2));
  const fc = 0.5 * (3 - (c0 * c0 + c1 * c1 + c2 * c2));
  e[0] = a0 * fa; e[1] = a1 * fa; e[2] = a2 * fa;
  e[3] = b0 * fb; e[4] = b1 * fb; e[5] = b2 * fb;
  e[6] = c0 * fc; e[7] = c1 * fc; e[8] = c2 * fc;
}

/**
 * Gyro-only integration of a whole recording from the identity, no bias: `time` n device times
 * (s, strictly increasing: not checked here, the core checks), `gyro` 3n rates (rad/s,
 * interleaved). Writes every sample's E123 (9 per sample, column-major) into `out` when given
 * (length >= 9n) and returns the last attitude in `target` (9 values). Allocates nothing.
 */
export function integrateGyro(
  time: Float64Array,
  gyro: Float64Array,
  variant: RodriguesVariant,
  target: Float64Array,
  out?: Float64Array,
): Float64Array {
  target.fill(0);
  target[0] = target[4] = target[8] = 1;
  let since = 0;
  for (let k = 0; k < time.length; k++) {
    if (k > 0) {
      const dt = time[k]! - time[k - 1]!;
      if (dt <= GAP_MAX_S && dt > 0) {
        rodriguesStep(target, gyro[3 * k]!, gyro[3 * k + 1]!, gyro[3 * k + 2]!, dt, variant);
        if (++since >= ORTH_EVERY) {
          since = 0;
          orthonormalise(target);
        }
      }
    }
    if (out) out.set(target, 9 * k);
  }
  return target;
}
