//! gait: the analysis on the virtual sensor's walks (firmware/ports/host, built with `make -C firmware sim`), whose
//! CSV carries the truth (step, bout, twist_deg per sample), and on bad input made by transforming those walks.
#![allow(clippy::type_complexity, clippy::needless_range_loop)] // case tables; 3-vector index loops
use pitatto_core::attitude::{Quat, E123};
use pitatto_core::gait::compare::{t975, welch};
use pitatto_core::gait::measures::twist_deg;
use pitatto_core::gait::{analyse, GaitError, GaitInput, GaitParams, GaitResult, SegmentKind, Stats, NO_WALKING};
use std::path::PathBuf;
use std::process::Command;
use std::sync::Once;

/// A walk from the virtual sensor, with its truth.
#[derive(Clone)]
struct Walk {
    t: Vec<f64>,
    gyro: Vec<f64>,
    accel: Vec<f64>,
    step: Vec<u32>,
    bout: Vec<u32>,
    twist: Vec<f64>,
    q: Vec<[f64; 4]>,
}

impl Walk {
    fn input(&self) -> GaitInput<'_> {
        GaitInput { t_s: &self.t, gyro_rad_s: &self.gyro, accel_m_s2: Some(&self.accel) }
    }

    /// Truth per bout (1, 2): the twist at heel strike (largest |twist|) of every step, in step order.
    fn truth_twists(&self, bout: u32) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        let mut cur = 0;
        for k in 0..self.t.len() {
            if self.bout[k] != bout || self.step[k] == 0 {
                continue;
            }
            let s = self.step[k] as usize;
            if s != cur {
                out.push(0.0);
                cur = s;
            }
            let last = out.last_mut().unwrap();
            if self.twist[k].abs() > last.abs() {
                *last = self.twist[k];
            }
        }
        out
    }

    /// The truth step and bout at time t.
    fn truth_at(&self, t: f64) -> (u32, u32) {
        let k = self.t.partition_point(|&x| x < t).min(self.t.len() - 1);
        (self.bout[k], self.step[k])
    }

    fn truncated(&self, end_s: f64) -> Walk {
        let n = self.t.partition_point(|&x| x < end_s);
        Walk {
            t: self.t[..n].to_vec(),
            gyro: self.gyro[..3 * n].to_vec(),
            accel: self.accel[..3 * n].to_vec(),
            step: self.step[..n].to_vec(),
            bout: self.bout[..n].to_vec(),
            twist: self.twist[..n].to_vec(),
            q: self.q[..n].to_vec(),
        }
    }

    /// Every vector rotated by the same rotation: the sensor strapped another way round.
    fn remounted(&self, r: &E123) -> Walk {
        let mut w = self.clone();
        let rot = |v: &mut [f64]| {
            for c in v.chunks_exact_mut(3) {
                let o = r.rotate([c[0], c[1], c[2]]);
                c.copy_from_slice(&o);
            }
        };
        rot(&mut w.gyro);
        rot(&mut w.accel);
        w
    }

    /// The same motion `k` times faster (time / k, rate x k, linear acceleration x k^2, gravity unchanged).
    fn faster(&self, k: f64) -> Walk {
        let mut w = self.clone();
        for (i, t) in w.t.iter_mut().enumerate() {
            *t = self.t[i] / k;
        }
        for g in w.gyro.iter_mut() {
            *g *= k;
        }
        for i in 0..self.t.len() {
            let [qw, qx, qy, qz] = self.q[i];
            let up = E123::from_quat(Quat { w: qw, x: qx, y: qy, z: qz }).rotate_inv([0.0, 0.0, 9.80665]);
            for j in 0..3 {
                let a = self.accel[3 * i + j];
                w.accel[3 * i + j] = (a - up[j]) * k * k + up[j];
            }
        }
        w
    }
}

fn sim_binary() -> PathBuf {
    static BUILD: Once = Once::new();
    let firmware = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("firmware");
    BUILD.call_once(|| {
        let ok = Command::new("make").args(["-s", "-C"]).arg(&firmware).arg("sim").status().map(|s| s.success());
        assert_eq!(ok.ok(), Some(true), "make -C firmware sim failed");
    });
    firmware.join("build").join("pitatto-sim")
}

/// Runs the virtual sensor and parses its CSV.
fn sim(args: &[&str]) -> Walk {
    let out = Command::new(sim_binary()).args(args).args(["--format", "csv"]).output().expect("run pitatto-sim");
    assert!(out.status.success(), "pitatto-sim {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut w = Walk { t: vec![], gyro: vec![], accel: vec![], step: vec![], bout: vec![], twist: vec![], q: vec![] };
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap_or(0.0)).collect();
        w.t.push(f[0]);
        w.gyro.extend_from_slice(&f[1..4]);
        w.accel.extend_from_slice(&f[4..7]);
        w.q.push([f[7], f[8], f[9], f[10]]);
        w.step.push(f[11] as u32);
        w.bout.push(f[12] as u32);
        w.twist.push(f[13]);
    }
    w
}

fn walk_twist(twist: f64, seed: u32) -> Walk {
    sim(&["--scenario", "walk-twist", "--twist", &twist.to_string(), "--seed", &seed.to_string()])
}

fn run(w: &Walk) -> GaitResult {
    analyse(&GaitParams::default(), &w.input()).expect("analyse")
}

/// Checks the targets on one walk: two bouts, 15 +- 1 swings each, every kept step inside the right truth step,
/// mean twist within 2 deg of the truth's, and the comparison.
fn check_walk(w: &Walk, twist: f64, why: &str) -> GaitResult {
    let r = run(w);
    assert_eq!(r.bouts.len(), 2, "{why}: bouts; findings {:?}", r.findings);
    for (b, bout) in r.bouts.iter().enumerate() {
        let truth = w.truth_twists(b as u32 + 1);
        let swings = bout.steps.len() + bout.excluded_steps;
        assert!((swings as i64 - truth.len() as i64).abs() <= 1, "{why}: bout {b}: {swings} swings vs {}", truth.len());
        assert_eq!(bout.excluded_steps, 2, "{why}: bout {b}: first and last left out");
        let mut err_sum = 0.0;
        for s in &bout.steps {
            let (tb, ts) = w.truth_at(s.mid_swing_s);
            assert_eq!(tb, b as u32 + 1, "{why}: step at {} s lies in truth bout {tb}", s.mid_swing_s);
            assert!(ts >= 1, "{why}: step at {} s is not inside a truth step", s.mid_swing_s);
            err_sum += s.twist_deg - truth[ts as usize - 1];
            assert!(s.toe_off_s < s.mid_swing_s && s.mid_swing_s < s.heel_strike_s, "{why}: event order");
            assert!((0.8..1.5).contains(&s.stride_time_s), "{why}: stride {} s", s.stride_time_s);
            assert!((50.0..90.0).contains(&s.swing_range_deg), "{why}: swing range {}", s.swing_range_deg);
            assert!(s.deviation_deg.abs() < 10.0, "{why}: deviation {}", s.deviation_deg);
        }
        let mean_err = err_sum / bout.steps.len() as f64;
        assert!(mean_err.abs() <= 2.0, "{why}: bout {b}: mean twist error {mean_err:.2} deg");
    }
    // walk-twist twists bout 1 only; bout 2 is the "consciously straight" walk
    assert!((r.bouts[0].twist_deg.mean - twist).abs() <= 2.0, "{why}: bout 0 twist {}", r.bouts[0].twist_deg.mean);
    assert!(r.bouts[1].twist_deg.mean.abs() <= 2.0, "{why}: bout 1 twist {}", r.bouts[1].twist_deg.mean);
    r
}

#[test]
fn walks_meet_the_targets() {
    // (twist deg, seed, why)
    let cases: &[(f64, u32, &str)] = &[
        (10.0, 1, "the paper's case: 10 deg habitual twist, then a straight walk"),
        (5.0, 2, "5 deg must be told apart from the straight walk"),
        (5.0, 7, "5 deg, another seed (stride and bias variability)"),
        (15.0, 3, "the top of the swept range"),
        (0.0, 4, "no twist at all: both bouts near 0"),
        (-8.0, 5, "twist the other way: the sign is kept"),
    ];
    for &(twist, seed, why) in cases {
        let r = check_walk(&walk_twist(twist, seed), twist, why);
        let c = r.comparison.expect("comparison of the two bouts");
        assert_eq!((c.a, c.b), (0, 1), "{why}");
        if twist.abs() >= 5.0 {
            assert!(c.distinct, "{why}: {twist} deg not told apart: {c:?}");
            assert!((c.twist_diff_deg - twist).abs() <= 2.0, "{why}: diff {}", c.twist_diff_deg);
        }
        assert!(c.twist_diff_ci95_deg[0] <= c.twist_diff_deg && c.twist_diff_deg <= c.twist_diff_ci95_deg[1], "{why}");
    }
}

#[test]
fn segments_follow_the_protocol() {
    // stand, walk, stand, turn, stand, walk, stand
    let r = run(&walk_twist(10.0, 1));
    let kinds: Vec<SegmentKind> = r.segments.iter().map(|s| s.kind).filter(|k| *k != SegmentKind::Other).collect();
    use SegmentKind::*;
    assert_eq!(kinds, vec![Rest, Walk, Rest, Turn, Rest, Walk, Rest], "segments {:?}", r.segments);
    for w in r.segments.windows(2) {
        assert_eq!(w[0].end_s, w[1].start_s, "contiguous");
        assert!(w[0].start_s < w[0].end_s, "ordered");
    }
    let m = r.mounting.expect("mounting");
    assert!((m.long_axis[0] - 1.0).abs() < 1e-3, "standing, the model's shank is along sensor +x: {:?}", m.long_axis);
    assert!((m.sagittal_axis[2] + 1.0).abs() < 0.02, "forward swing is a negative z rate: {:?}", m.sagittal_axis);
    assert!(m.confidence > 0.8, "a clean planar swing: confidence {}", m.confidence);
}

/// Every number of a result is finite (nonsense never leaves the analysis).
fn assert_finite(r: &GaitResult, why: &str) {
    let mut all: Vec<f64> = Vec::new();
    for s in &r.segments {
        all.extend([s.start_s, s.end_s]);
    }
    for b in &r.bouts {
        all.extend([b.start_s, b.end_s]);
        for st in [b.twist_deg, b.deviation_deg, b.swing_range_deg, b.stride_time_s] {
            all.extend([st.mean, st.sd]);
        }
        for s in &b.steps {
            all.extend([s.toe_off_s, s.mid_swing_s, s.heel_strike_s, s.twist_deg, s.deviation_deg]);
            all.extend([s.swing_range_deg, s.stride_time_s]);
        }
    }
    if let Some(m) = r.mounting {
        all.extend(m.long_axis.iter().chain(&m.sagittal_axis).copied().chain([m.confidence]));
    }
    if let Some(c) = r.comparison {
        all.extend([c.twist_diff_deg, c.swing_diff_deg]);
        all.extend(c.twist_diff_ci95_deg.iter().chain(&c.swing_diff_ci95_deg));
    }
    assert!(all.iter().all(|x| x.is_finite()), "{why}: a number is not finite");
    let json = r.to_json();
    assert!(!json.contains("NaN") && !json.contains("inf"), "{why}: JSON {json}");
}

/// True if a finding contains `words` ("" matches anything, findings or none).
fn has(r: &GaitResult, words: &str) -> bool {
    words.is_empty() || r.findings.iter().any(|f| f.contains(words))
}

#[test]
fn bad_sessions_give_clear_findings() {
    let base = walk_twist(10.0, 1);
    let still = sim(&["--scenario", "standstill", "--seconds", "20"]);
    let upside_down = E123 { e: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] }; // 180 deg about y
                                                                                         // (walk, bouts expected, a finding that must be there, why)
    let cases: Vec<(Walk, usize, &str, &str)> = vec![
        (still.clone(), 0, NO_WALKING, "standing only: nothing to analyse, and it says so"),
        (still, 0, "hardly moved", "standing only: why no axes"),
        (base.faster(1.9), 0, "looks like running", "the walk 1.9 x faster (stride 0.59 s) is running, not analysed"),
        (base.faster(1.9), 0, NO_WALKING, "running alone: no walking bouts"),
        (base.truncated(12.9), 1, "ends mid-step", "cut in mid-swing of bout 1: the cut step is left out"),
        (base.truncated(4.0), 0, NO_WALKING, "cut during the first step: no bout"),
        (base.remounted(&upside_down), 2, "upside down", "strapped upside down: still two bouts, and it says so"),
        (base.truncated(44.0), 2, "", "cut in the last stance of bout 2: both bouts"),
        (Walk { accel: vec![0.0; base.accel.len()], ..base.clone() }, 0, "reads zero", "a dead accelerometer (all 0)"),
    ];
    for (w, bouts, finding, why) in cases {
        let r = run(&w);
        assert_eq!(r.bouts.len(), bouts, "{why}: findings {:?}", r.findings);
        assert!(has(&r, finding), "{why}: findings {:?}", r.findings);
        assert_finite(&r, why);
    }
}

#[test]
fn the_session_may_start_mid_step() {
    let base = walk_twist(10.0, 1);
    let n0 = base.t.partition_point(|&x| x < 5.0); // in the swing of step 2 of bout 1
    let w = Walk {
        t: base.t[n0..].to_vec(),
        gyro: base.gyro[3 * n0..].to_vec(),
        accel: base.accel[3 * n0..].to_vec(),
        step: base.step[n0..].to_vec(),
        bout: base.bout[n0..].to_vec(),
        twist: base.twist[n0..].to_vec(),
        q: base.q[n0..].to_vec(),
    };
    let r = run(&w);
    assert!(has(&r, "starts mid-step"), "{:?}", r.findings);
    assert_eq!(r.bouts.len(), 2, "the rest of bout 1 and bout 2: {:?}", r.findings);
    assert!((r.bouts[0].twist_deg.mean - 10.0).abs() < 2.0, "bout 1's twist is still measured");
    assert_finite(&r, "starts mid-step");
}

#[test]
fn any_mounting_gives_the_same_measures() {
    let base = walk_twist(10.0, 3);
    let r0 = run(&base);
    let tilt = E123::from_quat(Quat::from_rotvec([0.7, -1.9, 2.4]));
    // (rotation of the sensor, why)
    let cases: Vec<(E123, &str)> = vec![
        (E123 { e: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] }, "upside down (180 deg about y)"),
        (E123 { e: [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]] }, "sideways (90 deg about z)"),
        (tilt, "an arbitrary orientation"),
    ];
    for (rot, why) in cases {
        let r = run(&base.remounted(&rot));
        assert_eq!(r.bouts.len(), 2, "{why}");
        for (a, b) in r.bouts.iter().zip(&r0.bouts) {
            assert_eq!(a.steps.len(), b.steps.len(), "{why}: same steps");
            assert!((a.twist_deg.mean - b.twist_deg.mean).abs() < 0.05, "{why}: twist {a:?} vs {b:?}");
            assert!((a.swing_range_deg.mean - b.swing_range_deg.mean).abs() < 0.05, "{why}: swing range");
        }
        let m = r.mounting.unwrap();
        let want = rot.rotate([1.0, 0.0, 0.0]);
        let d = (0..3).map(|i| (m.long_axis[i] - want[i]).abs()).fold(0.0, f64::max);
        assert!(d < 1e-2, "{why}: long axis {:?} want {want:?}", m.long_axis);
    }
}

#[test]
fn user_long_axis_and_missing_accelerometer() {
    let w = walk_twist(10.0, 2);
    let gyro_only = GaitInput { t_s: &w.t, gyro_rad_s: &w.gyro, accel_m_s2: None };
    // (params, bouts, finding, why)
    let user = GaitParams { long_axis: Some([2.0, 0.0, 0.0]), ..GaitParams::default() };
    let cases: Vec<(GaitParams, usize, &str, &str)> = vec![
        (GaitParams::default(), 0, "no accelerometer", "gyro only, no axis given: it cannot find the long axis"),
        (user, 2, "", "gyro only with the long axis given (any length): analysed"),
    ];
    for (p, bouts, finding, why) in cases {
        let r = analyse(&p, &gyro_only).unwrap();
        assert_eq!(r.bouts.len(), bouts, "{why}: {:?}", r.findings);
        assert!(has(&r, finding), "{why}: {:?}", r.findings);
        assert_finite(&r, why);
    }
    let r = analyse(&user, &gyro_only).unwrap();
    assert_eq!(r.mounting.unwrap().source, pitatto_core::gait::MountingSource::User, "the caller's axis is used");
    assert!((r.bouts[0].twist_deg.mean - 10.0).abs() < 2.0, "twist from the caller's axis");
}

#[test]
fn compare_option() {
    let w = walk_twist(5.0, 4);
    // (compare, comparison present, finding, why)
    let cases: &[(Option<(usize, usize)>, bool, &str, &str)] = &[
        (None, true, "", "two bouts: the first two are compared by default"),
        (Some((1, 0)), true, "", "the other way round"),
        (Some((0, 2)), false, "cannot compare bouts 0 and 2", "a bout that does not exist"),
        (Some((1, 1)), false, "must differ", "a bout with itself"),
    ];
    for &(compare, present, finding, why) in cases {
        let r = analyse(&GaitParams { compare, ..GaitParams::default() }, &w.input()).unwrap();
        assert_eq!(r.comparison.is_some(), present, "{why}");
        assert!(has(&r, finding), "{why}: {:?}", r.findings);
        if let (Some(c), Some((a, b))) = (r.comparison, compare) {
            assert_eq!((c.a, c.b), (a, b), "{why}");
            let sign = if a == 0 { 1.0 } else { -1.0 };
            assert!((c.twist_diff_deg - sign * 5.0).abs() < 2.0, "{why}: {c:?}");
        }
    }
}

#[test]
fn malformed_input_is_an_error() {
    let t = [0.0, 0.01, 0.02];
    let g = [0.0; 9];
    let mut nan = g;
    nan[4] = f64::NAN;
    let back = [0.0, 0.02, 0.01];
    // (t, gyro, accel, long axis, why)
    let cases: Vec<(&[f64], &[f64], Option<&[f64]>, Option<[f64; 3]>, &str)> = vec![
        (&t, &g[..8], None, None, "gyro one value short"),
        (&t, &g, Some(&g[..6]), None, "accelerometer of the wrong length"),
        (&t, &nan, None, None, "NaN in the gyro"),
        (&back, &g, None, None, "time goes backwards"),
        (&t, &g, None, Some([0.0, 0.0, 0.0]), "a zero long axis"),
        (&t, &g, None, Some([f64::INFINITY, 0.0, 0.0]), "an infinite long axis"),
    ];
    for (t, gyro, accel, long_axis, why) in cases {
        let p = GaitParams { long_axis, ..GaitParams::default() };
        let e = analyse(&p, &GaitInput { t_s: t, gyro_rad_s: gyro, accel_m_s2: accel });
        assert!(e.is_err(), "{why}: {e:?}");
        let msg = e.unwrap_err().to_string();
        assert!(msg.starts_with("gait: "), "{why}: {msg}");
    }
    let e = analyse(&GaitParams::default(), &GaitInput { t_s: &back, gyro_rad_s: &g, accel_m_s2: None });
    assert!(matches!(e, Err(GaitError::Sample(_))), "the bad sample is named");
}

#[test]
fn tiny_and_noisy_sessions_never_panic() {
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    // (samples, gyro scale rad/s, why)
    let cases: &[(usize, f64, &str)] = &[
        (0, 0.0, "empty"),
        (1, 0.0, "one sample"),
        (50, 3.0, "half a second"),
        (3000, 8.0, "30 s of violent noise"),
        (3000, 0.01, "30 s of sensor noise at rest"),
    ];
    for &(n, scale, why) in cases {
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let g: Vec<f64> = (0..3 * n).map(|_| scale * next()).collect();
        let a: Vec<f64> = (0..3 * n).map(|i| if i % 3 == 0 { 9.80665 } else { 0.0 } + scale * next()).collect();
        let r = analyse(&GaitParams::default(), &GaitInput { t_s: &t, gyro_rad_s: &g, accel_m_s2: Some(&a) }).unwrap();
        assert!(r.bouts.is_empty(), "{why}: no walking in noise");
        assert!(has(&r, NO_WALKING), "{why}: {:?}", r.findings);
        assert_finite(&r, why);
    }
}

#[test]
fn twist_is_the_rotation_about_the_long_axis() {
    let x = [1.0, 0.0, 0.0];
    let rz = |deg: f64| E123::from_quat(Quat::from_rotvec([0.0, 0.0, deg.to_radians()]));
    let rx = |deg: f64| E123::from_quat(Quat::from_rotvec([deg.to_radians(), 0.0, 0.0]));
    // (from, to, twist deg, why)
    let cases: Vec<(E123, E123, f64, &str)> = vec![
        (E123::IDENTITY, rz(70.0), 0.0, "a pure sagittal swing has no twist"),
        (E123::IDENTITY, rx(10.0), 10.0, "a pure twist"),
        (E123::IDENTITY, rz(-65.0).mul(&rx(12.0)), 12.0, "swing then twist in the sensor frame: the twist alone"),
        (rz(-44.0), rz(21.0).mul(&rx(-7.0)), -7.0, "from toe-off to heel strike, negative twist"),
        (rx(3.0), rz(30.0).mul(&rx(8.0)), 5.0, "twist at toe-off is subtracted"),
        (E123::IDENTITY, rx(179.0), 179.0, "large twist keeps its sign"),
    ];
    for (a, b, want, why) in cases {
        let got = twist_deg(&a, &b, x);
        assert!((got - want).abs() < 1e-9, "{why}: got {got} want {want}");
    }
}

#[test]
fn welch_interval() {
    // (df, t 0.975, tolerance, why)
    let cases: &[(f64, f64, f64, &str)] = &[
        (1.0, 12.7062, 1e-4, "table, first row"),
        (5.0, 2.5706, 1e-4, "table"),
        (24.0, 2.0639, 1e-4, "Welch df of two bouts of 13"),
        (7.5, 2.3330, 1e-3, "fractional df: between the table's rows"),
        (3.5327, 2.9275, 5e-3, "small fractional df: the least accurate part of the table"),
        (40.0, 2.0211, 1e-4, "expansion above the table"),
        (1e9, 1.95996, 1e-4, "very large df: the normal quantile"),
        (0.3, 12.7062, 1e-4, "below 1: taken as 1"),
    ];
    for &(df, want, tol, why) in cases {
        let got = t975(df);
        assert!((got - want).abs() < tol, "{why}: t975({df}) = {got}, want {want}");
    }
    // a = 1 2 3 4 5 (mean 3, var 2.5), b = 2 4 6 (mean 4, var 4): se^2 = 0.5 + 4/3, Welch df = 3.5327,
    // t = 2.9275 (numerical integration of the t density), half-width 2.9275 x 1.3540 = 3.9638
    let a = Stats::of([1.0, 2.0, 3.0, 4.0, 5.0].into_iter());
    let b = Stats::of([2.0, 4.0, 6.0].into_iter());
    let (d, ci) = welch(a, b);
    assert!((d + 1.0).abs() < 1e-12, "difference of means");
    assert!((ci[0] + 4.9638).abs() < 0.02 && (ci[1] - 2.9638).abs() < 0.02, "Welch interval {ci:?}");
    let z = Stats { mean: 2.0, sd: 0.0, n: 5 };
    assert_eq!(welch(z, Stats { mean: 1.0, sd: 0.0, n: 4 }), (1.0, [1.0, 1.0]), "no spread: a point interval");
}
