// Quaternion <-> E123 and slerp on plain arrays at an offset, writing into the caller's array
// (no allocation). Quaternions are Hamilton w x y z, sensor to frame, the same as the core's
// records (reconstruct.ts RECORD_QUAT); E123 is column-major e1 e2 e3, so R(r, c) = e[3c + r].

type Num = { [i: number]: number; readonly length: number };

/** Unit quaternion (w >= 0) of the rotation whose E123 is e[eo..eo+9], into q[qo..qo+4] (Shepperd's method). */
export function quatFromE123Into(q: Num, qo: number, e: ArrayLike<number>, eo = 0): void {
  const m00 = e[eo]!, m10 = e[eo + 1]!, m20 = e[eo + 2]!;
  const m01 = e[eo + 3]!, m11 = e[eo + 4]!, m21 = e[eo + 5]!;
  const m02 = e[eo + 6]!, m12 = e[eo + 7]!, m22 = e[eo + 8]!;
  const tr = m00 + m11 + m22;
  let w: number, x: number, y: number, z: number;
  // pivot on the largest of w, x, y, z for accuracy near 180 degrees
  if (tr >= m00 && tr >= m11 && tr >= m22) {
    const s = 2 * Math.sqrt(Math.max(0, 1 + tr));
    w = s / 4; x = (m21 - m12) / s; y = (m02 - m20) / s; z = (m10 - m01) / s;
  } else if (m00 >= m11 && m00 >= m22) {
    const s = 2 * Math.sqrt(Math.max(0, 1 + m00 - m11 - m22));
    w = (m21 - m12) / s; x = s / 4; y = (m01 + m10) / s; z = (m02 + m20) / s;
  } else if (m11 >= m22) {
    const s = 2 * Math.sqrt(Math.max(0, 1 + m11 - m00 - m22));
    w = (m02 - m20) / s; x = (m01 + m10) / s; y = s / 4; z = (m12 + m21) / s;
  } else {
    const s = 2 * Math.sqrt(Math.max(0, 1 + m22 - m00 - m11));
    w = (m10 - m01) / s; x = (m02 + m20) / s; y = (m12 + m21) / s; z = s / 4;
  }
  const n = Math.hypot(w, x, y, z);
  const sign = w < 0 ? -1 : 1;
  q[qo] = (sign * w) / n; q[qo + 1] = (sign * x) / n; q[qo + 2] = (sign * y) / n; q[qo + 3] = (sign * z) / n;
}

/** E123 (column-major) of the unit quaternion q[qo..qo+4], into e[eo..eo+9]. */
export function e123FromQuatInto(e: Num, eo: number, q: ArrayLike<number>, qo = 0): void {
  const w = q[qo]!, x = q[qo + 1]!, y = q[qo + 2]!, z = q[qo + 3]!;
  e[eo] = 1 - 2 * (y * y + z * z); e[eo + 1] = 2 * (x * y + w * z); e[eo + 2] = 2 * (x * z - w * y);
  e[eo + 3] = 2 * (x * y - w * z); e[eo + 4] = 1 - 2 * (x * x + z * z); e[eo + 5] = 2 * (y * z + w * x);
  e[eo + 6] = 2 * (x * z + w * y); e[eo + 7] = 2 * (y * z - w * x); e[eo + 8] = 1 - 2 * (x * x + y * y);
}

/** Rotation angle in rad between quaternions a[ao..] and b[bo..] (either sign; each normalised first). */
export function quatAngle(a: ArrayLike<number>, ao: number, b: ArrayLike<number>, bo: number): number {
  const na = Math.hypot(a[ao]!, a[ao + 1]!, a[ao + 2]!, a[ao + 3]!);
  const nb = Math.hypot(b[bo]!, b[bo + 1]!, b[bo + 2]!, b[bo + 3]!);
  const dot = a[ao]! * b[bo]! + a[ao + 1]! * b[bo + 1]! + a[ao + 2]! * b[bo + 2]! + a[ao + 3]! * b[bo + 3]!;
  const sb = dot < 0 ? -1 / nb : 1 / nb;
  let diff = 0, sum = 0;
  for (let k = 0; k < 4; k++) {
    const x = a[ao + k]! / na, y = b[bo + k]! * sb;
    diff += (x - y) * (x - y);
    sum += (x + y) * (x + y);
  }
  // |a - b| = 2 sin(phi/2), |a + b| = 2 cos(phi/2) for the angle phi between them on the 3-sphere,
  // and the rotation angle is 2 phi: accurate at small angles, where 2 acos(a.b) is not
  return 4 * Math.atan2(Math.sqrt(diff), Math.sqrt(sum));
}

/** Shortest-path slerp of unit quaternions a[ao..] and b[bo..] at u in [0, 1], into out[oo..] (w >= 0). */
export function slerpInto(out: Num, oo: number, a: ArrayLike<number>, ao: number, b: ArrayLike<number>, bo: number, u: number): void {
  let bw = b[bo]!, bx = b[bo + 1]!, by = b[bo + 2]!, bz = b[bo + 3]!;
  const aw = a[ao]!, ax = a[ao + 1]!, ay = a[ao + 2]!, az = a[ao + 3]!;
  let d = aw * bw + ax * bx + ay * by + az * bz;
  if (d < 0) { d = -d; bw = -bw; bx = -bx; by = -by; bz = -bz; }
  let ka: number, kb: number;
  if (d > 0.9995) {
    ka = 1 - u; kb = u; // nearly equal: lerp, normalised below
  } else {
    const th = Math.acos(d);
    const s = Math.sin(th);
    ka = Math.sin((1 - u) * th) / s; kb = Math.sin(u * th) / s;
  }
  let w = ka * aw + kb * bw, x = ka * ax + kb * bx, y = ka * ay + kb * by, z = ka * az + kb * bz;
  const n = Math.hypot(w, x, y, z) * (w < 0 ? -1 : 1);
  w /= n; x /= n; y /= n; z /= n;
  out[oo] = w; out[oo + 1] = x; out[oo + 2] = y; out[oo + 3] = z;
}
