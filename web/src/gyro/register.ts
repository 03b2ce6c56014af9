// Registration ("Change viewpoint"): the attitude seen from the sensor's axes at one instant.
// With E_ref the E123 at that instant, the display attitude is E = E_ref^T E(t) (both rotate
// sensor axes into the boot frame, so E_ref^T E(t) rotates them into the frame of E_ref's
// axes). E_ref itself maps to the identity. Pure arithmetic on 3x3 column-major arrays; the
// lead will move it onto the WASM core behind the same signature.

/**
 * out = ref^T · e, each a 3x3 matrix of 9 direction cosines, column-major (e1x e1y e1z e2x … e3z).
 * `out` may be `e` or `ref`. Allocates nothing.
 */
export function registerInto(ref: Float64Array, e: Float64Array, out: Float64Array): void {
  // column c of the result: the components of e's column c along ref's columns
  const r0 = ref[0], r1 = ref[1], r2 = ref[2], r3 = ref[3], r4 = ref[4], r5 = ref[5], r6 = ref[6], r7 = ref[7], r8 = ref[8];
  for (let c = 0; c < 9; c += 3) {
    const x = e[c], y = e[c + 1], z = e[c + 2];
    out[c] = r0 * x + r1 * y + r2 * z;
    out[c + 1] = r3 * x + r4 * y + r5 * z;
    out[c + 2] = r6 * x + r7 * y + r8 * z;
  }
}

/** Writes the identity (the boot frame: no registration) into `out`. */
export function identityInto(out: Float64Array): void {
  out.fill(0);
  out[0] = out[4] = out[8] = 1;
}
