//! A gap in the data while the sensor moves (a phone page hidden, a radio out of range): the attitude is held
//! across it, so it comes back off by whatever turned during the gap. The filter must level it again from the
//! accelerometer without taking that error for a gyro bias or gain: what it learned before the gap stays good, and
//! a few seconds later the inclination is as good as without the gap.
mod common;

use common::{incl_err_deg, simulate_truth, Rng};
use pitatto_core::attitude::{Vec3, E123, STANDARD_GRAVITY_M_S2 as G};
use pitatto_core::reconstruct::{reconstruct, BiasMode, Mode, Params, Sample};

/// 40 s at 100 Hz: still for `rest_s`, then `motion`; a gyro bias, noise, some sway in the accelerometer.
fn recording(rest_s: f64, motion: fn(f64) -> Vec3) -> (Vec<Sample>, Vec<E123>) {
    let mut rng = Rng::new(11);
    let bias = [0.004, -0.006, 0.003];
    let sway = 0.02;
    simulate_truth(
        100.0,
        40.0,
        |t| if t >= rest_s { motion(t) } else { [0.0; 3] },
        |t, w, truth| {
            let moving = t >= rest_s;
            let acc = if moving {
                [-sway * 50.4 * (7.1 * t).sin(), -sway * 28.1 * (5.3 * t).cos(), -sway * 94.1 * (9.7 * t).sin()]
            } else {
                [0.0; 3]
            };
            let f = truth.rotate_inv([acc[0], acc[1], acc[2] + G]);
            let g = [0, 1, 2].map(|i| w[i] + bias[i] + 0.004 * rng.centered());
            let a = [0, 1, 2].map(|i| f[i] + 0.03 * rng.centered());
            Sample { time_s: t, gyro_rad_s: g, acc_m_s2: a }
        },
    )
}

/// A stick waved: three incommensurate swings, peak rate about 3.5 rad/s.
fn wave(t: f64) -> Vec3 {
    [2.0 * (1.7 * t).sin(), 1.8 * (1.1 * t + 0.5).cos(), 1.2 * (2.3 * t).sin()]
}

/// A slow sway, about 1 rad/s.
fn sway(t: f64) -> Vec3 {
    [0.6 * (0.9 * t).sin(), 0.5 * (0.7 * t + 1.0).cos(), 0.4 * (1.3 * t).sin()]
}

/// Mean inclination error (deg) of 6d online over samples whose time is in [from_s, to_s).
fn mean_incl_deg(s: &[Sample], truth: &[E123], from_s: f64, to_s: f64) -> f64 {
    let p = Params { mode: Mode::SixD, bias: BiasMode::Auto, ..Params::default() };
    let mut out = Vec::new();
    reconstruct(&p, s, &mut out).unwrap();
    let idx: Vec<usize> = (0..s.len()).filter(|&k| s[k].time_s >= from_s && s[k].time_s < to_s).collect();
    // the truth from the sample after the gap is the truth turned by the lost motion: compare inclination only
    idx.iter().map(|&k| incl_err_deg(&out[k], &truth[k])).sum::<f64>() / idx.len() as f64
}

/// A case: the motion, the rest before it, the gap's start and length (s), and why.
type Row = (fn(f64) -> Vec3, f64, f64, f64, &'static str);

#[test]
fn a_gap_in_motion_is_levelled_again_without_spoiling_what_was_learned() {
    // (motion, rest before it, gap start and length in s, why)
    let rows: [Row; 3] = [
        (wave, 3.0, 20.0, 2.0, "2 s lost mid-wave: the held attitude comes back far off"),
        (wave, 3.0, 15.0, 0.6, "just over gap_max_s: a short gap, the same handling"),
        (sway, 3.0, 20.0, 2.0, "a slow sway: little turns during the gap, little to level"),
    ];
    for (motion, rest_s, at_s, len_s, why) in rows {
        let (s, truth) = recording(rest_s, motion);
        let keep: Vec<usize> = (0..s.len()).filter(|&k| s[k].time_s < at_s || s[k].time_s >= at_s + len_s).collect();
        let (gs, gt): (Vec<Sample>, Vec<E123>) = keep.iter().map(|&k| (s[k], truth[k])).unzip();
        let settled = at_s + len_s + 8.0; // a few output time constants after the gap
        let without = mean_incl_deg(&s, &truth, settled, 40.0);
        let with = mean_incl_deg(&gs, &gt, settled, 40.0);
        assert!(
            with <= 1.5 * without + 0.05,
            "{why}: {settled:.0}-40 s after the gap, inclination {with:.3} deg against {without:.3} deg without the gap"
        );
    }
}
