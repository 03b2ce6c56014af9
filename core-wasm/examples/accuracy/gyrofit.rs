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
use pitatto_core::attitude::{Quat, Vec3};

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

/// Solve the N x N system a x = b (Gaussian elimination with partial pivoting); `None` if singular.
fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    for c in 0..N {
        let p = (c..N).max_by(|&i, &j| a[i][c].abs().partial_cmp(&a[j][c].abs()).unwrap())?;
        if a[p][c].abs() < 1e-12 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..N {
            let f = a[r][c] / a[c][c];
            for j in c..N {
                a[r][j] -= f * a[c][j];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for c in (0..N).rev() {
        let s: f64 = (c + 1..N).map(|j| a[c][j] * x[j]).sum();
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
        let x = solve(a, b[o])?;
        fit.m[o] = [x[0], x[1], x[2]];
        fit.offset[o] = x[3];
    }
    Some(fit)
}

/// A recording's fit against its own (already aligned) reference.
pub fn measure(tr: &Trial) -> Option<Fit> {
    let gyro: Vec<Vec3> = tr.samples.iter().map(|s| s.gyro_rad_s).collect();
    fit(&gyro, &reference_rate(&tr.t, &tr.qref), window(tr))
}

/// `WINDOW_S` in samples (odd) at the recording's median interval.
fn window(tr: &Trial) -> usize {
    let mut d: Vec<f64> = tr.t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(|a, b| a.partial_cmp(b).unwrap());
    2 * ((0.5 * WINDOW_S / d[d.len() / 2]).round() as usize) + 1
}

/// A reference mount that bends under load: the optical body turns against the IMU by theta = (-cx a_y, cy a_x, 0)
/// (sensor frame, a the specific force), as a lever along the sensor's z axis does; rad per m/s^2. Fitted from the
/// rates: w_ref = M w_gyro + c + d(theta)/dt, x and y axes each with its own coefficient, after the same window.
pub fn compliance(t: &[f64], gyro: &[Vec3], acc: &[Vec3], reference: &[Option<Vec3>], w: usize) -> Option<(f64, f64)> {
    let n = t.len();
    let jerk: Vec<Option<Vec3>> = (0..n)
        .map(|k| {
            if k == 0 || k + 1 >= n {
                return None;
            }
            let dt = t[k + 1] - t[k - 1];
            Some([0, 1, 2].map(|i| (acc[k + 1][i] - acc[k - 1][i]) / dt))
        })
        .collect();
    let g = averaged(&gyro.iter().map(|&v| Some(v)).collect::<Vec<_>>(), w);
    let (r, j) = (averaged(reference, w), averaged(&jerk, w));
    let mut c = [0.0; 2];
    for (o, c) in c.iter_mut().enumerate() {
        let (mut a, mut b) = ([[0.0; 5]; 5], [0.0; 5]);
        for k in 0..n {
            let (Some(g), Some(r), Some(j)) = (g[k], r[k], j[k]) else { continue };
            let x = [g[0], g[1], g[2], 1.0, if o == 0 { -j[1] } else { j[0] }];
            for p in 0..5 {
                for q in 0..5 {
                    a[p][q] += x[p] * x[q];
                }
                b[p] += x[p] * r[o];
            }
        }
        *c = solve(a, b)?[4];
    }
    Some((c[0], c[1]))
}

/// A recording's compliance against its own (already aligned) reference.
pub fn measure_compliance(tr: &Trial) -> Option<(f64, f64)> {
    let gyro: Vec<Vec3> = tr.samples.iter().map(|s| s.gyro_rad_s).collect();
    let acc: Vec<Vec3> = tr.samples.iter().map(|s| s.acc_m_s2).collect();
    compliance(&tr.t, &gyro, &acc, &reference_rate(&tr.t, &tr.qref), window(tr))
}

/// The reference with the bending of `c` (see [`compliance`]) taken off: q_ref exp(-theta), theta measured from the
/// load at the initial rest (the mean specific force over the samples before the first moving one), where the
/// reference was set to the IMU's frame.
pub fn unbent(tr: &Trial, c: (f64, f64)) -> Trial {
    let first = tr.moving.iter().position(|&m| m).unwrap_or(tr.t.len()).max(1);
    let mut a0 = [0.0; 3];
    for s in &tr.samples[..first] {
        for i in 0..3 {
            a0[i] += s.acc_m_s2[i] / first as f64;
        }
    }
    let qref = tr
        .qref
        .iter()
        .zip(&tr.samples)
        .map(|(q, s)| {
            let a = [s.acc_m_s2[0] - a0[0], s.acc_m_s2[1] - a0[1]];
            q.map(|q| q.mul(Quat::from_rotvec([c.0 * a[1], -c.1 * a[0], 0.0])))
        })
        .collect();
    Trial { name: tr.name.clone(), t: tr.t.clone(), samples: tr.samples.clone(), qref, moving: tr.moving.clone() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pitatto_core::reconstruct::Sample;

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

    /// The tumble of `recording` with an exact gyro, and a specific force that swings at 0.8 and 1.9 Hz (up to
    /// 25 m/s^2, sensor frame, 3 s of rest first), seen by a reference whose mount bends by `c` (see `compliance`).
    fn bending(c: (f64, f64)) -> Trial {
        use std::f64::consts::PI;
        let i3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let (t, gyro, truth) = recording(i3, [0.0; 3], false, false);
        let acc = |s: f64| {
            let on = if s < 3.0 { 0.0 } else { 1.0 };
            [
                on * 15.0 * (2.0 * PI * 0.8 * s).sin() + 0.2,
                on * 10.0 * (2.0 * PI * 1.9 * s + 1.0).sin() - 0.1,
                9.81 + on * 5.0 * (2.0 * PI * 1.3 * s).cos(),
            ]
        };
        let samples: Vec<Sample> =
            t.iter().zip(&gyro).map(|(&s, &g)| Sample { time_s: s, gyro_rad_s: g, acc_m_s2: acc(s) }).collect();
        let a0 = acc(0.0);
        let qref = truth
            .iter()
            .zip(&samples)
            .map(|(q, s)| {
                let a = [s.acc_m_s2[0] - a0[0], s.acc_m_s2[1] - a0[1]];
                q.map(|q| q.mul(Quat::from_rotvec([-c.0 * a[1], c.1 * a[0], 0.0])))
            })
            .collect();
        let moving = t.iter().map(|&s| s >= 3.0).collect();
        Trial { name: "bending".into(), t, samples, qref, moving }
    }

    #[test]
    fn recovers_a_bending_mount_and_takes_it_off() {
        let d = |x: f64| x.to_radians();
        let rows: [((f64, f64), &str); 3] = [
            ((0.0, 0.0), "a stiff mount: no bending, and the reference is left as it is"),
            ((d(0.045), d(0.022)), "BROAD's slow translation A: 2.2 and 1.1 deg at 5 g"),
            ((d(-0.03), 0.0), "one axis only, bending the other way: the sign is kept"),
        ];
        for (c, why) in rows {
            let tr = bending(c);
            let (cx, cy) = measure_compliance(&tr).expect(why);
            assert!(
                (cx - c.0).abs() < d(0.001) && (cy - c.1).abs() < d(0.001),
                "{why}: fitted ({:.4}, {:.4}) deg per m/s^2",
                cx.to_degrees(),
                cy.to_degrees()
            );
            // the unbent reference is the IMU's attitude again
            let straight = unbent(&tr, (cx, cy));
            let (_, _, truth) = recording([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3], false, false);
            let worst = straight
                .qref
                .iter()
                .zip(&truth)
                .map(|(a, b)| a.unwrap().conj().mul(b.unwrap()).angle())
                .fold(0.0, f64::max);
            assert!(
                worst.to_degrees() < 0.02,
                "{why}: unbent reference {:.4} deg from the IMU's attitude",
                worst.to_degrees()
            );
        }
    }

    #[test]
    fn a_gyro_that_never_turns_has_no_fit() {
        let (t, _, qref) = recording([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0; 3], false, false);
        let still = vec![[0.0; 3]; t.len()];
        assert!(fit(&still, &reference_rate(&t, &qref), 143).is_none(), "no motion: M is not observable");
    }
}
