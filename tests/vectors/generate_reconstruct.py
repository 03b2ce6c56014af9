#!/usr/bin/env python3
"""Writes tests/vectors/reconstruct.tsv: short gyro-only sample sequences and the E123 after them.

An independent implementation of the paper's update (Kai & Matsushita), written from the issue
and docs, sharing no code with core-wasm or web/src/gyro: plain Python floats, no numpy.
- E123 columns e1 e2 e3 are the sensor axes in the reference frame; the start is the identity.
- The rate of sample k applies over (t[k-1], t[k]]; the first sample is not integrated.
- An interval above GAP_MAX_S (0.5 s) holds the attitude (the sample is flagged as a gap).
- Each axis p is rotated about the reference-frame axis r = E w / |w| by theta = |w| dt, in the
  paper's own form: p' = (r.p) r + (p - (r.p) r) cos(theta) + (r x p) sin(theta).
- exact: math.sin and math.cos. one-sine: s = sin(theta), c = sqrt(1 - s^2) for theta <= 90 deg
  (the MCU's one-sine variant); a larger per-sample angle uses math.cos.
No bias and no re-orthonormalisation here (the implementations under test re-orthonormalise;
on these short runs that changes E by rounding only). The suites compare with tolerance 1e-12.
Run: python3 tests/vectors/generate_reconstruct.py (the suites only read the .tsv it writes).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
GAP_MAX_S = 0.5


def step(e, w, dt, variant):
    wn = math.sqrt(w[0] ** 2 + w[1] ** 2 + w[2] ** 2)
    if wn == 0.0:
        return e
    theta = wn * dt
    s = math.sin(theta)
    if variant == 'one-sine' and theta <= math.pi / 2:
        c = math.sqrt(max(0.0, 1.0 - s * s))
    else:
        c = math.cos(theta)
    # r = E w / |w|, with E's columns e[0..2]
    r = [sum(e[j][i] * w[j] for j in range(3)) / wn for i in range(3)]
    out = []
    for p in e:
        rp = sum(r[i] * p[i] for i in range(3))
        rx = [r[1] * p[2] - r[2] * p[1], r[2] * p[0] - r[0] * p[2], r[0] * p[1] - r[1] * p[0]]
        out.append([rp * r[i] + (p[i] - rp * r[i]) * c + rx[i] * s for i in range(3)])
    return out


def run(times, gyro, variant):
    e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    for k in range(1, len(times)):
        dt = times[k] - times[k - 1]
        if dt > GAP_MAX_S:
            continue
        e = step(e, gyro[3 * k:3 * k + 3], dt, variant)
    return [x for col in e for x in col]


def uniform(n, rate_hz, t0=0.0):
    return [t0 + k / rate_hz for k in range(n)]


def lcg(seed):
    """Deterministic numbers in [-0.5, 0.5) (no random module: the sequence is part of the file)."""
    x = seed
    while True:
        x = (x * 6364136223846793005 + 1442695040888963407) % (1 << 64)
        yield (x >> 11) / float(1 << 53) - 0.5


def cases():
    out = []
    n = 101
    t = uniform(n, 100.0)
    z1 = [0.0, 0.0, 1.0] * n
    for v in ('exact', 'one-sine'):
        out.append((v, t, z1, f'1 rad/s about z for 1 s at 100 Hz ({v}): a 1 rad turn about z, closed form cos/sin'))
    xy = [0.0] * 3 + [math.pi / 2 * 10, 0.0, 0.0] * 10 + [0.0, math.pi / 2 * 10, 0.0] * 10
    t21 = uniform(21, 100.0)
    out.append(('exact', t21, xy, '90 deg about x then 90 deg about y (body axes): the order of non-commuting turns matters'))
    g = lcg(12345)
    tj = [0.0]
    for _ in range(49):
        tj.append(tj[-1] + 0.01 * (1.0 + 0.5 * next(g)))
    rnd = [4.0 * next(g) for _ in range(3 * 50)]
    for v in ('exact', 'one-sine'):
        out.append((v, tj, rnd, f'random rates up to 2 rad/s per axis, jittered 5..15 ms timestamps ({v}): dt from the device time'))
    big = [0.0, 0.0, 0.0] + [30.0, -20.0, 10.0] * 7
    t8 = uniform(8, 100.0)
    for v in ('exact', 'one-sine'):
        out.append((v, t8, big, f'0.37 rad per step, above the 0.25 rad series threshold ({v}): the libm path'))
    huge = [0.0, 0.0, 0.0] + [0.0, 12.0, 9.0] * 4
    t5 = uniform(5, 5.0)
    for v in ('exact', 'one-sine'):
        out.append((v, t5, huge, f'3 rad per step (> 90 deg) at 5 Hz ({v}): one-sine falls back to the exact cosine'))
    th = [0.0, 0.0, 0.0, 24.9, 0.0, 0.0, 0.0, 25.1, 0.0, 0.0, 0.0, -25.0]
    t4 = uniform(4, 100.0)
    out.append(('exact', t4, th, 'theta 0.249, 0.251 and -0.25 rad: both sides of the series/libm switch agree'))
    gap_t = [0.0, 0.01, 0.02, 1.02, 1.03, 1.04]
    gap_w = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 50.0, 50.0, 50.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]
    out.append(('exact', gap_t, gap_w, 'a 1 s gap holds the attitude: the huge rate of the sample after it is not integrated'))
    out.append(('exact', uniform(10, 100.0), [0.0] * 30, 'zero rate everywhere: the identity stays exactly'))
    t_slow = uniform(6, 1.0 / 0.3)
    out.append(('exact', t_slow, [0.0, 0.0, 0.0] + [0.1, 0.2, -0.3] * 5, 'slow rate at 3.33 Hz: any sample rate'))
    return out


def fmt(xs):
    return ','.join(repr(float(x)) for x in xs)


def main():
    lines = [
        '# Gyro-only reconstruction: E123 after a short sample sequence (identity start, no bias).',
        '# Written by tests/vectors/generate_reconstruct.py (independent Python, plain floats); do not edit.',
        '# time_s: n device times (s); gyro_rad_s: 3n rates gx,gy,gz per sample (rad/s, sensor axes);',
        '# e123_end: 9 direction cosines after the last sample, column-major (e1x e1y e1z e2x .. e3z).',
        '# Tolerance in the suites: 1e-12 per element.',
        'rodrigues\ttime_s\tgyro_rad_s\te123_end\twhy',
    ]
    for variant, t, w, why in cases():
        assert len(w) == 3 * len(t)
        lines.append('\t'.join([variant, fmt(t), fmt(w), fmt(run(t, w, variant)), why]))
    with open(os.path.join(HERE, 'reconstruct.tsv'), 'w') as f:
        f.write('\n'.join(lines) + '\n')


if __name__ == '__main__':
    main()
