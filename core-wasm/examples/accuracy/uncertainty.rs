//! How well the reported inclination uncertainty matches the actual error (issue 17): per set, online (6d) and
//! offline (6d-offline), on the tune (even) and check (odd) recordings.
//!
//! Per sample with a reference: the inclination error is the rotation between the estimated and the reference
//! vertical in the sensor frame (a 2-vector, no heading alignment needed). The reported sigma is a per-axis std, so
//! each of the error's two components should fall within 1 sigma 68.3 % of the time and within 2 sigma 95.4 %, and
//! the error's magnitude has median 1.177 sigma. `ratio` = median |error| / (1.177 x median sigma): 1 is calibrated,
//! above 1 overconfident, below 1 too conservative. Every sample with a reference counts, rests included.
//! The reference's own error (optical markers to IMU) is part of the "actual error" on BROAD; the virtual sensor's
//! walks have exact truth.

use super::Trial;
use pitatto_core::attitude::{cross, dot, norm, Vec3};
use pitatto_core::reconstruct::{reconstruct_uncertain, BiasMode, Mode, Params};

/// Pooled samples of one (set, pass, half): error components and sigmas, rad.
#[derive(Default)]
struct Pool {
    /// |error component|, two per sample
    comp: Vec<f64>,
    err: Vec<f64>,
    sigma: Vec<f64>,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

impl Pool {
    fn add(&mut self, tr: &Trial, p: &Params) {
        let (mut att, mut flags, mut unc) = (Vec::new(), Vec::new(), Vec::new());
        reconstruct_uncertain(p, &tr.samples, &mut att, &mut flags, &mut unc).expect("reconstruct");
        for k in 0..att.len() {
            let Some(r) = tr.qref[k] else { continue };
            let s = unc[k].inclination_rad;
            if s <= 0.0 {
                continue;
            }
            let up = [0.0, 0.0, 1.0];
            let u_ref = r.conj().rotate(up);
            let u_est = att[k].rotate_inv(up);
            // the error rotation, sensor frame, perpendicular to u_ref
            let c = cross(u_ref, u_est);
            // a horizontal basis: the sensor axis least aligned with the vertical, projected
            let ax: Vec3 = if u_ref[0].abs() < 0.7 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
            let a = cross(u_ref, ax);
            let a = [a[0] / norm(a), a[1] / norm(a), a[2] / norm(a)];
            let b = cross(u_ref, a);
            self.comp.push(dot(c, a).abs());
            self.comp.push(dot(c, b).abs());
            self.err.push(norm(c).min(1.0).asin());
            self.sigma.push(s);
        }
    }

    fn line(&mut self, label: &str) {
        if self.err.is_empty() {
            println!("{label:34} {:>9}", "no samples");
            return;
        }
        let n = self.comp.len() as f64;
        let share = |sig: &dyn Fn(usize) -> f64, m: f64| {
            100.0 * self.comp.iter().enumerate().filter(|(i, c)| **c <= m * sig(i / 2)).count() as f64 / n
        };
        let me = median(&mut self.err.clone());
        let ms = median(&mut self.sigma.clone());
        let own = |i: usize| self.sigma[i];
        // a constant sigma at the same median: what the reported one adds by following the motion
        let flat = |_: usize| ms;
        println!(
            "{label:34} {:9} {:7.1} {:7.1} {:9.3} {:9.3} {:7.2} | {:7.1} {:7.1}",
            self.err.len(),
            share(&own, 1.0),
            share(&own, 2.0),
            me.to_degrees(),
            ms.to_degrees(),
            me / (1.177 * ms),
            share(&flat, 1.0),
            share(&flat, 2.0),
        );
    }
}

/// Print the calibration table for every set (title, recordings).
pub fn section(sets: &[(&str, &[Trial])], base: &Params) {
    println!("\n# UNCERTAINTY CALIBRATION (reported 1-sigma inclination vs actual error)");
    println!("per error component: within 1 sigma (ideal 68.3 %), within 2 sigma (ideal 95.4 %);");
    println!("ratio = median |error| / (1.177 x median sigma): 1 calibrated, < 1 too conservative, > 1 overconfident;");
    println!("flat1/flat2: the same shares for a constant sigma at the same median (what following the motion adds)");
    println!(
        "{:34} {:>9} {:>7} {:>7} {:>9} {:>9} {:>7} | {:>7} {:>7}",
        "set / pass / half", "samples", "in1s %", "in2s %", "med err", "med sig", "ratio", "flat1 %", "flat2 %"
    );
    for (title, set) in sets {
        if set.is_empty() {
            continue;
        }
        for (pass, bias) in [("online", BiasMode::Auto), ("offline", BiasMode::Offline)] {
            let p = Params { mode: Mode::SixD, bias, ..*base };
            for (half, parity) in [("tune", 0), ("check", 1)] {
                let mut pool = Pool::default();
                for (i, tr) in set.iter().enumerate() {
                    if i % 2 == parity {
                        pool.add(tr, &p);
                    }
                }
                pool.line(&format!("{title} / {pass} / {half}"));
            }
        }
    }
}
