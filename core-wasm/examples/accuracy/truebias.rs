//! The learned gyro bias and gain against the virtual sensor's truth (issue 17): a diagnostic, printed after the
//! scorings; no estimator reads it. The sim does not write its bias, but its truth is exact and its samples are
//! interval means, so the gyro minus the truth's rate over each interval, averaged over 2 s, is the bias an
//! estimator has to remove (what the truth implies, noise averaged out). The corrected rate's error about the true
//! vertical is what drifts heading, which motion does not correct; its integral over 60 s windows is printed beside
//! the bias errors.

use crate::Trial;
use pitatto_core::attitude::{Vec3, E123};
use pitatto_core::reconstruct::{BiasMode, Mode, Params, Reconstructor};

/// Half the averaging window of the truth's bias, samples at 100 Hz (1 s).
const HALF: usize = 100;
/// Scored from this time on, s: after the first rest has been declared and the wave begun (3 s still).
const FROM_S: f64 = 4.0;

/// What a mode got wrong against the truth's bias, over one recording.
#[derive(Default, Clone, Copy)]
struct Errors {
    /// RMS of the bias error about the true vertical, rad/s
    vertical: f64,
    /// RMS of the bias error in the true horizontal plane, rad/s
    horizontal: f64,
    /// RMS of the gain's part of the corrected rate's error, about the vertical, rad/s
    gain: f64,
    /// mean |heading drift| over 60 s windows, every 1 s, from the corrected rate's error about the vertical, rad
    heading_60: f64,
}

/// The truth's bias per sample: gyro minus the truth's rate over its interval, centred mean over 2 s.
fn truth_bias(tr: &Trial) -> Option<Vec<Vec3>> {
    let n = tr.samples.len();
    let mut raw = vec![[0.0; 3]; n];
    for k in 1..n {
        let (a, b) = (tr.qref[k - 1]?, tr.qref[k]?);
        let dt = tr.t[k] - tr.t[k - 1];
        let r = a.conj().mul(b).to_rotvec();
        for i in 0..3 {
            raw[k][i] = tr.samples[k].gyro_rad_s[i] - r[i] / dt;
        }
    }
    raw[0] = raw[1];
    let mut prefix = vec![[0.0; 3]; n + 1];
    for k in 0..n {
        for i in 0..3 {
            prefix[k + 1][i] = prefix[k][i] + raw[k][i];
        }
    }
    Some(
        (0..n)
            .map(|k| {
                let (a, b) = (k.saturating_sub(HALF), (k + HALF + 1).min(n));
                let m = (b - a) as f64;
                [
                    (prefix[b][0] - prefix[a][0]) / m,
                    (prefix[b][1] - prefix[a][1]) / m,
                    (prefix[b][2] - prefix[a][2]) / m,
                ]
            })
            .collect(),
    )
}

/// One mode's errors on one recording: `fixed` holds the bias fixed at that value instead of running a filter.
fn errors(tr: &Trial, tb: &[Vec3], p: Option<Params>, fixed: Vec3) -> Errors {
    let mut r = p.map(Reconstructor::new);
    let (mut e, mut m) = (Errors::default(), 0.0);
    let mut heading = vec![0.0; tr.samples.len()];
    for (k, s) in tr.samples.iter().enumerate() {
        let (b, g) = match r.as_mut() {
            Some(r) => {
                r.step(s).expect("the recording steps");
                (r.state().bias_rad_s, r.state().gain())
            }
            None => (fixed, [0.0; 6]),
        };
        if k == 0 {
            continue;
        }
        let v = E123::from_quat(tr.qref[k].expect("the sim's truth")).rotate_inv([0.0, 0.0, 1.0]);
        let u = [s.gyro_rad_s[0] - b[0], s.gyro_rad_s[1] - b[1], s.gyro_rad_s[2] - b[2]];
        let su = [
            g[0] * u[0] + g[3] * u[1] + g[4] * u[2],
            g[3] * u[0] + g[1] * u[1] + g[5] * u[2],
            g[4] * u[0] + g[5] * u[1] + g[2] * u[2],
        ];
        let db = [tb[k][0] - b[0], tb[k][1] - b[1], tb[k][2] - b[2]];
        let dv = db[0] * v[0] + db[1] * v[1] + db[2] * v[2];
        let gv = su[0] * v[0] + su[1] * v[1] + su[2] * v[2];
        heading[k] = heading[k - 1] + (dv + gv) * (tr.t[k] - tr.t[k - 1]);
        if tr.t[k] < FROM_S {
            continue;
        }
        let h2 = db.iter().map(|x| x * x).sum::<f64>() - dv * dv;
        e.vertical += dv * dv;
        e.horizontal += h2.max(0.0);
        e.gain += gv * gv;
        m += 1.0;
    }
    e.vertical = (e.vertical / m).sqrt();
    e.horizontal = (e.horizontal / m).sqrt();
    e.gain = (e.gain / m).sqrt();
    let start = tr.t.iter().position(|&t| t >= FROM_S).unwrap_or(0);
    let (mut sum, mut windows) = (0.0, 0.0);
    let mut k = start;
    while let Some(end) = tr.t[k..].iter().position(|&t| t >= tr.t[k] + 60.0).map(|j| k + j) {
        sum += (heading[end] - heading[k]).abs();
        windows += 1.0;
        let next = tr.t[k..].iter().position(|&t| t >= tr.t[k] + 1.0);
        match next {
            Some(j) if j > 0 => k += j,
            _ => break,
        }
    }
    e.heading_60 = if windows > 0.0 { sum / windows } else { f64::NAN };
    e
}

/// The table for one set of sim recordings: the 6d filter, the gyro alone with the rest's bias, and the truth's
/// bias at the end of the first rest held fixed (what the gyro alone would get from a perfect rest).
pub fn section(title: &str, set: &[Trial], base: &Params) {
    let rows: [(&str, Option<Params>); 3] = [
        ("6d", Some(Params { mode: Mode::SixD, bias: BiasMode::Auto, ..*base })),
        ("gyro-exact-auto", Some(Params { mode: Mode::Gyro, bias: BiasMode::Auto, ..*base })),
        ("truth's rest bias, held", None),
    ];
    let mut sums = [Errors::default(); 3];
    let mut n = 0.0;
    for tr in set {
        let Some(tb) = truth_bias(tr) else { continue };
        // the truth's bias over 0.95-2.95 s: the still part, before the wave's fade-in at 3 s
        let rest_end = tr.t.iter().position(|&t| t >= 1.95).unwrap_or(0);
        for (i, (_, p)) in rows.iter().enumerate() {
            let e = errors(tr, &tb, *p, tb[rest_end]);
            sums[i].vertical += e.vertical;
            sums[i].horizontal += e.horizontal;
            sums[i].gain += e.gain;
            sums[i].heading_60 += e.heading_60;
        }
        n += 1.0;
    }
    if n == 0.0 {
        return;
    }
    println!("\n## {title}: learned bias against the truth's, {n} recordings, means (from {FROM_S} s)");
    println!("mode                       bias_v  bias_h  gain_v (deg/s RMS) | heading over 60 s from them (deg)");
    for (i, (name, _)) in rows.iter().enumerate() {
        let s = sums[i];
        println!(
            "{name:<25} {:7.4} {:7.4} {:7.4}                    | {:6.2}",
            (s.vertical / n).to_degrees(),
            (s.horizontal / n).to_degrees(),
            (s.gain / n).to_degrees(),
            (s.heading_60 / n).to_degrees()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pitatto_core::attitude::Quat;
    use pitatto_core::reconstruct::Sample;

    /// 70 s at 100 Hz turning at a constant rate about a tilted axis, the gyro reading that rate plus `bias`.
    fn turning(bias: Vec3) -> Trial {
        let w = [0.3, -0.2, 0.4];
        let mut q = Quat { w: 1.0, x: 0.0, y: 0.0, z: 0.0 };
        let mut tr = Trial { name: "turning".into(), t: vec![], samples: vec![], qref: vec![], moving: vec![] };
        for k in 0..7000 {
            let t = k as f64 * 0.01;
            if k > 0 {
                q = q.mul(Quat::from_rotvec([w[0] * 0.01, w[1] * 0.01, w[2] * 0.01])).normalised();
            }
            let g = [w[0] + bias[0], w[1] + bias[1], w[2] + bias[2]];
            tr.t.push(t);
            tr.samples.push(Sample { time_s: t, gyro_rad_s: g, acc_m_s2: q.conj().rotate([0.0, 0.0, 9.81]) });
            tr.qref.push(Some(q));
            tr.moving.push(true);
        }
        tr
    }

    #[test]
    fn the_truths_bias_and_the_heading_it_drifts() {
        // (gyro bias rad/s, bias held fixed rad/s, heading over 60 s expected rad, why)
        let b = [0.01, -0.02, 0.005];
        let cases = [
            ([0.0; 3], [0.0; 3], 0.0, "no bias, none removed: no drift"),
            (b, b, 0.0, "the bias removed exactly: no drift"),
            (b, [0.0; 3], f64::NAN, "the bias left in: it drifts heading by its vertical part times 60 s"),
        ];
        for (bias, fixed, want, why) in cases {
            let tr = turning(bias);
            let tb = truth_bias(&tr).expect("truth");
            for (k, x) in tb.iter().enumerate() {
                for i in 0..3 {
                    assert!((x[i] - bias[i]).abs() < 1e-9, "{why}: truth's bias at sample {k}: {x:?}");
                }
            }
            let e = errors(&tr, &tb, None, fixed);
            let db = [bias[0] - fixed[0], bias[1] - fixed[1], bias[2] - fixed[2]];
            assert!(
                (e.horizontal.powi(2) + e.vertical.powi(2) - db.iter().map(|x| x * x).sum::<f64>()).abs() < 1e-12,
                "{why}"
            );
            if want.is_nan() {
                // the vertical part turns with the sensor, so the drift is the integral of its projection: positive
                assert!(
                    e.heading_60 > 0.01 && e.heading_60 <= 60.0 * e.vertical * 1.01 + 1e-9,
                    "{why}: {e:?}",
                    e = e.heading_60
                );
            } else {
                assert!(e.heading_60.abs() < 1e-9, "{why}: {}", e.heading_60);
            }
        }
    }
}
