//! The time offset between a recording's IMU and its reference, measured from the raw data alone (no attitude
//! estimator): the gyro's angular rate against the body angular rate of the reference, cross-correlated, with the
//! peak found to a fraction of a sample by a parabola through the best shift and its two neighbours.
//! - The reference's body rate at sample k is the central difference to_rotvec(q[k-1]^-1 q[k+1]) / (t[k+1] -
//!   t[k-1]), in the sensor frame like the gyro, and centred on t[k], so it adds no shift of its own.
//! - Lag L > 0: the reference is late; its sample k + L shows the attitude the IMU had at sample k.
//! - [`aligned`] resamples the reference at a shift (normalised linear interpolation between the two neighbours),
//!   so that every method's estimate can be scored against the same, time-aligned reference; [`scoring_shift`]
//!   says which shift a lag calls for.
use crate::Trial;
use pitatto_core::attitude::{dot, Quat, Vec3};

/// Every method here (the core's one-sine step, VQF's too) turns the interval that ends at sample k by sample k's
/// rate: it takes that rate for the interval's mean, centred half a sample before t_k. A gyro timed just so (as a
/// sensor's low-pass makes it) measures a lag of -0.5 samples, and its estimates need no shift at all.
pub const STEP_CENTRE_SAMPLES: f64 = 0.5;

/// The shift (samples) at which to score the estimates of a recording whose gyro-to-reference lag is `lag`.
pub fn scoring_shift(lag: f64) -> f64 {
    lag + STEP_CENTRE_SAMPLES
}

/// Largest shift searched each way, in seconds.
pub const MAX_LAG_S: f64 = 0.1;

/// The reference's body rate (rad/s) at every sample whose two neighbours have a reference, else `None`.
pub fn reference_rate(t: &[f64], qref: &[Option<Quat>]) -> Vec<Option<Vec3>> {
    let n = t.len();
    (0..n)
        .map(|k| {
            if k == 0 || k + 1 >= n {
                return None;
            }
            let (a, b) = (qref[k - 1]?, qref[k + 1]?);
            let v = a.conj().mul(b).to_rotvec();
            let dt = t[k + 1] - t[k - 1];
            Some([v[0] / dt, v[1] / dt, v[2] / dt])
        })
        .collect()
}

/// Normalised cross-correlation of `gyro[k]` with `reference[k + s]` over the samples where both exist.
fn correlation(gyro: &[Vec3], reference: &[Option<Vec3>], s: isize) -> f64 {
    let (mut gr, mut gg, mut rr) = (0.0, 0.0, 0.0);
    for (k, g) in gyro.iter().enumerate() {
        let j = k as isize + s;
        if j < 0 || j as usize >= reference.len() {
            continue;
        }
        let Some(r) = reference[j as usize] else { continue };
        gr += dot(*g, r);
        gg += dot(*g, *g);
        rr += dot(r, r);
    }
    if gg == 0.0 || rr == 0.0 {
        0.0
    } else {
        gr / (gg * rr).sqrt()
    }
}

/// The lag in samples (reference late > 0) and the peak correlation, searching +-`max_shift` samples; `None`
/// when the best shift is at the edge of the search (no peak inside it) or nothing correlates.
pub fn lag_samples(gyro: &[Vec3], reference: &[Option<Vec3>], max_shift: usize) -> Option<(f64, f64)> {
    let m = max_shift as isize;
    let c: Vec<f64> = (-m..=m).map(|s| correlation(gyro, reference, s)).collect();
    let best = (0..c.len()).max_by(|&a, &b| c[a].partial_cmp(&c[b]).unwrap())?;
    if best == 0 || best + 1 == c.len() || c[best] <= 0.0 {
        return None;
    }
    let (l, p, r) = (c[best - 1], c[best], c[best + 1]);
    let curve = l - 2.0 * p + r;
    let frac = if curve < 0.0 { 0.5 * (l - r) / curve } else { 0.0 };
    Some((best as f64 - m as f64 + frac, p))
}

/// A recording's lag: (samples, milliseconds at its median sample interval, peak correlation).
pub fn measure(tr: &Trial) -> Option<(f64, f64, f64)> {
    let mut d: Vec<f64> = tr.t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let dt = d[d.len() / 2];
    let gyro: Vec<Vec3> = tr.samples.iter().map(|s| s.gyro_rad_s).collect();
    let reference = reference_rate(&tr.t, &tr.qref);
    let (lag, peak) = lag_samples(&gyro, &reference, (MAX_LAG_S / dt).round() as usize)?;
    Some((lag, 1e3 * lag * dt, peak))
}

/// The reference at fractional sample `k + lag` for every k (`None` where a neighbour has no reference).
pub fn shifted_reference(qref: &[Option<Quat>], lag: f64) -> Vec<Option<Quat>> {
    (0..qref.len())
        .map(|k| {
            let x = k as f64 + lag;
            if x < 0.0 {
                return None;
            }
            let (j, f) = (x.floor() as usize, x - x.floor());
            let a = (*qref.get(j)?)?;
            if f < 1e-12 {
                return Some(a);
            }
            let b = (*qref.get(j + 1)?)?;
            // the shorter way round
            let s = if a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z < 0.0 { -1.0 } else { 1.0 };
            let g = 1.0 - f;
            Some(
                Quat {
                    w: g * a.w + s * f * b.w,
                    x: g * a.x + s * f * b.x,
                    y: g * a.y + s * f * b.y,
                    z: g * a.z + s * f * b.z,
                }
                .normalised(),
            )
        })
        .collect()
}

/// The same recording scored against its reference resampled `lag` samples later.
pub fn aligned(tr: &Trial, lag: f64) -> Trial {
    Trial {
        name: tr.name.clone(),
        t: tr.t.clone(),
        samples: tr.samples.clone(),
        qref: shifted_reference(&tr.qref, lag),
        moving: tr.moving.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The true attitude at time t (s): a smooth tumble about all three axes, 0.3-2.1 Hz.
    fn truth(t: f64) -> Quat {
        let v = [
            1.2 * (2.0 * std::f64::consts::PI * 0.7 * t).sin() + 0.3 * (2.0 * std::f64::consts::PI * 2.1 * t).cos(),
            0.8 * (2.0 * std::f64::consts::PI * 0.45 * t + 0.4).sin(),
            0.6 * (2.0 * std::f64::consts::PI * 0.3 * t).cos() + 0.2 * (2.0 * std::f64::consts::PI * 1.3 * t).sin(),
        ];
        Quat::from_rotvec(v)
    }

    /// The body rate of `truth` at t (rad/s), by a central difference much finer than a sample.
    fn body_rate(t: f64) -> Vec3 {
        let h = 1e-6;
        let v = truth(t - h).conj().mul(truth(t + h)).to_rotvec();
        [v[0] / (2.0 * h), v[1] / (2.0 * h), v[2] / (2.0 * h)]
    }

    /// 60 s at `fs_hz`; the reference's sample k shows the attitude at (k - lag) / fs, i.e. it is `lag` samples late.
    fn recording(fs_hz: f64, lag: f64, gaps: bool) -> (Vec<f64>, Vec<Vec3>, Vec<Option<Quat>>) {
        let n = (60.0 * fs_hz) as usize;
        let t: Vec<f64> = (0..n).map(|k| k as f64 / fs_hz).collect();
        let gyro = t.iter().map(|&s| body_rate(s)).collect();
        let qref = (0..n)
            .map(|k| {
                // optical dropouts: 0.2 s without a reference every 5 s
                if gaps && (k as f64 / fs_hz) % 5.0 < 0.2 {
                    None
                } else {
                    Some(truth((k as f64 - lag) / fs_hz))
                }
            })
            .collect();
        (t, gyro, qref)
    }

    #[test]
    fn recovers_an_injected_lag_within_a_tenth_of_a_sample() {
        let rows: [(f64, f64, bool, &str); 7] = [
            (0.0, 100.0, false, "in step: the central difference adds no shift of its own"),
            (1.0, 100.0, false, "one sample late, as BROAD's reference looked to an estimator"),
            (2.5, 100.0, false, "half-way between samples: the parabola, not the integer shift, gives the .5"),
            (0.3, 100.0, false, "an off-centre fraction: the parabola's own bias must stay small"),
            (-1.25, 100.0, false, "reference early: the sign of the lag is kept"),
            (1.0, 285.7, true, "BROAD's rate, with optical dropouts: pairs without a reference are skipped"),
            (7.4, 285.7, true, "several samples late at BROAD's rate: the search reaches past the first shifts"),
        ];
        for (lag, fs, gaps, why) in rows {
            let (t, gyro, qref) = recording(fs, lag, gaps);
            let (got, peak) = lag_samples(&gyro, &reference_rate(&t, &qref), 20).expect(why);
            assert!((got - lag).abs() < 0.1, "{why}: injected {lag} samples, measured {got:.3}");
            assert!(peak > 0.99, "{why}: peak correlation {peak:.4}");
        }
    }

    #[test]
    fn the_shifted_reference_undoes_the_lag() {
        let rows: [(f64, &str); 3] = [
            (0.0, "no lag: the reference is returned as it is"),
            (1.0, "a whole sample: the next sample, exactly"),
            (2.5, "a fraction: interpolated between the two neighbours"),
        ];
        for (lag, why) in rows {
            let (t, _, qref) = recording(100.0, lag, false);
            let shifted = shifted_reference(&qref, lag);
            let mut worst: f64 = 0.0;
            for (k, q) in shifted.iter().enumerate() {
                if let Some(q) = q {
                    worst = worst.max(q.conj().mul(truth(t[k])).angle());
                }
            }
            // linear interpolation of a rotation turning at <= ~10 rad/s over 10 ms: well under 0.1 deg
            assert!(worst.to_degrees() < 0.1, "{why}: worst error {:.4} deg", worst.to_degrees());
            assert!(shifted[..shifted.len() - 3].iter().all(|q| q.is_some()), "{why}: a sample lost its reference");
        }
    }

    /// `recording`, but each gyro sample is the mean rate over the interval before it, as a sensor's low-pass gives.
    fn interval_mean_recording(fs_hz: f64, lag: f64) -> (Vec<f64>, Vec<Vec3>, Vec<Option<Quat>>) {
        let (t, _, qref) = recording(fs_hz, lag, false);
        let gyro = t
            .iter()
            .map(|&s| {
                let mut m = [0.0; 3];
                for j in 0..32 {
                    let r = body_rate(s - (j as f64 + 0.5) / 32.0 / fs_hz);
                    (0..3).for_each(|a| m[a] += r[a] / 32.0);
                }
                m
            })
            .collect();
        (t, gyro, qref)
    }

    #[test]
    fn estimates_are_scored_at_the_lag_plus_half_a_sample() {
        let rows: [(f64, f64, &str); 3] = [
            (0.0, 100.0, "a gyro timed as the step expects: measured -0.5, scored unshifted"),
            (1.0, 100.0, "a reference a sample late on top of that"),
            (-0.69, 285.7, "BROAD's rate and measured lag (-1.19 = -0.69 - 0.5)"),
        ];
        for (late, fs, why) in rows {
            let (t, gyro, qref) = interval_mean_recording(fs, late);
            let (lag, _) = lag_samples(&gyro, &reference_rate(&t, &qref), 20).expect(why);
            assert!((lag - (late - 0.5)).abs() < 0.1, "{why}: measured {lag:.3}, expected {:.3}", late - 0.5);
            // the step every method takes, exactly: q_k = q_(k-1) exp(w_k / fs)
            let mut q = truth(0.0);
            let estimate: Vec<Quat> = (0..t.len())
                .map(|k| {
                    if k > 0 {
                        q = q.mul(Quat::from_rotvec(gyro[k].map(|w| w / fs))).normalised();
                    }
                    q
                })
                .collect();
            let worst = |shift: f64| {
                shifted_reference(&qref, shift)
                    .iter()
                    .zip(&estimate)
                    .filter_map(|(r, e)| r.map(|r| r.conj().mul(*e).angle().to_degrees()))
                    .fold(0.0, f64::max)
            };
            let (fair, raw) = (worst(scoring_shift(lag)), worst(lag));
            assert!(fair < 0.1, "{why}: scored at lag + 0.5 the exact step is off by {fair:.3} deg");
            assert!(raw > 5.0 * fair, "{why}: scored at the lag alone it should be half a sample off ({raw:.3} deg)");
        }
    }

    #[test]
    fn no_peak_inside_the_search_is_no_lag() {
        let (t, gyro, qref) = recording(100.0, 30.0, false);
        assert!(
            lag_samples(&gyro, &reference_rate(&t, &qref), 10).is_none(),
            "a lag beyond the search must not be reported as its edge"
        );
        let still = vec![[0.0; 3]; t.len()];
        assert!(
            lag_samples(&still, &reference_rate(&t, &qref), 10).is_none(),
            "a gyro at rest correlates with nothing"
        );
    }
}
