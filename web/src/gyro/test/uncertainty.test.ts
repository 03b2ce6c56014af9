// The attitude's uncertainty through the WASM core (gyro/uncertainty.ts) and the stretches of it
// over a limit that the replay marks. The figure's own behaviour is core-wasm/tests/uncertainty.rs's.
import { describe, expect, it } from 'vitest';
import { loadCoreSync, ReconstructError, reconstructUncertainty, uncertainStretches, UNCERTAINTY_STRIDE } from '../index.ts';
import { wasmBytes } from './helpers.ts';

loadCoreSync(wasmBytes());

describe('uncertainStretches', () => {
  // (values, limit, join, expected [from, to, peak], why)
  const rows: [number[], number, number, [number, number, number][], string][] = [
    [[1, 1, 1], 2, 0, [], 'nothing over the limit: no stretch'],
    [[1, 3, 4, 1], 2, 0, [[1, 2, 4]], 'one run over the limit, with its peak'],
    [[3, 1, 3], 2, 0, [[0, 0, 3], [2, 2, 3]], 'a dip under the limit splits without join'],
    [[3, 1, 3], 2, 1, [[0, 2, 3]], 'a dip of one sample is joined with join 1'],
    [[3, 1, 1, 3], 2, 1, [[0, 0, 3], [3, 3, 3]], 'a dip of two samples is not joined with join 1'],
    [[2, 2.5], 2, 0, [[1, 1, 2.5]], 'at the limit is not over it'],
    [[NaN, 5], 2, 0, [[1, 1, 5]], 'NaN is never over the limit'],
  ];
  for (const [values, limit, join, expected, why] of rows) {
    it(why, () => {
      const got = uncertainStretches(values, limit, 1, join).map((s) => [s.from, s.to, s.peak]);
      expect(got).toEqual(expected);
    });
  }

  it('reads every stride-th value (the core gives two per sample)', () => {
    const u = Float64Array.from([1, 9, 3, 9, 1, 9]);
    expect(uncertainStretches(u, 2, UNCERTAINTY_STRIDE)).toEqual([{ from: 1, to: 1, peak: 3 }]);
  });
});

/** Still 3 s, then turning; a 2 s gap before sample `gapAt` (none if < 0). 100 Hz. */
function recording(gapAt: number, n = 2000) {
  const t = new Float64Array(n), g = new Float64Array(3 * n), a = new Float64Array(3 * n);
  for (let k = 0; k < n; k++) {
    t[k] = k * 0.01 + (gapAt >= 0 && k >= gapAt ? 2 : 0);
    const moving = t[k]! > 3;
    g.set(moving ? [Math.sin(t[k]!), 0.8 * Math.cos(0.7 * t[k]!), 0.5] : [0.002, -0.001, 0.003], 3 * k);
    a.set([0.1, 0.2, 9.8], 3 * k);
  }
  return { t, g, a };
}

describe('reconstructUncertainty (WASM)', () => {
  it('gives two finite, positive values per sample, online and offline', () => {
    const { t, g, a } = recording(-1);
    for (const bias of ['auto', 'offline'] as const) {
      const u = reconstructUncertainty(t, g, a, bias);
      expect(u.length, bias).toBe(UNCERTAINTY_STRIDE * t.length);
      expect(u.every((v) => Number.isFinite(v) && v > 0), `${bias}: finite, positive`).toBe(true);
    }
  });

  // (bias, factor, why): sample 1000, just after a 2 s gap, against 999 just before it
  const gapRows: ['auto' | 'offline', number, string][] = [
    ['auto', 5, 'online: the attitude is the one held across the gap until the next update'],
    ['offline', 2, 'offline: the forward estimate after the gap starts anew (the backward pass averages it)'],
  ];
  for (const [bias, factor, why] of gapRows) {
    it(why, () => {
      const { t, g, a } = recording(1000);
      const u = reconstructUncertainty(t, g, a, bias);
      expect(u[1000 * UNCERTAINTY_STRIDE]!).toBeGreaterThan(factor * u[999 * UNCERTAINTY_STRIDE]!);
    });
  }

  // (spoil, index or null, pattern, why)
  const bad: [(t: Float64Array, g: Float64Array, a: Float64Array) => Float64Array | null, number | null, RegExp, string][] = [
    (() => [(_t: Float64Array, g: Float64Array) => { g[3 * 7] = NaN; return null; }, 7, /gx is not a finite number/, 'a NaN is named with its sample'])(),
    (() => [() => new Float64Array(0), null, /6d needs the accelerometer/, 'no accelerometer: 6d cannot say'])(),
  ] as never;
  for (const [spoil, index, pattern, why] of bad) {
    it(why, () => {
      const { t, g, a } = recording(-1);
      const accel = spoil(t, g, a) ?? a;
      let err: unknown = null;
      try {
        reconstructUncertainty(t, g, accel);
      } catch (e) {
        err = e;
      }
      expect(err).toBeInstanceOf(ReconstructError);
      expect((err as ReconstructError).index).toBe(index);
      expect((err as ReconstructError).problem).toMatch(pattern);
    });
  }
});
