// Reconstruction through the WASM core (batch, streaming, registration) and the plain-TS step,
// on the shared vectors (tests/vectors/reconstruct.tsv, from an independent Python implementation).
import { describe, expect, it } from 'vitest';
import {
  AttitudeStream, integrateGyro, loadCoreSync, reconFlags, reconstruct, ReconstructError, RECORD_FLAGS, RECORD_QUAT,
  RECORD_STRIDE, registerAt, relativeAttitude, indexAtTime, STREAM_SAMPLE_STRIDE, type RodriguesVariant,
} from '../index.ts';
import { vectors, wasmBytes } from './helpers.ts';

const TOL = 1e-12;
const floats = (s: string) => Float64Array.from(s.split(','), Number);

loadCoreSync(wasmBytes()); // at collection: some describe blocks reconstruct their fixtures

/** Largest |a_i - b_i| over the first `n` values. */
function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>, n = 9): number {
  let d = 0;
  for (let i = 0; i < n; i++) d = Math.max(d, Math.abs(a[i]! - b[i]!));
  return d;
}

/** a·b of two 3x3 column-major matrices. */
function mul(a: ArrayLike<number>, b: ArrayLike<number>): number[] {
  const out: number[] = [];
  for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) out.push(a[r]! * b[3 * c]! + a[3 + r]! * b[3 * c + 1]! + a[6 + r]! * b[3 * c + 2]!);
  return out;
}

function transpose(a: ArrayLike<number>): number[] {
  return [a[0]!, a[3]!, a[6]!, a[1]!, a[4]!, a[7]!, a[2]!, a[5]!, a[8]!];
}

const IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];

describe('shared vectors: TS, WASM batch and WASM stream agree with the Python oracle', () => {
  for (const row of vectors('reconstruct.tsv')) {
    it(`line ${row.line}: ${row.why}`, () => {
      const variant = row.rodrigues as RodriguesVariant;
      const t = floats(row.time_s!);
      const w = floats(row.gyro_rad_s!);
      const want = floats(row.e123_end!);
      const n = t.length;
      // plain TS
      const ts = integrateGyro(t, w, variant, new Float64Array(9));
      expect(maxDiff(ts, want), 'plain-TS step').toBeLessThanOrEqual(TOL);
      // WASM batch (registered at sample 0, which is the identity in gyro mode)
      const rec = reconstruct(t, w, null, { mode: 'gyro', bias: 'none', rodrigues: variant });
      expect(rec.length).toBe(n * RECORD_STRIDE);
      expect(maxDiff(rec.subarray((n - 1) * RECORD_STRIDE), want), 'WASM batch').toBeLessThanOrEqual(TOL);
      // WASM stream
      const s = new AttitudeStream({ mode: 'gyro', bias: 'none', rodrigues: variant, capacity: n });
      try {
        const input = s.input;
        for (let k = 0; k < n; k++) {
          input.set([t[k]!, w[3 * k]!, w[3 * k + 1]!, w[3 * k + 2]!, 0, 0, 0], k * STREAM_SAMPLE_STRIDE);
        }
        s.step(n);
        expect(maxDiff(s.output.subarray((n - 1) * 9), want), 'WASM stream').toBeLessThanOrEqual(TOL);
        expect(s.count).toBe(n);
      } finally {
        s.dispose();
      }
    });
  }
});

/** A 20 s gyro+accel recording: rest, a tumble, rest; a constant bias. */
function recording(n = 2000, dt = 0.01) {
  const t = new Float64Array(n), g = new Float64Array(3 * n), a = new Float64Array(3 * n);
  for (let k = 0; k < n; k++) {
    t[k] = k * dt;
    const moving = t[k]! > 5 && t[k]! < 15;
    g.set(moving ? [Math.sin(t[k]!), 0.8 * Math.cos(0.7 * t[k]!), 0.5] : [0.002, -0.001, 0.003], 3 * k);
    a.set([0.1, 0.2, 9.8], 3 * k);
  }
  return { t, g, a };
}

describe('reconstruct (WASM batch)', () => {
  const { t, g, a } = recording();

  it('record 0 is the identity with quaternion (1,0,0,0) and the first flag, in every mode', () => {
    for (const mode of ['gyro', '6d'] as const) {
      for (const bias of ['none', 'start', 'auto', 'offline'] as const) {
        const rec = reconstruct(t, g, a, { mode, bias });
        expect(maxDiff(rec, IDENTITY), `${mode}/${bias}: E123`).toBeLessThanOrEqual(1e-15);
        expect(Array.from(rec.subarray(RECORD_QUAT, RECORD_QUAT + 4)), `${mode}/${bias}: quat`).toEqual([1, 0, 0, 0]);
        expect(rec[RECORD_FLAGS]! & reconFlags.first, `${mode}/${bias}: first flag`).toBe(reconFlags.first);
      }
    }
  });

  it('the quaternion is the E123 of the same record (w >= 0)', () => {
    const rec = reconstruct(t, g, a, { mode: '6d' });
    for (const k of [1, 700, 1999]) {
      const r = rec.subarray(k * RECORD_STRIDE, (k + 1) * RECORD_STRIDE);
      const [w, x, y, z] = [r[9]!, r[10]!, r[11]!, r[12]!];
      const fromQ = [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
        2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
        2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)];
      expect(maxDiff(r, fromQ), `record ${k}`).toBeLessThanOrEqual(1e-12);
      expect(w).toBeGreaterThanOrEqual(0);
    }
  });

  it('rest flags are set at rest and clear in motion', () => {
    const rec = reconstruct(t, g, a, { bias: 'auto' });
    expect(rec[300 * RECORD_STRIDE + RECORD_FLAGS]! & reconFlags.rest, 'at 3 s, quiet for 3 s').toBe(reconFlags.rest);
    expect(rec[1000 * RECORD_STRIDE + RECORD_FLAGS]! & reconFlags.rest, 'at 10 s, moving').toBe(0);
  });

  // (input change, expected index or null, message pattern, why)
  const bad: [string, (t: Float64Array, g: Float64Array, a: Float64Array) => Float64Array | null, number | null, RegExp, string][] = [
    ['NaN gyro', (_t, g) => { g[3 * 7 + 1] = NaN; return null; }, 7, /gy is not a finite number/, 'NaN is named with its sample'],
    ['Inf accel', (_t, _g, a) => { a[3 * 9 + 2] = Infinity; return null; }, 9, /az is not a finite number/, 'Inf is named with its sample'],
    ['time backwards', (t) => { t[5] = t[3]!; return null; }, 5, /does not increase/, 'time going backwards is refused'],
    ['time repeats', (t) => { t[6] = t[5]!; return null; }, 6, /does not increase/, 'a repeated time is refused'],
    ['short gyro', (_t, g) => g.subarray(0, g.length - 1), null, /gyro has/, 'a column of the wrong length is a call error'],
  ];
  for (const [name, spoil, index, pattern, why] of bad) {
    it(`refuses ${name}: ${why}`, () => {
      const c = recording(20);
      const g2 = spoil(c.t, c.g, c.a) ?? c.g;
      let caught: unknown;
      try {
        reconstruct(c.t, g2, c.a, { bias: 'offline' });
      } catch (err) {
        caught = err;
      }
      expect(caught).toBeInstanceOf(ReconstructError);
      expect((caught as ReconstructError).index).toBe(index);
      expect((caught as ReconstructError).problem).toMatch(pattern);
    });
  }

  it('refuses 6d without an accelerometer and unknown names', () => {
    expect(() => reconstruct(t, g, null, { mode: '6d' })).toThrow(/needs the accelerometer/);
    expect(() => reconstruct(t, g, a, { bias: 'sometimes' as never })).toThrow(/unknown bias 'sometimes'/);
  });

  it('a huge gap holds the attitude and is flagged', () => {
    const c = recording(200);
    for (let k = 100; k < 200; k++) c.t[k] = c.t[k]! + 60; // one minute missing before sample 100
    c.g.set([50, 50, 50], 300); // a wild rate on the sample after the gap: not integrated
    const rec = reconstruct(c.t, c.g, c.a, { bias: 'none' });
    expect(rec[100 * RECORD_STRIDE + RECORD_FLAGS]! & reconFlags.gap).toBe(reconFlags.gap);
    expect(maxDiff(rec.subarray(100 * RECORD_STRIDE), rec.subarray(99 * RECORD_STRIDE))).toBe(0);
  });
});

describe('registration', () => {
  const { t, g, a } = recording();
  const rec = reconstruct(t, g, a, { bias: 'auto' });

  it('registering at k makes k the identity and equals E_kᵀ·E', () => {
    const reg = registerAt(rec, 900);
    expect(maxDiff(reg.subarray(900 * RECORD_STRIDE), IDENTITY)).toBeLessThanOrEqual(1e-15);
    const ek = rec.subarray(900 * RECORD_STRIDE);
    const e = rec.subarray(1500 * RECORD_STRIDE);
    expect(maxDiff(reg.subarray(1500 * RECORD_STRIDE), mul(transpose(ek), e))).toBeLessThanOrEqual(1e-14);
  });

  it('registering twice equals registering once at the later instant', () => {
    const once = registerAt(rec, 1200);
    const twice = registerAt(registerAt(rec, 600), 1200);
    let d = 0;
    for (let k = 0; k < t.length; k++) d = Math.max(d, maxDiff(once.subarray(k * RECORD_STRIDE), twice.subarray(k * RECORD_STRIDE)));
    expect(d).toBeLessThanOrEqual(1e-13);
  });

  it('relative attitude i→j is E_iᵀ·E_j, and works on plain stride-9 series', () => {
    const rel = relativeAttitude(rec, 300, 1700);
    expect(maxDiff(rel, mul(transpose(rec.subarray(300 * RECORD_STRIDE)), rec.subarray(1700 * RECORD_STRIDE)))).toBeLessThanOrEqual(1e-14);
    const plain = new Float64Array(9 * t.length);
    for (let k = 0; k < t.length; k++) plain.set(rec.subarray(k * RECORD_STRIDE, k * RECORD_STRIDE + 9), 9 * k);
    expect(maxDiff(relativeAttitude(plain, 300, 1700, 9), rel, 13)).toBe(0);
  });

  it('refuses an index outside the series and a ragged stride', () => {
    expect(() => registerAt(rec, t.length)).toThrow(/outside the series/);
    expect(() => relativeAttitude(rec.subarray(1), 0, 1)).toThrow(/whole number of records/);
  });

  it('indexAtTime finds the last sample at or before t', () => {
    expect([indexAtTime(t, -1), indexAtTime(t, 0), indexAtTime(t, 0.015), indexAtTime(t, 1e9)]).toEqual([0, 0, 1, t.length - 1]);
  });
});

describe('AttitudeStream', () => {
  it('100 + 100 samples equal 200, and equal the batch before registration (gyro mode starts at identity)', () => {
    const { t, g, a } = recording(200);
    const s = new AttitudeStream({ bias: 'auto', capacity: 100 });
    const streamed = new Float64Array(9 * 200);
    try {
      for (const start of [0, 100]) {
        for (let k = 0; k < 100; k++) {
          const j = start + k;
          s.input.set([t[j]!, g[3 * j]!, g[3 * j + 1]!, g[3 * j + 2]!, a[3 * j]!, a[3 * j + 1]!, a[3 * j + 2]!], k * STREAM_SAMPLE_STRIDE);
        }
        s.step(100);
        streamed.set(s.output.subarray(0, 900), 9 * start);
      }
    } finally {
      s.dispose();
    }
    const batch = reconstruct(t, g, a, { bias: 'auto' });
    for (let k = 0; k < 200; k++) expect(maxDiff(streamed.subarray(9 * k), batch.subarray(k * RECORD_STRIDE)), `sample ${k}`).toBe(0);
  });

  it('a bad sample is refused with its stream index; dispose is idempotent and final', () => {
    const s = new AttitudeStream({ capacity: 4 });
    s.input.set([0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0, 0, 0.005, 0, 0, 0, 0, 0, 0]);
    expect(() => s.step(3)).toThrow(/sample 2: time 0.005 s does not increase/);
    expect(s.count).toBe(2);
    expect(() => s.step(5)).toThrow(/exceeds the capacity/);
    s.dispose();
    s.dispose();
    expect(() => s.step(1)).toThrow(/disposed/);
  });

  it('refuses offline bias (batch only)', () => {
    expect(() => new AttitudeStream({ bias: 'offline' as never })).toThrow(/whole recording/);
  });
});
