import { describe, expect, it } from 'vitest';
import { MIN_DT_S, strictlyIncreasing } from './coreTime.ts';

describe('strictlyIncreasing', () => {
  const cases: { why: string; t: number[]; want: number[] }[] = [
    { why: 'an increasing clock is kept as it is', t: [5, 5.01, 5.02], want: [5, 5.01, 5.02] },
    { why: 'a repeated stamp becomes a 1 µs step, and the steps after it are kept', t: [1, 1, 1.01], want: [1, 1 + MIN_DT_S, 1.01 + MIN_DT_S] },
    { why: 'a step back (a device restart) becomes a 1 µs step, and the steps after it are kept', t: [2, 2.01, 0.5, 0.51], want: [2, 2.01, 2.01 + MIN_DT_S, 2.02 + MIN_DT_S] },
    { why: 'one sample and none', t: [3], want: [3] },
  ];
  it.each(cases)('$why', ({ t, want }) => {
    const got = Array.from(strictlyIncreasing(Float64Array.from(t)));
    expect(got).toHaveLength(want.length);
    got.forEach((v, i) => expect(v).toBeCloseTo(want[i], 9));
  });
});
