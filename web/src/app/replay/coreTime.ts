// The device times the core is given: it wants them strictly increasing, and a session's clock can
// stand still or step back (a repeated stamp, a device restart), so each such step becomes 1 µs.
// Shared by the workers that hand a session's raw samples to the core.

/** The smallest time step given to the core, s. */
export const MIN_DT_S = 1e-6;

/** `t_s` with every step of at most MIN_DT_S (zero or backwards) replaced by MIN_DT_S. */
export function strictlyIncreasing(t_s: Float64Array): Float64Array {
  const n = t_s.length;
  const time = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const dt = i === 0 ? 0 : t_s[i] - t_s[i - 1];
    time[i] = i === 0 ? t_s[0] : time[i - 1] + (dt > MIN_DT_S ? dt : MIN_DT_S);
  }
  return time;
}
