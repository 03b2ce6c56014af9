// registerInto: the display attitude after "Change viewpoint" is E_ref^T E(t).
import { describe, expect, it } from 'vitest';
import { identityInto, registerInto } from '../index.ts';

/** Column-major rotation about a unit axis by angle (Rodrigues). */
function rot(axis: [number, number, number], angle_rad: number): Float64Array {
  const [x, y, z] = axis;
  const c = Math.cos(angle_rad), s = Math.sin(angle_rad), k = 1 - c;
  // rows of R, then stored by column
  const r = [
    [c + x * x * k, x * y * k - z * s, x * z * k + y * s],
    [y * x * k + z * s, c + y * y * k, y * z * k - x * s],
    [z * x * k - y * s, z * y * k + x * s, c + z * z * k],
  ];
  const out = new Float64Array(9);
  for (let col = 0; col < 3; col++) for (let row = 0; row < 3; row++) out[col * 3 + row] = r[row][col];
  return out;
}

function mul(a: Float64Array, b: Float64Array): Float64Array {
  const out = new Float64Array(9);
  for (let col = 0; col < 3; col++) for (let row = 0; row < 3; row++) {
    let v = 0;
    for (let k = 0; k < 3; k++) v += a[k * 3 + row] * b[col * 3 + k];
    out[col * 3 + row] = v;
  }
  return out;
}

const ident = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);
const standing = new Float64Array([0, 0, 1, 1, 0, 0, 0, 1, 0]); // e1 = z, e2 = x, e3 = y (the sim standing)
const A = rot([0.48, 0.6, 0.64], 1.1);
const B = rot([0, 0, 1], -0.7);

function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let d = 0;
  for (let i = 0; i < 9; i++) d = Math.max(d, Math.abs(a[i] - b[i]));
  return d;
}

describe('registerInto(ref, e, out) = ref^T e', () => {
  // (why, ref, e, expected)
  const cases: [string, Float64Array, Float64Array, Float64Array][] = [
    ['registering at this instant shows the identity', A, A, ident],
    ['the standing sensor registered on itself is the identity too', standing, standing, ident],
    ['no registration (ref = I) leaves E as it is', ident, A, A],
    ['a turn B made after registering at A reads as A^T B A: the turn seen in the axes of A', A, mul(B, A), mul(mul(rot([0.48, 0.6, 0.64], -1.1), B), A)],
    ['column-major order: the transpose of ref, not ref itself', standing, ident, new Float64Array([0, 1, 0, 0, 0, 1, 1, 0, 0])],
  ];
  it.each(cases)('%s', (_why, ref, e, expected) => {
    const out = new Float64Array(9);
    registerInto(ref, e, out);
    expect(maxDiff(out, expected)).toBeLessThan(1e-12);
  });

  it('writes in place when out is e or ref (the page reuses one array)', () => {
    const e = mul(B, A);
    const want = new Float64Array(9);
    registerInto(A, e, want);
    const intoE = e.slice();
    registerInto(A, intoE, intoE);
    expect(maxDiff(intoE, want)).toBe(0);
    const intoRef = A.slice();
    registerInto(intoRef, e, intoRef);
    expect(maxDiff(intoRef, want)).toBe(0);
  });

  it('identityInto writes I over anything', () => {
    const out = A.slice();
    identityInto(out);
    expect(Array.from(out)).toEqual(Array.from(ident));
  });
});
