//! reconstruct/: streaming and batch reconstruction, state save/restore, bad input, gaps, bias modes, 6d.
mod common;

use common::{incl_err_deg, simulate_truth, Rng};
use pitatto_core::attitude::{Quat, Rodrigues, Vec3, E123};
use pitatto_core::reconstruct::{
    reconstruct, BiasMode, ErrorKind, Mode, Params, Reconstructor, Sample, FLAG_FIRST, FLAG_GAP, FLAG_REST,
};

const G: f64 = pitatto_core::attitude::STANDARD_GRAVITY_M_S2;

/// Simulated recording: piecewise-constant true rate per sample, gyro = true / (1 + scale) + bias + noise,
/// accelerometer = gravity in the sensor frame (+ noise). Returns samples and the true attitudes.
fn simulate(
    rate_hz: f64,
    secs: f64,
    rate: impl Fn(f64) -> Vec3,
    bias: Vec3,
    scale: Vec3,
    noise: f64,
    seed: u64,
) -> (Vec<Sample>, Vec<E123>) {
    let mut rng = Rng::new(seed);
    simulate_truth(rate_hz, secs, rate, |t, w, truth| {
        let a = truth.rotate_inv([0.0, 0.0, G]);
        let gm = [
            w[0] / (1.0 + scale[0]) + bias[0] + noise * rng.centered(),
            w[1] / (1.0 + scale[1]) + bias[1] + noise * rng.centered(),
            w[2] / (1.0 + scale[2]) + bias[2] + noise * rng.centered(),
        ];
        Sample {
            time_s: t,
            gyro_rad_s: gm,
            acc_m_s2: [a[0] + 0.02 * rng.centered(), a[1] + 0.02 * rng.centered(), a[2] + 0.02 * rng.centered()],
        }
    })
}

fn modes() -> Vec<(Params, &'static str)> {
    let p = Params::default();
    vec![
        (Params { mode: Mode::Gyro, bias: BiasMode::None, ..p }, "gyro exact none"),
        (Params { mode: Mode::Gyro, bias: BiasMode::Start, ..p }, "gyro exact start"),
        (Params { mode: Mode::Gyro, bias: BiasMode::Auto, ..p }, "gyro exact auto"),
        (Params { mode: Mode::Gyro, bias: BiasMode::Auto, rodrigues: Rodrigues::OneSine, ..p }, "gyro one-sine auto"),
        (Params { mode: Mode::SixD, bias: BiasMode::Auto, ..p }, "6d auto"),
        (Params { mode: Mode::SixD, bias: BiasMode::None, ..p }, "6d none"),
    ]
}

fn wiggle(t: f64) -> Vec3 {
    if t < 3.0 {
        [0.0; 3]
    } else {
        [(1.3 * t).sin(), 0.7 * (0.5 * t).cos(), 0.4 * (2.1 * t).sin()]
    }
}

#[test]
fn hundred_plus_hundred_equals_two_hundred() {
    let (s, _) = simulate(100.0, 10.0, wiggle, [0.01, -0.02, 0.005], [0.0; 3], 0.01, 1);
    for (p, why) in modes() {
        for split in [100usize, 350, 500] {
            let mut whole = Reconstructor::new(p);
            for x in &s[..2 * split] {
                whole.step(x).unwrap();
            }
            let mut a = Reconstructor::new(p);
            for x in &s[..split] {
                a.step(x).unwrap();
            }
            let saved = *a.state();
            let mut b = Reconstructor::new(p); // a fresh reconstructor, restored
            b.set_state(saved);
            for x in &s[split..2 * split] {
                b.step(x).unwrap();
            }
            assert_eq!(b.state(), whole.state(), "{why}: {split} + {split} samples with save/restore == {}", 2 * split);
        }
    }
}

#[test]
fn batch_is_the_streaming_loop() {
    let (s, _) = simulate(100.0, 8.0, wiggle, [0.01, 0.0, 0.0], [0.0; 3], 0.01, 2);
    for (p, why) in modes() {
        let mut out = Vec::new();
        reconstruct(&p, &s, &mut out).unwrap();
        let mut r = Reconstructor::new(p);
        for (x, o) in s.iter().zip(&out) {
            r.step(x).unwrap();
            assert_eq!(r.attitude(), o, "{why}: batch equals streaming");
        }
    }
}

#[test]
fn bad_input_is_rejected_with_its_index() {
    let good = |t: f64| Sample { time_s: t, gyro_rad_s: [0.1, 0.0, 0.0], acc_m_s2: [0.0, 0.0, G] };
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    // (bad sample at index 3, expected error, why)
    let cases: Vec<(Sample, ErrorKind, &str)> = vec![
        (Sample { time_s: nan, ..good(0.03) }, ErrorKind::NonFinite { field: "time" }, "NaN time"),
        (Sample { gyro_rad_s: [0.0, nan, 0.0], ..good(0.03) }, ErrorKind::NonFinite { field: "gy" }, "NaN gyro y"),
        (Sample { gyro_rad_s: [inf, 0.0, 0.0], ..good(0.03) }, ErrorKind::NonFinite { field: "gx" }, "+Inf gyro x"),
        (Sample { acc_m_s2: [0.0, 0.0, -inf], ..good(0.03) }, ErrorKind::NonFinite { field: "az" }, "-Inf acc z"),
        (good(0.02), ErrorKind::TimeNotIncreasing { previous_s: 0.02, time_s: 0.02 }, "time repeats"),
        (good(0.01), ErrorKind::TimeNotIncreasing { previous_s: 0.02, time_s: 0.01 }, "time goes backwards"),
    ];
    for (p, mode) in modes() {
        for (bad, kind, why) in &cases {
            let mut r = Reconstructor::new(p);
            for k in 0..3 {
                r.step(&good(k as f64 * 0.01)).unwrap();
            }
            let before = *r.state();
            let err = r.step(bad).unwrap_err();
            assert_eq!(err.index, 3, "{mode} / {why}: the error names sample 3");
            assert_eq!(err.kind, *kind, "{mode} / {why}");
            assert_eq!(*r.state(), before, "{mode} / {why}: a rejected sample leaves the state unchanged");
            let msg = err.to_string();
            assert!(msg.starts_with("sample 3: "), "{mode} / {why}: message names the sample: {msg}");
            r.step(&good(0.03)).expect("the stream goes on after a rejected sample");
        }
    }
    // batch: the index is the slice index
    let mut s: Vec<Sample> = (0..10).map(|k| good(k as f64 * 0.01)).collect();
    s[7].gyro_rad_s[2] = nan;
    for bias in [BiasMode::Auto, BiasMode::Offline] {
        let e = reconstruct(&Params { bias, ..Params::default() }, &s, &mut Vec::new()).unwrap_err();
        assert_eq!(e.index, 7, "batch {bias:?}: error at slice index 7");
    }
}

#[test]
fn gaps_hold_the_attitude_and_are_flagged() {
    // (interval before the last sample s, gap expected, why)
    let cases = [
        (0.4, false, "below gap_max_s (0.5 s): integrated over the whole interval"),
        (0.6, true, "above gap_max_s: attitude held, flagged"),
        (3600.0, true, "an hour-long gap: held, flagged, no blow-up"),
    ];
    for (gap, want, why) in cases {
        let p = Params { mode: Mode::Gyro, bias: BiasMode::None, ..Params::default() };
        let mut r = Reconstructor::new(p);
        let w = [0.0, 0.0, 0.5];
        let mut t = 0.0;
        for k in 0..10 {
            let f = r.step(&Sample { time_s: t, gyro_rad_s: w, acc_m_s2: [0.0; 3] }).unwrap();
            assert_eq!(f & FLAG_FIRST != 0, k == 0, "{why}: first flag only on the first sample");
            t += 0.01;
        }
        let before = *r.attitude();
        t += gap - 0.01;
        let f = r.step(&Sample { time_s: t, gyro_rad_s: w, acc_m_s2: [0.0; 3] }).unwrap();
        assert_eq!(f & FLAG_GAP != 0, want, "{why}");
        let turned = before.angle_to(r.attitude());
        if want {
            assert_eq!(turned, 0.0, "{why}: held");
        } else {
            assert!((turned - 0.5 * gap).abs() < 1e-12, "{why}: turned {turned}");
        }
    }
}

#[test]
fn jittered_timestamps_integrate_exactly() {
    // a constant rate with jittered, uneven intervals: the angle is rate * (t_last - t_first)
    let mut rng = Rng::new(4);
    let w = [0.3, -0.2, 0.6];
    let wn = (0.09f64 + 0.04 + 0.36).sqrt();
    for (jitter, why) in [(0.0, "regular 100 Hz"), (0.8, "+-40% jitter"), (1.9, "+-95% jitter, nearly repeated times")]
    {
        let p = Params { mode: Mode::Gyro, bias: BiasMode::None, ..Params::default() };
        let mut r = Reconstructor::new(p);
        let mut t = 0.0;
        for _ in 0..1000 {
            r.step(&Sample { time_s: t, gyro_rad_s: w, acc_m_s2: [0.0; 3] }).unwrap();
            t += 0.01 * (1.0 + jitter * rng.centered());
        }
        let t_last = r.state().last_time_s;
        let want = E123::from_quat(Quat::from_rotvec([w[0] * t_last, w[1] * t_last, w[2] * t_last]));
        let err = r.attitude().angle_to(&want);
        assert!(err < 1e-10, "{why}: error {err:e} rad over {:.2} rad", wn * t_last);
    }
}

#[test]
fn first_output_is_identity_in_gyro_mode() {
    let p = Params { mode: Mode::Gyro, bias: BiasMode::None, ..Params::default() };
    let mut r = Reconstructor::new(p);
    r.step(&Sample { time_s: 12.5, gyro_rad_s: [5.0, 1.0, 2.0], acc_m_s2: [0.0; 3] }).unwrap();
    assert_eq!(*r.attitude(), E123::IDENTITY, "the first sample is the registration instant");
}

#[test]
fn bias_modes_on_rest_move_rest() {
    // rest 4 s, turn about z at 0.5 rad/s for 6 s, rest 4 s; the bias drifts linearly from b0 to b1
    let b0 = [0.004, -0.003, 0.006];
    let b1 = [0.006, -0.001, 0.010];
    let secs = 14.0;
    let rate = |t: f64| if (4.0..10.0).contains(&t) { [0.0, 0.0, 0.5] } else { [0.0; 3] };
    let (mut s, truth) = simulate(100.0, secs, rate, [0.0; 3], [0.0; 3], 0.002, 9);
    for x in s.iter_mut() {
        let f = x.time_s / secs;
        for i in 0..3 {
            x.gyro_rad_s[i] += b0[i] + f * (b1[i] - b0[i]);
        }
    }
    // (bias mode, max final error deg, min final error deg, why)
    let cases = [
        (BiasMode::None, 100.0, 3.0, "no bias removal drifts by the bias times the duration"),
        (BiasMode::Start, 3.0, 0.0, "first-rest bias: only the later bias change drifts"),
        (BiasMode::Auto, 3.0, 0.0, "re-estimated at the final rest: the final rest no longer drifts"),
        (BiasMode::Offline, 0.5, 0.0, "offline interpolates between the rests: smallest error"),
    ];
    let mut errs = Vec::new();
    for (bias, max_deg, min_deg, why) in cases {
        let p = Params { mode: Mode::Gyro, bias, ..Params::default() };
        let mut out = Vec::new();
        reconstruct(&p, &s, &mut out).unwrap();
        // compare relative rotation first sample -> last sample
        let est = out.last().unwrap().registered_to(&out[0]);
        let tru = truth.last().unwrap().registered_to(&truth[0]);
        let e = est.angle_to(&tru).to_degrees();
        assert!(e <= max_deg && e >= min_deg, "{why}: {e:.3} deg");
        errs.push(e);
    }
    assert!(errs[2] < errs[1], "auto beats start: the final rest re-estimates ({:.3} vs {:.3})", errs[2], errs[1]);
    assert!(errs[3] < 0.2 * errs[2], "offline beats auto by far ({:.3} vs {:.3})", errs[3], errs[2]);
}

#[test]
fn rest_flag_set_at_rest_only() {
    let rate = |t: f64| if (4.0..8.0).contains(&t) { [0.0, 0.3, 0.0] } else { [0.0; 3] };
    let (s, _) = simulate(100.0, 12.0, rate, [0.003, 0.0, 0.0], [0.0; 3], 0.002, 5);
    let mut r = Reconstructor::new(Params { mode: Mode::Gyro, bias: BiasMode::Auto, ..Params::default() });
    let mut flags = Vec::new();
    for x in &s {
        flags.push(r.step(x).unwrap() & FLAG_REST != 0);
    }
    // (time s, expected rest, why)
    for (t, want, why) in [
        (1.0, false, "the first 1.5 s of quiet are not yet declared rest"),
        (3.0, true, "still since the start"),
        (6.0, false, "turning"),
        (11.0, true, "still again for more than 1.5 s"),
    ] {
        assert_eq!(flags[(t * 100.0) as usize], want, "{why} at {t} s");
    }
    assert!((r.state().bias_rad_s[0] - 0.003).abs() < 5e-4, "auto bias from the last rest");
}

#[test]
fn six_d_levels_and_keeps_heading_relative() {
    // start tilted 30 deg about x; rest, then a turn about the world vertical
    let tilt = E123::from_quat(Quat::from_rotvec([30f64.to_radians(), 0.0, 0.0]));
    let rate = |t: f64| if (3.0..6.0).contains(&t) { tilt.rotate_inv([0.0, 0.0, 1.0]) } else { [0.0; 3] };
    let (s0, truth0) = simulate(100.0, 8.0, rate, [0.0; 3], [0.0; 3], 0.0, 6);
    // the simulator starts at identity; rotate the whole motion into the tilted start
    let truth: Vec<E123> = truth0.iter().map(|e| tilt.mul(e)).collect();
    let s: Vec<Sample> =
        s0.iter().zip(&truth).map(|(x, t)| Sample { acc_m_s2: t.rotate_inv([0.0, 0.0, G]), ..*x }).collect();
    let p = Params { mode: Mode::SixD, bias: BiasMode::Auto, ..Params::default() };
    let mut out = Vec::new();
    reconstruct(&p, &s, &mut out).unwrap();
    for (k, why) in [(0usize, "levelled from the first accelerometer sample"), (799, "still level at the end")] {
        let e = incl_err_deg(&out[k], &truth[k]);
        assert!(e < 0.05, "{why}: inclination error {e:.4} deg");
    }
    // heading: the relative rotation over the turn equals the gyro's (1 rad about the vertical)
    let est = out[799].registered_to(&out[0]);
    let tru = truth[799].registered_to(&truth[0]);
    assert!(
        est.angle_to(&tru).to_degrees() < 0.05,
        "heading follows the gyro: {:.4} deg",
        est.angle_to(&tru).to_degrees()
    );
}

#[test]
fn six_d_corrects_inclination_drift_from_bias() {
    // a bias the rest never sees (bias mode none): gyro-only drifts, 6d keeps inclination and learns the bias
    let rate = |t: f64| [0.6 * (0.9 * t).sin(), 0.5 * (0.6 * t).cos(), 0.3 * (0.25 * t).sin()];
    let bias = [0.01, -0.008, 0.006];
    let (s, truth) = simulate(100.0, 120.0, rate, bias, [0.0; 3], 0.005, 7);
    let run = |p: Params| {
        let mut out = Vec::new();
        reconstruct(&p, &s, &mut out).unwrap();
        out
    };
    let gyro = run(Params { mode: Mode::Gyro, bias: BiasMode::None, ..Params::default() });
    let mut r = Reconstructor::new(Params { mode: Mode::SixD, bias: BiasMode::None, ..Params::default() });
    for x in &s {
        r.step(x).unwrap();
    }
    let last = s.len() - 1;
    let eg = incl_err_deg(&gyro[last].mul(&truth[0].transpose()), &truth[last]);
    let e6 = incl_err_deg(r.attitude(), &truth[last]);
    assert!(eg > 10.0, "gyro-only with an unremoved bias drifts: {eg:.2} deg");
    assert!(e6 < 0.3, "6d keeps inclination: {e6:.3} deg");
    let b = r.state().bias_rad_s;
    for i in 0..3 {
        assert!((b[i] - bias[i]).abs() < 0.001, "bias learned in motion from gravity: {b:?} vs {bias:?}");
    }
}

#[test]
fn six_d_learns_gyro_scale_from_gravity() {
    // gyro reads 0.6% low on x and 0.4% high on z; rich motion; no rest after the first 3 s
    let scale = [0.006, 0.0, -0.004];
    let rate = |t: f64| {
        if t < 3.0 {
            [0.0; 3]
        } else {
            [1.5 * (0.7 * t).sin(), 1.2 * (0.45 * t).cos(), 1.0 * (0.3 * t).sin()]
        }
    };
    let (s, _) = simulate(100.0, 300.0, rate, [0.002, 0.0, -0.001], scale, 0.005, 8);
    // no dynamic acceleration in this simulation: a gravity noise matching it (the default 0.3 rad is for hand motion)
    let p = Params { mode: Mode::SixD, bias: BiasMode::Auto, acc_noise_rad: 0.05, ..Params::default() };
    let mut r = Reconstructor::new(p);
    for x in &s {
        r.step(x).unwrap();
    }
    let g = r.state().gain();
    // (index, expected, why)
    for (i, want, why) in
        [(0usize, 0.006, "x scale"), (1, 0.0, "y scale"), (2, -0.004, "z scale"), (3, 0.0, "xy cross-axis")]
    {
        assert!((g[i] - want).abs() < 0.0012, "{why}: gain {:?}", g);
    }
    let off = Reconstructor::new(Params { gain_init: 0.0, mode: Mode::SixD, ..Params::default() });
    let mut off = off;
    for x in &s {
        off.step(x).unwrap();
    }
    assert_eq!(off.state().gain(), [0.0; 6], "gain_init = 0 disables gain estimation");
}

#[test]
fn six_d_offline_runs_and_is_level() {
    let rate =
        |t: f64| if (3.0..20.0).contains(&t) { [0.8 * (0.9 * t).sin(), 0.5 * (0.6 * t).cos(), 0.3] } else { [0.0; 3] };
    let (s, truth) = simulate(100.0, 25.0, rate, [0.005, 0.0, 0.0], [0.003, 0.0, 0.0], 0.003, 10);
    let mut out = Vec::new();
    reconstruct(&Params { mode: Mode::SixD, bias: BiasMode::Offline, ..Params::default() }, &s, &mut out).unwrap();
    assert_eq!(out.len(), s.len(), "one attitude per sample");
    let worst = out.iter().zip(&truth).map(|(e, t)| incl_err_deg(e, t)).fold(0.0, f64::max);
    assert!(worst < 0.5, "forward-backward inclination stays within 0.5 deg: {worst:.3}");
    for e in &out {
        assert!(e.orthonormality_error() < 1e-12, "offline smoothing keeps E orthonormal");
    }
}

#[test]
fn step_many_equals_step() {
    let (mut s, _) = simulate(100.0, 12.0, wiggle, [0.01, -0.02, 0.005], [0.0; 3], 0.01, 12);
    s[700].time_s = s[699].time_s + 0.8; // a gap
    for x in s[701..].iter_mut() {
        x.time_s += 0.79;
    }
    let track = pitatto_core::rest::BiasTrack::detect(
        Default::default(),
        s.iter().map(|x| (x.time_s, x.gyro_rad_s, x.acc_m_s2)),
    );
    let mut cases = modes();
    cases.push((Params { mode: Mode::Gyro, bias: BiasMode::Offline, ..Params::default() }, "gyro offline (fast path)"));
    cases.push((
        Params { mode: Mode::Gyro, rodrigues: Rodrigues::OneSine, bias: BiasMode::None, ..Params::default() },
        "one-sine none (fast path)",
    ));
    for (p, why) in cases {
        let mut a = Reconstructor::new(p).with_bias_track(track.clone());
        let mut b = a.clone();
        let mut out = vec![E123::IDENTITY; s.len()];
        let mut fl = vec![0u8; s.len()];
        // two runs with a break in between, like chunks from a link
        a.step_many(&s[..333], &mut out[..333], &mut fl[..333]).unwrap();
        a.step_many(&s[333..], &mut out[333..], &mut fl[333..]).unwrap();
        for (i, x) in s.iter().enumerate() {
            let f = b.step(x).unwrap();
            assert_eq!(fl[i], f, "{why}: flags of sample {i}");
            assert_eq!(out[i], *b.attitude(), "{why}: attitude of sample {i}");
        }
        assert_eq!(a.state(), b.state(), "{why}: same final state");
        assert!(fl[700] & FLAG_GAP != 0, "{why}: the gap is flagged");
        // an error inside a run: the samples before it are consumed, the error names the sample
        let mut c = Reconstructor::new(p).with_bias_track(track.clone());
        let mut bad = s[..50].to_vec();
        bad[20].gyro_rad_s[1] = f64::NAN;
        let e = c.step_many(&bad, &mut out[..50], &mut fl[..50]).unwrap_err();
        assert_eq!(e.index, 20, "{why}: error names sample 20");
        assert_eq!(c.state().count, 20, "{why}: 20 samples consumed before it");
    }
}

/// The shared vectors (tests/vectors/reconstruct.tsv, from an independent Python implementation of the paper's
/// update): streaming, batch and the literal reference-frame step all land on the expected E123 within 1e-12.
#[test]
fn shared_vectors_native() {
    let floats = |s: &str| -> Vec<f64> { s.split(',').map(|v| v.trim().parse::<f64>().unwrap()).collect() };
    let rows = common::vectors("reconstruct.tsv");
    assert!(rows.len() >= 10, "reconstruct.tsv: expected at least 10 cases, got {}", rows.len());
    for row in rows {
        let why = row.why();
        let variant = match row.get("rodrigues") {
            "exact" => Rodrigues::Exact,
            "one-sine" => Rodrigues::OneSine,
            v => panic!("{why}: unknown rodrigues {v}"),
        };
        let (t, w, want) = (floats(row.get("time_s")), floats(row.get("gyro_rad_s")), floats(row.get("e123_end")));
        assert_eq!(w.len(), 3 * t.len(), "{why}: gyro_rad_s length");
        let samples: Vec<Sample> = t
            .iter()
            .enumerate()
            .map(|(k, &time_s)| Sample {
                time_s,
                gyro_rad_s: [w[3 * k], w[3 * k + 1], w[3 * k + 2]],
                acc_m_s2: [0.0; 3],
            })
            .collect();
        let p = Params { mode: Mode::Gyro, bias: BiasMode::None, rodrigues: variant, ..Params::default() };
        let mut r = Reconstructor::new(p);
        for s in &samples {
            r.step(s).unwrap();
        }
        let mut out = Vec::new();
        reconstruct(&p, &samples, &mut out).unwrap();
        // the paper's reference-frame form, step by step with the same time and gap rule
        let mut lit = E123::IDENTITY;
        for k in 1..samples.len() {
            let dt = samples[k].time_s - samples[k - 1].time_s;
            if dt <= p.gap_max_s {
                lit.rodrigues_step_reference(samples[k].gyro_rad_s, dt, variant);
            }
        }
        for (got, what) in
            [(*r.attitude(), "streaming"), (*out.last().unwrap(), "batch"), (lit, "reference-frame step")]
        {
            for c in 0..3 {
                for i in 0..3 {
                    let (g, e) = (got.e[c][i], want[3 * c + i]);
                    assert!(
                        (g - e).abs() <= 1e-12,
                        "{why}: {what} e{}[{i}] = {g} vs {e} (diff {:e})",
                        c + 1,
                        (g - e).abs()
                    );
                }
            }
        }
    }
}

/// The batch's per-sample flags are the streaming step's flags, in every mode (the WASM records carry them).
#[test]
fn batch_flags_equal_step_flags() {
    use pitatto_core::reconstruct::reconstruct_flagged;
    let samples: Vec<Sample> = (0..1500)
        .map(|k| {
            // 5 s rest, 5 s motion, a 2 s gap at sample 1000
            let t = k as f64 * 0.01 + if k >= 1000 { 2.0 } else { 0.0 };
            let moving = (500..1000).contains(&k);
            let w = if moving { [0.5, -0.2, 0.1] } else { [0.001, 0.002, -0.001] };
            Sample { time_s: t, gyro_rad_s: w, acc_m_s2: [0.0, 0.1, 9.8] }
        })
        .collect();
    // (params, why)
    let p = Params::default();
    let cases = [
        (Params { bias: BiasMode::Auto, ..p }, "gyro auto: rest flags from the detector"),
        (Params { bias: BiasMode::None, ..p }, "gyro none: fast path, first and gap flags only"),
        (Params { mode: Mode::SixD, bias: BiasMode::Start, ..p }, "6d start"),
    ];
    for (p, why) in cases {
        let (mut out, mut flags) = (Vec::new(), Vec::new());
        reconstruct_flagged(&p, &samples, &mut out, &mut flags).unwrap();
        let mut r = Reconstructor::new(p);
        let step: Vec<u8> = samples.iter().map(|s| r.step(s).unwrap()).collect();
        assert_eq!(flags, step, "{why}");
        assert_eq!(flags[0] & FLAG_FIRST, FLAG_FIRST, "{why}: first");
        assert_eq!(flags[1000] & FLAG_GAP, FLAG_GAP, "{why}: gap");
        if p.bias == BiasMode::Auto {
            assert_eq!(flags[400] & FLAG_REST, FLAG_REST, "{why}: rest at 4 s");
        }
    }
}

#[test]
fn six_d_rest_bias_leaves_out_a_motions_onset() {
    // still 3 s, then the motion's first samples turn slower than the rest thresholds (2 deg/s) before it turns fast;
    // the detector still calls those samples rest, so the bias must not take them: 6d's bias just after the rest is
    // the still samples' mean, and heading (which no later motion corrects) keeps no trace of the onset
    let bias = [0.3f64.to_radians(), -0.2f64.to_radians(), 0.1f64.to_radians()];
    // (onset rate about z deg/s, onset samples, why)
    let cases = [
        (0.0f64, 0, "a clean rest end: the bias is the still samples' mean"),
        (1.5, 3, "three samples of onset at 1.5 deg/s, under the thresholds"),
        (1.2, 4, "four samples (one update period) of onset at 1.2 deg/s, straddling an update"),
    ];
    for (onset_dps, n_onset, why) in cases {
        let t_on = 3.0 + n_onset as f64 / 100.0;
        let rate = move |t: f64| {
            if t <= 3.0 {
                [0.0; 3]
            } else if t <= t_on {
                [0.0, 0.0, onset_dps.to_radians()]
            } else {
                [1.0, 0.3, 0.2]
            }
        };
        let (s, _) = simulate(100.0, 3.5, rate, bias, [0.0; 3], 0.0, 11);
        let mut r = Reconstructor::new(Params { mode: Mode::SixD, bias: BiasMode::Auto, ..Params::default() });
        let mut end = None;
        for (k, x) in s.iter().enumerate() {
            let f = r.step(x).unwrap();
            if end.is_none() && k > 200 && f & FLAG_REST == 0 {
                end = Some(k);
            }
            if end.is_some_and(|e| k == e + 8) {
                break;
            }
        }
        let b = r.state().bias_rad_s;
        let err_dps = (b[2] - bias[2]).abs().to_degrees();
        assert!(err_dps < 0.002, "{why}: z bias off by {err_dps:.4} deg/s just after the rest");
    }
}
