//! reconstruct/uncertainty.rs (and the offline part in smooth.rs): the reported inclination std grows where the
//! attitude is uncertain (levelling in motion, gaps, clipping, vigorous motion, the ends offline) and shrinks at
//! rests, on simulated recordings with exact truth. Its calibration on real data is the accuracy bench's table.
mod common;

use common::{incl_err_deg, simulate_truth, Rng};
use pitatto_core::attitude::{Vec3, E123, STANDARD_GRAVITY_M_S2 as G};
use pitatto_core::reconstruct::{reconstruct_uncertain, BiasMode, Mode, Params, Sample};

/// A hand-held sensor at 100 Hz: `rate(t)` (rad/s, None = still), gyro bias and noise, gravity plus the dynamic
/// acceleration of a positional sway of `sway_m` while moving; the gyro clipped at `clip_rad_s` per axis.
fn simulate(secs: f64, rate: &dyn Fn(f64) -> Option<Vec3>, sway_m: f64, clip_rad_s: f64) -> (Vec<Sample>, Vec<E123>) {
    let mut rng = Rng::new(7);
    let bias = [0.004, -0.006, 0.003];
    let w_at = |t: f64| rate(t).unwrap_or([0.0; 3]);
    simulate_truth(100.0, secs, w_at, |t, w, truth| {
        let acc = if rate(t).is_some() {
            // second derivative of sway_m * (sin 7.1t, cos 5.3t, sin 9.7t)
            [-sway_m * 50.4 * (7.1 * t).sin(), -sway_m * 28.1 * (5.3 * t).cos(), -sway_m * 94.1 * (9.7 * t).sin()]
        } else {
            [0.0; 3]
        };
        let f = truth.rotate_inv([acc[0], acc[1], acc[2] + G]);
        let mut g = [0.0; 3];
        for i in 0..3 {
            g[i] = (w[i] + bias[i] + 0.004 * rng.centered()).clamp(-clip_rad_s, clip_rad_s);
        }
        Sample {
            time_s: t,
            gyro_rad_s: g,
            acc_m_s2: [f[0] + 0.03 * rng.centered(), f[1] + 0.03 * rng.centered(), f[2] + 0.03 * rng.centered()],
        }
    })
}

/// Waving: three incommensurate swings, peak rate about 3.5 rad/s.
fn wave(t: f64) -> Vec3 {
    [2.0 * (1.7 * t).sin(), 1.8 * (1.1 * t + 0.5).cos(), 1.2 * (2.3 * t).sin()]
}

/// Still for the first `rest_s`, then waving.
fn rest_then_wave(rest_s: f64) -> impl Fn(f64) -> Option<Vec3> {
    move |t| (t >= rest_s).then(|| wave(t))
}

/// Inclination std (deg) of every sample, online (bias auto) or offline, and the attitudes.
fn sigma_deg(s: &[Sample], bias: BiasMode) -> (Vec<f64>, Vec<E123>) {
    let p = Params { mode: Mode::SixD, bias, ..Params::default() };
    let (mut out, mut flags, mut u) = (Vec::new(), Vec::new(), Vec::new());
    reconstruct_uncertain(&p, s, &mut out, &mut flags, &mut u).unwrap();
    (u.iter().map(|u| u.inclination_rad.to_degrees()).collect(), out)
}

const NO_CLIP: f64 = f64::INFINITY;

#[test]
fn sigma_grows_where_the_attitude_is_uncertain_and_shrinks_at_rests() {
    let calm = simulate(40.0, &rest_then_wave(3.0), 0.02, NO_CLIP).0;
    // (the same, started in motion): no rest before the motion
    let no_rest = simulate(40.0, &|t| Some(wave(t)), 0.02, NO_CLIP).0;
    // the sway five times larger: five times the dynamic acceleration
    let vigorous_no_rest = simulate(40.0, &|t| Some(wave(t)), 0.1, NO_CLIP).0;
    let vigorous = simulate(40.0, &rest_then_wave(3.0), 0.1, NO_CLIP).0;
    // a 2 s gap at 20 s (samples 2000..2200 lost)
    let mut gap = calm.clone();
    gap.drain(2000..2200);
    // the gyro clipped at 1.5 rad/s (the waving peaks at 2 on x, 1.8 on y)
    let clipped = simulate(40.0, &rest_then_wave(3.0), 0.02, 1.5).0;
    // waving 3..20 s, still 20..30 s, waving on
    let moving = |t: f64| (3.0..20.0).contains(&t) || t >= 30.0;
    let rest_mid = simulate(40.0, &|t| moving(t).then(|| wave(t)), 0.02, NO_CLIP).0;
    let (on, _) = sigma_deg(&calm, BiasMode::Auto);
    let (off, _) = sigma_deg(&calm, BiasMode::Offline);
    let on_no_rest = sigma_deg(&no_rest, BiasMode::Auto).0;
    let on_vig = sigma_deg(&vigorous, BiasMode::Auto).0;
    let on_vig_no_rest = sigma_deg(&vigorous_no_rest, BiasMode::Auto).0;
    let off_vig = sigma_deg(&vigorous, BiasMode::Offline).0;
    let on_gap = sigma_deg(&gap, BiasMode::Auto).0;
    let off_gap = sigma_deg(&gap, BiasMode::Offline).0;
    let on_clip = sigma_deg(&clipped, BiasMode::Auto).0;
    let on_rest = sigma_deg(&rest_mid, BiasMode::Auto).0;
    let off_rest = sigma_deg(&rest_mid, BiasMode::Offline).0;
    let n = calm.len();
    // (larger, smaller, factor, why): `larger` must exceed `smaller` by that factor
    let rows: [(f64, f64, f64, &str); 13] = [
        (
            on_no_rest[200],
            on[500],
            1.5,
            "levelled in motion, bias not yet seen: 2 s into motion without a rest before it",
        ),
        (
            on_vig[1500],
            on[1500],
            1.5,
            "five times the dynamic acceleration leaks more through the output low-pass (online)",
        ),
        (off_vig[1500], off[1500], 1.5, "the same offline"),
        (on_gap[2000], on_gap[1999], 1.5, "just after a gap the attitude is the one held across it"),
        (on_gap[2100], on_gap[1999], 1.5, "1 s after a gap: levelled from one moving sample, still fading"),
        (off_gap[2000], off_gap[1999], 1.5, "offline after a gap: the forward estimate there starts anew"),
        (on_clip[1500], on[1500], 1.5, "a clipped gyro loses the rate beyond full scale"),
        (
            off[n - 1],
            off[n / 2],
            1.1,
            "offline at the end of a recording that stops in motion: the online figure (the leak passes H, not |H|^2)",
        ),
        (on[0], on[299], 1.5, "levelled from one sample: 3 s at rest have averaged its error away"),
        (on_rest[1990], on_rest[2900], 1.5, "online: after 9 s at rest the motion has left the low-pass"),
        (off_rest[1000], off_rest[2500], 1.5, "offline at rest: the whole rest's mean accelerometer"),
        (off_rest[1000], off_rest[2050], 1.5, "so from the rest's first samples on, whatever came before"),
        (
            on_vig_no_rest[100],
            on_no_rest[100],
            1.5,
            "levelled from a sample of five times the dynamic acceleration: 1 s later that still shows",
        ),
    ];
    for (larger, smaller, factor, why) in rows {
        assert!(larger > factor * smaller, "{why}: {larger:.3} deg vs {smaller:.3} deg");
    }
    // (value, equal to, why)
    let most = on_clip.iter().chain(&on_gap).chain(&off_gap).fold(0.0f64, |a, &b| a.max(b));
    assert!(most <= 90.0, "the figure stops at 90 deg (unknown): {most:.1} deg");
    assert_eq!(off[n - 1], on[n - 1], "offline's last sample is the online one, and so is its figure");
    assert_eq!(off_gap[1999], on_gap[1999], "so is the last sample before a gap");
    let (a, b) = (off_vig[n - 2], on_vig[n - 2]);
    assert!((a - b).abs() <= 0.05 * b, "one sample before the end offline has next to nothing of its own: {a} vs {b}");
}

#[test]
fn sigma_covers_the_actual_error_on_simulated_recordings() {
    // At least 80 % of the samples must have their error within 2 sigma (ideal 86 %: the 2-d error's magnitude
    // against a per-axis sigma), so the figure is not overconfident. Whether it is too conservative is for the
    // accuracy bench on real data: the simulated accelerometer has no offset, so its errors sit below the floor.
    let mut gap = simulate(40.0, &rest_then_wave(3.0), 0.02, NO_CLIP);
    gap.0.drain(2000..2200);
    gap.1.drain(2000..2200);
    // (recording, samples scored, why)
    for ((s, truth), range, why) in [
        (simulate(40.0, &rest_then_wave(3.0), 0.02, NO_CLIP), 0..4000, "waving after a rest"),
        (simulate(40.0, &rest_then_wave(3.0), 0.1, NO_CLIP), 0..4000, "vigorous waving"),
        (simulate(40.0, &|t| Some(wave(t)), 0.02, NO_CLIP), 0..4000, "waving from the first sample, no rest"),
        (simulate(40.0, &rest_then_wave(3.0), 0.02, 1.5), 0..4000, "a clipped gyro"),
        (gap.clone(), 0..3800, "a 2 s gap: levelled again after it, and the rest of the recording"),
        (gap, 2000..2004, "the samples after a gap, before the first update: the attitude held across it"),
        (simulate(40.0, &|t| Some(wave(t)), 0.1, NO_CLIP), 0..300, "levelled from one sample of vigorous motion"),
    ] {
        for bias in [BiasMode::Auto, BiasMode::Offline] {
            let (sig, att) = sigma_deg(&s, bias);
            let scored = range.clone().filter(|&k| incl_err_deg(&att[k], &truth[k]) <= 2.0 * sig[k]).count();
            let within = scored as f64 / range.len() as f64;
            assert!(within >= 0.8, "{why}, {bias:?}: {:.1} % within 2 sigma", 100.0 * within);
        }
    }
}
