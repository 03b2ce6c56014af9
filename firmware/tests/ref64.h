/* The f64 rotation reference of the tests and the simavr harness: exact
 * (double) rotations that the fixed-point E123 is measured against. Every
 * matrix is 3x3 column-major, m[3*col + row], so the columns of an E123 are
 * e1 e2 e3. */
#ifndef PITATTO_TEST_REF64_H
#define PITATTO_TEST_REF64_H

/* m = I */
void ref64_identity(double m[9]);
/* out = a b (out must not alias a or b) */
void ref64_mul(const double a[9], const double b[9], double out[9]);
/* out = a^T b: the rotation from a to b (out must not alias a or b) */
void ref64_mul_at(const double a[9], const double b[9], double out[9]);
/* r = the exact rotation of rotation vector phi_rad (Rodrigues) */
void ref64_rodrigues(const double phi_rad[3], double r[9]);
/* r = the rotation of quaternion q (w x y z, any nonzero norm: normalised first) */
void ref64_from_quat(const double q[4], double r[9]);
/* the angle (rad, 0..pi) of a^T b */
double ref64_angle_rad(const double a[9], const double b[9]);

#endif
