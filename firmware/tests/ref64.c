/* f64 rotation reference (see ref64.h). */
#include <math.h>

#include "ref64.h"

void ref64_identity(double m[9])
{
    int i;
    for (i = 0; i < 9; i++) {
        m[i] = (i % 4 == 0) ? 1.0 : 0.0;
    }
}

void ref64_mul(const double a[9], const double b[9], double out[9])
{
    int r, c, k;
    for (c = 0; c < 3; c++) {
        for (r = 0; r < 3; r++) {
            double s = 0.0;
            for (k = 0; k < 3; k++) {
                s += a[3 * k + r] * b[3 * c + k];
            }
            out[3 * c + r] = s;
        }
    }
}

void ref64_mul_at(const double a[9], const double b[9], double out[9])
{
    int r, c, k;
    for (c = 0; c < 3; c++) {
        for (r = 0; r < 3; r++) {
            double s = 0.0;
            for (k = 0; k < 3; k++) {
                s += a[3 * r + k] * b[3 * c + k];
            }
            out[3 * c + r] = s;
        }
    }
}

void ref64_rodrigues(const double phi[3], double r[9])
{
    const double th2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
    double a = 1.0, b = 0.5, k[9], k2[9];
    int i;
    if (th2 > 0.0) {
        /* R = I + sin(th)/th [phi]x + (1 - cos th)/th^2 [phi]x^2, the latter as 2 sin^2(th/2) */
        const double th = sqrt(th2), sh = sin(th / 2.0);
        a = sin(th) / th;
        b = 2.0 * sh * sh / th2;
    }
    /* [phi]x */
    k[0] = 0.0, k[1] = phi[2], k[2] = -phi[1];
    k[3] = -phi[2], k[4] = 0.0, k[5] = phi[0];
    k[6] = phi[1], k[7] = -phi[0], k[8] = 0.0;
    ref64_mul(k, k, k2);
    for (i = 0; i < 9; i++) {
        r[i] = ((i % 4 == 0) ? 1.0 : 0.0) + a * k[i] + b * k2[i];
    }
}

void ref64_from_quat(const double q[4], double r[9])
{
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
    r[0] = 1 - 2 * (y * y + z * z), r[3] = 2 * (x * y - w * z), r[6] = 2 * (x * z + w * y);
    r[1] = 2 * (x * y + w * z), r[4] = 1 - 2 * (x * x + z * z), r[7] = 2 * (y * z - w * x);
    r[2] = 2 * (x * z - w * y), r[5] = 2 * (y * z + w * x), r[8] = 1 - 2 * (x * x + y * y);
}

double ref64_angle_rad(const double a[9], const double b[9])
{
    double m[9], s[3];
    ref64_mul_at(a, b, m);
    /* the axis part from the skew half (well conditioned near 0), the cosine from the trace */
    s[0] = (m[5] - m[7]) / 2.0;
    s[1] = (m[6] - m[2]) / 2.0;
    s[2] = (m[1] - m[3]) / 2.0;
    return atan2(sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]), (m[0] + m[4] + m[8] - 1.0) / 2.0);
}
