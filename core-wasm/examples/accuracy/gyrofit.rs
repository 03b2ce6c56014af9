//! How far a recording's gyro disagrees with its reference's body rate, as a 3x3 matrix: the least-squares fit
//! w_ref = M w_gyro + c over the samples that have a reference (the reference already time-aligned, lag.rs). A
//! diagnostic of the yardstick and the sensor, using the reference; no estimator reads it.
//! - Both rates are averaged over the same centred window first (`WINDOW_S`): differencing the optical attitude
//!   amplifies its noise and its own smoothing at high frequency, which would bias the fit's scale (with no window,
//!   BROAD trial 15's x scale comes out 7 % low; with 0.1 s 1.6 %; with 0.5 s 0.06 %).
//! - M - I is split into scale (diagonal), symmetric cross-axis terms, and a rotation (its antisymmetric part, as a
//!   small angle, deg): the gyro's axes turned against the reference's body frame. The 6d filter learns a
//!   symmetric gain only; a rotation of the gyro against the accelerometer it cannot learn.
use crate::lag::reference_rate;
use crate::Trial;
use pitatto_core::attitude::Vec3;

/// Length of the centred window both rates are averaged over before the fit, s.
pub const WINDOW_S: f64 = 0.5;

/// The fitted M (row-major: M[i] is output axis i) and offset c (rad/s).
pub struct Fit {
    pub m: [[f64; 3]; 3],
    pub offset: Vec3,
}

impl Fit {
    /// Diagonal of M - I (scale errors, 1).
    pub fn scale(&self) -> Vec3 {
        [self.m[0][0] - 1.0, self.m[1][1] - 1.0, self.m[2][2] - 1.0]
    }
    /// Symmetric off-diagonal part of M (xy, xz, yz).
    pub fn cross(&self) -> Vec3 {
        let m = &self.m;
        [0.5 * (m[0][1] + m[1][0]), 0.5 * (m[0][2] + m[2][0]), 0.5 * (m[1][2] + m[2][1])]
    }
    /// Antisymmetric part of M as a small rotation vector, deg: M ~ I + [r]x.
    pub fn rotation_deg(&self) -> Vec3 {
        let m = &self.m;
        [
            (0.5 * (m[2][1] - m[1][2])).to_degrees(),
            (0.5 * (m[0][2] - m[2][0])).to_degrees(),
            (0.5 * (m[1][0] - m[0][1])).to_degrees(),
        ]
    }
}

/// Centred moving average of `x` over `w` samples (odd), `None` wherever a sample in the window is missing.
fn averaged(x: &[Option<Vec3>], w: usize) -> Vec<Option<Vec3>> {
    let n = x.len();
    let h = w / 2;
    let mut sum = vec![[0.0; 3]; n + 1];
    let mut cnt = vec![0usize; n + 1];
    for k in 0..n {
        let v = x[k].unwrap_or([0.0; 3]);
        for i in 0..3 {
            sum[k + 1][i] = sum[k][i] + v[i];
        }
        cnt[k + 1] = cnt[k] + usize::from(x[k].is_some());
    }
    (0..n)
        .map(|k| {
            if k < h || k + h >= n || cnt[k + h + 1] - cnt[k - h] < 2 * h + 1 {
                return None;
            }
            let s = |i: usize| (sum[k + h + 1][i] - sum[k - h][i]) / (2 * h + 1) as f64;
            Some([s(0), s(1), s(2)])
        })
        .collect()
}

/// Solve the 4x4 system a x = b (Gaussian elimination with partial pivoting); `None` if singular.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| a[i][c].abs().partial_cmp(&a[j][c].abs()).unwrap())?;
        if a[p][c].abs() < 1e-12 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            for j in c..4 {
                a[r][j] -= f * a[c][j];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 4];
    for c in (0..4).rev() {
        let s: f64 = (c + 1..4).map(|j| a[c][j] * x[j]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// The fit for gyro samples `gyro` against the reference rate `reference` (both per sample, the reference aligned),
/// averaged over `w` samples; `None` if too few samples or the gyro never turns about some axis.
pub fn fit(gyro: &[Vec3], reference: &[Option<Vec3>], w: usize) -> Option<Fit> {
    let g = averaged(&gyro.iter().map(|&v| Some(v)).collect::<Vec<_>>(), w);
    let r = averaged(reference, w);
    let (mut a, mut b) = ([[0.0; 4]; 4], [[0.0; 4]; 3]);
    for (g, r) in g.iter().zip(&r) {
        let (Some(g), Some(r)) = (g, r) else { continue };
        let x = [g[0], g[1], g[2], 1.0];
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] += x[i] * x[j];
            }
            for o in 0..3 {
                b[o][i] += x[i] * r[o];
            }
        }
    }
    let mut fit = Fit { m: [[0.0; 3]; 3], offset: [0.0; 3] };
    for o in 0..3 {
        let x = solve4(a, b[o])?;
        fit.m[o] = [x[0], x[1], x[2]];
        fit.offset[o] = x[3];
    }
    Some(fit)
}

/// A recording's fit against its own (already aligned) reference.
pub fn measure(tr: &Trial) -> Option<Fit> {
    let mut d: Vec<f64> = tr.t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let w = 2 * ((0.5 * WINDOW_S / d[d.len() / 2]).round() as usize) + 1;
    let gyro: Vec<Vec3> = tr.samples.iter().map(|s| s.gyro_rad_s).collect();
    fit(&gyro, &reference_rate(&tr.t, &tr.qref), w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pitatto_core::attitude::Quat;

    /// A tumble about all three axes (0.3-2.1 Hz) at BROAD's 285.7 Hz for 60 s: reference attitudes, and the gyro that
    /// measures their body rate through `m` (gyro = m^-1 w) plus `offset`; optical dropouts if `gaps`; with `vib`, a
    /// 12 Hz vibration about x (0.02 rad) that the gyro measures and the optical reference does not resolve.
    fn recording(m: [[f64; 3]; 3], offset: Vec3, gaps: bool, vib: bool) -> (Vec<f64>, Vec<Vec3>, Vec<Option<Quat>>) {
        use std::f64::consts::PI;
        let truth = |t: f64| {
            Quat::from_rotvec([
                1.2 * (2.0 * PI * 0.7 * t).sin() + 0.3 * (2.0 * PI * 2.1 * t).cos(),
                0.8 * (2.0 * PI * 0.45 * t + 0.4).sin(),
                0.6 * (2.0 * PI * 0.3 * t).cos() + 0.2 * (2.0 * PI * 1.3 * t).sin(),
            ])
        };
        let n = 60 * 286;
        let t: Vec<f64> = (0..n).map(|k| k as f64 / 285.7).collect();
        let qref: Vec<Option<Quat>> =
            t.iter().map(|&s| if gaps && s % 5.0 < 0.2 { None } else { Some(truth(s)) }).collect();
        // the gyro: the exact body rate w (fine central difference), then gyro solves m g = w - offset
        let inv = invert(m);
        let gyro = t
            .iter()
            .map(|&s| {
                let h = 1e-6;
                let v = truth(s - h).conj().mul(truth(s + h)).to_rotvec();
                let shake = if vib { 2.0 * PI * 12.0 * 0.02 * (2.0 * PI * 12.0 * s).cos() } else { 0.0 };
                let w =
                    [v[0] / (2.0 * h) + shake - offset[0], v[1] / (2.0 * h) - offset[1], v[2] / (2.0 * h) - offset[2]];
                [0, 1, 2].map(|i| inv[i][0] * w[0] + inv[i][1] * w[1] + inv[i][2] * w[2])
            })
            .collect();
        (t, gyro, qref)
    }

    fn invert(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let c = |i: usize, j: usize| {
            m[(i + 1) % 3][(j + 1) % 3] * m[(i + 2) % 3][(j + 2) % 3]
                - m[(i + 1) % 3][(j + 2) % 3] * m[(i + 2) % 3][(j + 1) % 3]
        };
        let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| c(j, i) / det))
    }

    #[test]
    fn recovers_an_injected_gyro_matrix() {
        let r = 1.0f64.to_radians(); // a 1 deg rotation about y, as BROAD trial 15's fit shows
        let i3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        // (M, offset, dropouts, vibration, why)
        type Row = ([[f64; 3]; 3], Vec3, bool, bool, &'static str);
        let rows: [Row; 6] = [
            (i3, [0.0; 3], false, false, "an exact gyro fits the identity"),
            (
                [[1.01, 0.0, 0.0], [0.0, 0.995, 0.0], [0.0, 0.0, 1.0]],
                [0.0; 3],
                false,
                false,
                "scale errors land on the diagonal",
            ),
            (
                [[1.0, 0.0, r], [0.0, 1.0, 0.0], [-r, 0.0, 1.0]],
                [0.0; 3],
                false,
                false,
                "a rotation is the antisymmetric part",
            ),
            (
                [[1.0, 0.004, 0.0], [0.004, 1.0, 0.0], [0.0, 0.0, 1.0]],
                [0.01, -0.02, 0.005],
                true,
                false,
                "a symmetric cross term with an offset and dropouts",
            ),
            (
                [[1.0, 0.0, 0.023], [0.0, 1.0, 0.0], [-0.008, 0.0, 1.0]],
                [0.0; 3],
                true,
                false,
                "trial 15's one-sided z->x coupling: both halves",
            ),
            (
                i3,
                [0.0; 3],
                false,
                true,
                "motion the reference does not resolve: the window averages it out of both rates",
            ),
        ];
        for (m, offset, gaps, vib, why) in rows {
            let (t, gyro, qref) = recording(m, offset, gaps, vib);
            let f = fit(&gyro, &reference_rate(&t, &qref), 143).expect(why);
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (f.m[i][j] - m[i][j]).abs() < 2e-4,
                        "{why}: M[{i}][{j}] fitted {:.5}, injected {}",
                        f.m[i][j],
                        m[i][j]
                    );
                }
                assert!((f.offset[i] - offset[i]).abs() < 1e-3, "{why}: offset[{i}] fitted {:.5}", f.offset[i]);
            }
        }
        // the split: a pure rotation is all rotation, no scale, no cross term
        let f = Fit { m: [[1.0, 0.0, r], [0.0, 1.0, 0.0], [-r, 0.0, 1.0]], offset: [0.0; 3] };
        assert!((f.rotation_deg()[1] - 1.0).abs() < 1e-12 && f.cross() == [0.0; 3] && f.scale() == [0.0; 3]);
    }

    #[test]
    fn a_gyro_that_never_turns_has_no_fit() {
        let (t, _, qref) = recording([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3], false, false);
        let still = vec![[0.0; 3]; t.len()];
        assert!(fit(&still, &reference_rate(&t, &qref), 143).is_none(), "no motion: M is not observable");
    }
}
