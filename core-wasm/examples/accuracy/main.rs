//! `npm run bench -- accuracy [DIR]`: every reconstruction mode on the BROAD trials, with the plain and
//! VQF baselines side by side, one metric code for all. Run through web/tools/bench.mjs, which also runs
//! VQF (PyPI `vqf`) in its own venv and passes `--vqf DIR`; alone:
//!   cargo run --release --example accuracy -- [DIR] [--vqf DIR] [--modes a,b,..]
//! DIR holds the trials as .csv or .csv.gz (BROAD: Laidig, Caruso, Cereatti, Seel, Data 2021, CC BY 4.0).
//! After the BROAD tables come the recordings of derive.rs (cut in motion, rests removed, the virtual sensor's
//! long walks with `--sim PATH`), with a per-trial count of where offline is worse than online.
//! `--write-derived DIR` writes those recordings as CSV (for the VQF baseline) and exits.
//! Last comes a second scoring of the same estimates, after the published one and apart from it: each recording's
//! reference resampled at its IMU-to-reference lag, measured from the raw gyro and reference alone, plus the half
//! sample by which every method's step centres a rate before its sample (lag.rs).
//! After it, the gyro against each lag-aligned reference (gyrofit.rs): a 3x3 fit, the reference mount's bending under
//! load, and a third scoring of the same estimates against the aligned reference with that bending taken off. Then,
//! on the virtual waves, the learned bias and gain against the bias the sim's truth implies (truebias.rs). Last, the
//! calibration of the reported inclination uncertainty (uncertainty.rs); `--uncertainty-only` prints just that.
//!
//! Metrics, per trial and as means over trials:
//! - W10, W60: registration instants every 1 s from the first moving sample while moving (reference valid at both
//!   ends); error angle between estimated and reference relative rotation R(t0)^T R(t0+W), mean over instants, deg.
//!   W60h: the heading part of that error (about the reference's vertical).
//! - tot, inc: start the estimate from the reference at the first valid sample; RMS over moving valid samples of the
//!   total error angle and of the inclination error 2 acos sqrt(w^2 + z^2) of q_est q_ref^-1, deg.
//! - inc_hf: inclination RMS after removing only the constant heading offset over the last second of the initial
//!   rest (the heading-free alignment).
//! - end10: inc_hf over the last 10 s of the recording only (where a recording that stops in motion goes wrong).
//! - tune / check: the same means over the even-numbered and the odd-numbered trials; the 6d parameters were set on
//!   the even half, so the odd half shows whether they generalise.
#![allow(clippy::needless_range_loop)]
// under `cargo test` only the modules' tests run, not main
#![cfg_attr(test, allow(dead_code))]
use pitatto_core::attitude::{Quat, Rodrigues};
use pitatto_core::reconstruct::{reconstruct, BiasMode, Mode, Params, Sample};
use std::io::Read;

mod derive;
mod gyrofit;
mod lag;
mod truebias;
mod uncertainty;

pub struct Trial {
    pub name: String,
    pub t: Vec<f64>,
    pub samples: Vec<Sample>,
    pub qref: Vec<Option<Quat>>,
    pub moving: Vec<bool>,
}

fn read_text(path: &str) -> String {
    if path.ends_with(".gz") {
        let out = std::process::Command::new("gzip").arg("-dc").arg(path).output().expect("run gzip -dc");
        assert!(out.status.success(), "gzip -dc {path} failed");
        String::from_utf8(out.stdout).expect("utf8")
    } else {
        let mut s = String::new();
        std::fs::File::open(path).expect("open").read_to_string(&mut s).expect("read");
        s
    }
}

fn load(path: &str) -> Trial {
    let text = read_text(path);
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |n: &str| head.iter().position(|h| h.trim() == n).unwrap_or_else(|| panic!("{path}: no column {n}"));
    let ids: Vec<usize> =
        ["t", "gx", "gy", "gz", "ax", "ay", "az", "qw", "qx", "qy", "qz", "moving"].iter().map(|n| col(n)).collect();
    let mut tr = Trial { name: String::new(), t: vec![], samples: vec![], qref: vec![], moving: vec![] };
    let mut f = vec![0.0; head.len()];
    for line in lines {
        if line.is_empty() {
            continue;
        }
        for (i, v) in line.split(',').enumerate() {
            f[i] = if v == "nan" { f64::NAN } else { v.parse().unwrap_or(f64::NAN) };
        }
        let g = |k: usize| f[ids[k]];
        tr.t.push(g(0));
        tr.samples.push(Sample { time_s: g(0), gyro_rad_s: [g(1), g(2), g(3)], acc_m_s2: [g(4), g(5), g(6)] });
        let q = Quat { w: g(7), x: g(8), y: g(9), z: g(10) };
        tr.qref.push(if q.w.is_finite() { Some(q.normalised()) } else { None });
        tr.moving.push(g(11) > 0.5);
    }
    let base = path.rsplit('/').next().unwrap();
    tr.name = base.trim_end_matches(".gz").trim_end_matches(".csv").to_string();
    tr
}

fn load_quats(path: &str) -> Vec<Quat> {
    read_text(path)
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            Quat { w: v[0], x: v[1], y: v[2], z: v[3] }
        })
        .collect()
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// Heading (about z) and inclination angles (rad) of a reference-frame error quaternion.
fn split(e: Quat) -> (f64, f64) {
    let (w, z) = if e.w < 0.0 { (-e.w, -e.z) } else { (e.w, e.z) };
    let inc = 2.0 * (w * w + z * z).sqrt().min(1.0).acos();
    let head = 2.0 * z.atan2(w);
    (head.abs(), inc)
}

struct Metrics {
    w10: f64,
    w10h: f64,
    w60: f64,
    w60h: f64,
    tot: f64,
    inc: f64,
    inc_hf: f64,
    end10: f64,
}

fn window(tr: &Trial, q: &[Quat], w_s: f64) -> (f64, f64) {
    let n = tr.t.len();
    let mut dts: Vec<f64> = tr.t.windows(2).map(|w| w[1] - w[0]).collect();
    dts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let fs = 1.0 / dts[dts.len() / 2];
    let nw = (w_s * fs).round() as usize;
    let fm = tr.moving.iter().position(|&m| m).unwrap_or(n);
    let (mut sum, mut sumh, mut cnt) = (0.0, 0.0, 0usize);
    let mut k = 0usize;
    loop {
        let i0 = (fm as f64 + k as f64 * fs).round() as usize;
        k += 1;
        let i1 = i0 + nw;
        if i1 >= n {
            break;
        }
        if !tr.moving[i0] {
            continue;
        }
        let (Some(r0), Some(r1)) = (tr.qref[i0], tr.qref[i1]) else { continue };
        let re = q[i0].conj().mul(q[i1]);
        let rr = r0.conj().mul(r1);
        let e = rr.conj().mul(re); // sensor frame at t0+W
        sum += e.angle();
        // heading part: the error expressed in the reference frame at t0+W
        let ew = r1.mul(e).mul(r1.conj());
        sumh += split(ew).0;
        cnt += 1;
    }
    (deg(sum / cnt as f64), deg(sumh / cnt as f64))
}

/// RMS of the total and inclination error over the moving samples with time >= `from_s`.
fn whole(tr: &Trial, q: &[Quat], heading_only: bool, from_s: f64) -> (f64, f64) {
    let a = if heading_only {
        let fm = tr.moving.iter().position(|&m| m).unwrap_or(tr.t.len());
        let mut dts: Vec<f64> = tr.t.windows(2).map(|w| w[1] - w[0]).collect();
        dts.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let fs = 1.0 / dts[dts.len() / 2];
        let from = fm.saturating_sub(fs as usize);
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in from..fm {
            if let Some(r) = tr.qref[i] {
                let e = r.mul(q[i].conj());
                let h = 2.0 * e.z.atan2(e.w);
                sx += h.cos();
                sy += h.sin();
            }
        }
        let h = sy.atan2(sx);
        Quat { w: (0.5 * h).cos(), x: 0.0, y: 0.0, z: (0.5 * h).sin() }
    } else {
        let iv = tr.qref.iter().position(|r| r.is_some()).unwrap();
        tr.qref[iv].unwrap().mul(q[iv].conj())
    };
    let (mut st, mut si, mut n) = (0.0, 0.0, 0usize);
    for i in 0..q.len() {
        if !tr.moving[i] || tr.t[i] < from_s {
            continue;
        }
        let Some(r) = tr.qref[i] else { continue };
        let e = a.mul(q[i]).mul(r.conj());
        let t = e.angle();
        let (_, inc) = split(e);
        st += t * t;
        si += inc * inc;
        n += 1;
    }
    (deg((st / n as f64).sqrt()), deg((si / n as f64).sqrt()))
}

fn metrics(tr: &Trial, q: &[Quat]) -> Metrics {
    let (w10, w10h) = window(tr, q, 10.0);
    let (w60, w60h) = window(tr, q, 60.0);
    let (tot, inc) = whole(tr, q, false, f64::NEG_INFINITY);
    let (_, inc_hf) = whole(tr, q, true, f64::NEG_INFINITY);
    let (_, end10) = whole(tr, q, true, tr.t.last().unwrap() - 10.0);
    Metrics { w10, w10h, w60, w60h, tot, inc, inc_hf, end10 }
}

fn mode_params(name: &str, base: &Params) -> Option<Params> {
    let mut p = *base;
    let parts: Vec<&str> = name.split('-').collect();
    match parts[0] {
        "gyro" => {
            p.mode = Mode::Gyro;
            p.rodrigues = if parts[1] == "onesine" { Rodrigues::OneSine } else { Rodrigues::Exact };
            p.bias = bias(parts[2]);
        }
        "6d" => {
            p.mode = Mode::SixD;
            p.bias = if parts.len() > 1 { bias(parts[1]) } else { BiasMode::Auto };
        }
        _ => return None,
    }
    Some(p)
}

fn bias(s: &str) -> BiasMode {
    match s {
        "none" => BiasMode::None,
        "start" => BiasMode::Start,
        "auto" => BiasMode::Auto,
        "offline" => BiasMode::Offline,
        _ => panic!("bias {s}"),
    }
}

fn run_mode(mode: &str, tr: &Trial, base: &Params, vqf: &str) -> Vec<Quat> {
    if let Some(tag) = mode.strip_prefix("vqf-") {
        return load_quats(&format!("{vqf}/{}.{tag}.csv", tr.name));
    }
    let mut out = Vec::new();
    if mode == "plain" {
        // exact integration after removing the mean gyro of the first 5 s of rest
        let (mut b, mut n) = ([0.0; 3], 0.0);
        for s in tr.samples.iter().filter(|s| s.time_s < tr.t[0] + 5.0) {
            for i in 0..3 {
                b[i] += s.gyro_rad_s[i];
            }
            n += 1.0;
        }
        let ss: Vec<Sample> = tr
            .samples
            .iter()
            .map(|s| Sample {
                gyro_rad_s: [s.gyro_rad_s[0] - b[0] / n, s.gyro_rad_s[1] - b[1] / n, s.gyro_rad_s[2] - b[2] / n],
                ..*s
            })
            .collect();
        let p = Params { mode: Mode::Gyro, bias: BiasMode::None, rodrigues: Rodrigues::Exact, ..*base };
        reconstruct(&p, &ss, &mut out).expect("plain");
    } else {
        let p = mode_params(mode, base).unwrap_or_else(|| panic!("unknown mode {mode}"));
        reconstruct(&p, &tr.samples, &mut out).expect("reconstruct");
    }
    out.iter().map(|e| e.to_quat()).collect()
}

fn usage_exit(message: &str) -> ! {
    eprintln!("accuracy: {message}");
    eprintln!("usage: accuracy DIR [--vqf DIR] [--sim PATH] [--modes a,b,..] [--write-derived OUT] [--uncertainty-only]   (DIR: the BROAD trials, .csv or .csv.gz)");
    std::process::exit(2);
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut data: Option<String> = None;
    let mut vqf: Option<String> = None;
    let mut sim: Option<String> = None;
    let mut write_derived: Option<String> = None;
    let mut uncertainty_only = false;
    let mut modes: Vec<String> = [
        "plain",
        "gyro-exact-none",
        "gyro-exact-start",
        "gyro-exact-auto",
        "gyro-exact-offline",
        "gyro-onesine-none",
        "gyro-onesine-start",
        "gyro-onesine-auto",
        "gyro-onesine-offline",
        "6d",
        "6d-offline",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--vqf" => vqf = Some(args.next().unwrap_or_else(|| usage_exit("--vqf needs a folder"))),
            "--sim" => sim = Some(args.next().unwrap_or_else(|| usage_exit("--sim needs the path of pitatto-sim"))),
            "--write-derived" => {
                write_derived = Some(args.next().unwrap_or_else(|| usage_exit("--write-derived needs a folder")))
            }
            "--uncertainty-only" => uncertainty_only = true,
            "--modes" => {
                modes = args
                    .next()
                    .unwrap_or_else(|| usage_exit("--modes needs a list"))
                    .split(',')
                    .map(String::from)
                    .collect()
            }
            _ if a.starts_with('-') => usage_exit(&format!("unknown option '{a}'")),
            _ if data.is_none() => data = Some(a),
            _ => usage_exit(&format!("one data folder only (got '{a}' too)")),
        }
    }
    let Some(data) = data else { usage_exit("name the folder of BROAD trials") };
    if vqf.is_some() {
        modes.push("vqf-online".into());
        modes.push("vqf-offline".into());
    }
    let vqf = vqf.unwrap_or_default();
    for m in &modes {
        if !m.starts_with("vqf-") && m != "plain" && mode_params(m, &Params::default()).is_none() {
            usage_exit(&format!("unknown mode '{m}'"));
        }
    }
    let mut files: Vec<String> = match std::fs::read_dir(&data) {
        Ok(dir) => dir
            .filter_map(|e| e.ok().map(|e| e.path().to_string_lossy().to_string()))
            .filter(|p| p.ends_with(".csv") || p.ends_with(".csv.gz"))
            .collect(),
        Err(e) => usage_exit(&format!("cannot read '{data}': {e}")),
    };
    files.sort();
    if files.is_empty() {
        usage_exit(&format!("no .csv or .csv.gz trials in '{data}'"));
    }
    let base = Params::default();
    let trials: Vec<Trial> = files.iter().map(|f| load(f)).collect();
    let derived = derived_sets(&trials, sim.as_deref());
    if let Some(out) = write_derived {
        std::fs::create_dir_all(&out).unwrap_or_else(|e| usage_exit(&format!("cannot create '{out}': {e}")));
        for (_, set) in &derived {
            for tr in set {
                derive::write_csv(tr, &out).unwrap_or_else(|e| usage_exit(&format!("cannot write into '{out}': {e}")));
            }
        }
        eprintln!(
            "[accuracy] wrote {} derived recordings to {out}",
            derived.iter().map(|(_, s)| s.len()).sum::<usize>()
        );
        return;
    }
    let uncertainty = || {
        let short = ["cuts", "rests removed", "walks"];
        let mut sets: Vec<(&str, &[Trial])> = vec![("BROAD", &trials)];
        sets.extend(derived.iter().zip(short).map(|((_, set), name)| (name, &set[..])));
        uncertainty::section(&sets, &base);
    };
    if uncertainty_only {
        uncertainty();
        return;
    }
    println!("BROAD (Laidig, Caruso, Cereatti, Seel, Data 2021, CC BY 4.0): {} trials from {data}", trials.len());
    let lags: Vec<Option<(f64, f64, f64)>> = trials.iter().map(lag::measure).collect();
    let aligned: Vec<Trial> =
        trials.iter().zip(&lags).map(|(t, l)| lag::aligned(t, l.map_or(0.0, |l| lag::scoring_shift(l.0)))).collect();
    // the gyro against the reference at the lag itself, where the two rates match (gyrofit.rs)
    let rate_aligned: Vec<Trial> =
        trials.iter().zip(&lags).map(|(t, l)| lag::aligned(t, l.map_or(0.0, |l| l.0))).collect();
    let bends: Vec<Option<(f64, f64)>> = rate_aligned.iter().map(gyrofit::measure_compliance).collect();
    let unbent: Vec<Trial> =
        aligned.iter().zip(&bends).map(|(a, c)| gyrofit::unbent(a, c.unwrap_or((0.0, 0.0)))).collect();
    let mut per: Vec<(String, Vec<Metrics>)> = Vec::new();
    let (mut per_aligned, mut per_unbent): (Vec<Vec<Metrics>>, Vec<Vec<Metrics>>) = (Vec::new(), Vec::new());
    for m in &modes {
        let (mut ms, mut al, mut ub) = (Vec::new(), Vec::new(), Vec::new());
        for ((t, a), u) in trials.iter().zip(&aligned).zip(&unbent) {
            let q = run_mode(m, t, &base, &vqf);
            ms.push(metrics(t, &q));
            al.push(metrics(a, &q));
            ub.push(metrics(u, &q));
        }
        per.push((m.clone(), ms));
        per_aligned.push(al);
        per_unbent.push(ub);
    }
    let mean = |ms: &[Metrics], f: &dyn Fn(&Metrics) -> f64, sel: &dyn Fn(usize) -> bool| {
        let v: Vec<f64> = ms.iter().enumerate().filter(|(i, _)| sel(*i)).map(|(_, x)| f(x)).collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let all = |_: usize| true;
    let tune = |i: usize| i % 2 == 0;
    let check = |i: usize| i % 2 == 1;
    for (m, ms) in &per {
        println!(
            "\n## {m}\n{:40} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
            "trial", "W10", "W10h", "W60", "W60h", "tot", "inc", "inc_hf"
        );
        for (t, x) in trials.iter().zip(ms) {
            println!(
                "{:40} {:6.2} {:6.2} {:6.2} {:6.2} {:6.2} {:6.2} {:6.2}",
                t.name, x.w10, x.w10h, x.w60, x.w60h, x.tot, x.inc, x.inc_hf
            );
        }
        println!(
            "{:40} {:6.2} {:6.2} {:6.2} {:6.2} {:6.2} {:6.2} {:6.2}",
            "mean",
            mean(ms, &|x| x.w10, &all),
            mean(ms, &|x| x.w10h, &all),
            mean(ms, &|x| x.w60, &all),
            mean(ms, &|x| x.w60h, &all),
            mean(ms, &|x| x.tot, &all),
            mean(ms, &|x| x.inc, &all),
            mean(ms, &|x| x.inc_hf, &all),
        );
    }
    println!("\n## means over {} trials (deg); tune = even trials, check = odd trials", trials.len());
    println!(
        "{:24} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | tune W10 W60 inc | check W10 W60 inc",
        "mode", "W10", "W60", "W60h", "tot", "inc", "inc_hf"
    );
    for (m, ms) in &per {
        println!(
            "{:24} {:6.2} {:6.2} {:6.2} | {:6.2} {:6.2} {:6.2} | {:5.2} {:5.2} {:5.2} | {:5.2} {:5.2} {:5.2}",
            m,
            mean(ms, &|x| x.w10, &all),
            mean(ms, &|x| x.w60, &all),
            mean(ms, &|x| x.w60h, &all),
            mean(ms, &|x| x.tot, &all),
            mean(ms, &|x| x.inc, &all),
            mean(ms, &|x| x.inc_hf, &all),
            mean(ms, &|x| x.w10, &tune),
            mean(ms, &|x| x.w60, &tune),
            mean(ms, &|x| x.inc, &tune),
            mean(ms, &|x| x.w10, &check),
            mean(ms, &|x| x.w60, &check),
            mean(ms, &|x| x.inc, &check),
        );
    }
    // The issue's targets, judged on this run's own baselines.
    let get = |name: &str| per.iter().find(|(m, _)| m == name).map(|(_, ms)| ms);
    let m = |name: &str, f: &dyn Fn(&Metrics) -> f64| get(name).map(|ms| mean(ms, f, &all));
    let w10 = |x: &Metrics| x.w10;
    let w60 = |x: &Metrics| x.w60;
    let inc = |x: &Metrics| x.inc;
    println!("\n## targets (from this run)");
    let verdict = |what: &str, value: Option<f64>, limit: Option<f64>| {
        if let (Some(v), Some(l)) = (value, limit) {
            println!("{:60} {:7.3} <= {:7.3}  {}", what, v, l, if v <= l + 1e-9 { "met" } else { "NOT met" });
        }
    };
    for b in ["none", "start", "auto", "offline"] {
        for r in ["exact", "onesine"] {
            let name = format!("gyro-{r}-{b}");
            verdict(&format!("{name} W10 <= plain"), m(&name, &w10), m("plain", &w10));
            verdict(&format!("{name} W60 <= plain"), m(&name, &w60), m("plain", &w60));
        }
        let (e, o) = (format!("gyro-exact-{b}"), format!("gyro-onesine-{b}"));
        verdict(&format!("{o} W60 - exact <= 0.05"), m(&o, &w60).zip(m(&e, &w60)).map(|(a, b)| a - b), Some(0.05));
    }
    verdict("6d W10 <= 0.9 x VQF online", m("6d", &w10), m("vqf-online", &w10).map(|v| 0.9 * v));
    verdict("6d W60 <= VQF online", m("6d", &w60), m("vqf-online", &w60));
    verdict("6d inclination RMS <= 0.65", m("6d", &inc), Some(0.65));
    verdict("6d-offline W60 <= 0.9 x VQF offline", m("6d-offline", &w60), m("vqf-offline", &w60).map(|v| 0.9 * v));
    verdict("6d-offline inclination RMS <= 0.5", m("6d-offline", &inc), Some(0.5));
    // issue 17: offline inclination within 0.9 x VQF offline's, not just under a fixed 0.5 deg
    verdict(
        "6d-offline inclination RMS <= 0.9 x VQF offline",
        m("6d-offline", &inc),
        m("vqf-offline", &inc).map(|v| 0.9 * v),
    );
    let has_vqf = !vqf.is_empty();
    let (mut derived_aligned, mut derived_unbent) = (Vec::new(), Vec::new());
    for (title, set) in &derived {
        let (scored, unbent) = derived_table(title, set, &base, &vqf, has_vqf);
        derived_aligned.push(scored);
        derived_unbent.push(unbent);
    }
    aligned_section(&trials, &lags, &modes, &per_aligned, &derived, &derived_aligned);
    let names: Vec<&str> = modes.iter().map(|m| m.as_str()).collect();
    gyro_section(&rate_aligned, &bends, &unbent, &names, &per_unbent);
    for ((title, set), ((modes, _, _), (unbent, per))) in
        derived.iter().zip(derived_aligned.iter().zip(&derived_unbent))
    {
        if !set.is_empty() {
            print_set(&format!("{title}, aligned, the mount's bending taken off"), unbent, modes, per, false, false);
        }
    }
    for (title, set) in derived.iter().filter(|(title, _)| title.starts_with("virtual sensor: wave")) {
        truebias::section(title, set, &base);
    }
    uncertainty();
}

/// The gyro's disagreement with each trial's (aligned) reference as a 3x3 matrix, and the reference mount's bending
/// under load (gyrofit.rs): a diagnostic of the sensor and the yardstick, printed after everything else; no estimator
/// reads it. Then a third scoring of the same estimates against the aligned reference with that bending taken off.
fn gyro_section(
    aligned: &[Trial],
    bends: &[Option<(f64, f64)>],
    unbent: &[Trial],
    modes: &[&str],
    per_unbent: &[Vec<Metrics>],
) {
    println!("\n# GYRO AGAINST THE REFERENCE (a diagnostic, not an evaluation)");
    println!(
        "Least squares w_ref = M w_gyro + c, both rates averaged over {} s, the reference at the lag; M - I as scale",
        gyrofit::WINDOW_S
    );
    println!("(diagonal, %), symmetric cross-axis terms (%), and its antisymmetric part as a rotation (deg).");
    println!(
        "{:40} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6}",
        "trial", "sx", "sy", "sz", "xy", "xz", "yz", "rx", "ry", "rz"
    );
    for tr in aligned {
        match gyrofit::measure(tr) {
            Some(f) => {
                let (s, c, r) = (f.scale(), f.cross(), f.rotation_deg());
                println!(
                    "{:40} {:6.2} {:6.2} {:6.2} | {:6.2} {:6.2} {:6.2} | {:6.2} {:6.2} {:6.2}",
                    tr.name,
                    100.0 * s[0],
                    100.0 * s[1],
                    100.0 * s[2],
                    100.0 * c[0],
                    100.0 * c[1],
                    100.0 * c[2],
                    r[0],
                    r[1],
                    r[2]
                );
            }
            None => println!("{:40} no fit (too few samples with a reference, or no turn about some axis)", tr.name),
        }
    }
    println!("\n## The reference mount's bending under load, per BROAD trial");
    println!("Fitted with M: w_ref = M w_gyro + c + d(theta)/dt, theta = (-cx a_y, cy a_x, 0) (sensor frame, a the");
    println!("specific force): the optical body turning against the IMU as a lever along z bends; deg per m/s^2.");
    println!("{:40} {:>8} {:>8} | {:>10}", "trial", "cx", "cy", "at 5 g deg");
    for (tr, c) in aligned.iter().zip(bends) {
        match c {
            Some((cx, cy)) => println!(
                "{:40} {:8.4} {:8.4} | {:10.2}",
                tr.name,
                cx.to_degrees(),
                cy.to_degrees(),
                5.0 * 9.81 * cx.abs().max(cy.abs()).to_degrees()
            ),
            None => println!("{:40} no fit", tr.name),
        }
    }
    print_set(
        "BROAD whole trials, aligned, the mount's bending taken off the reference",
        unbent,
        modes,
        per_unbent,
        false,
        false,
    );
}

/// One set's modes, their metrics against the lag-aligned reference, and each recording's lag (samples).
type Scored<'a> = (Vec<&'a str>, Vec<Vec<Metrics>>, Vec<f64>);

/// A second scoring of the same estimates, not the published one above: each recording's reference resampled at
/// its own IMU-to-reference lag plus half a sample (lag.rs, measured from the raw gyro and reference, no estimator),
/// the same shift for every method.
fn aligned_section(
    trials: &[Trial],
    lags: &[Option<(f64, f64, f64)>],
    modes: &[String],
    per: &[Vec<Metrics>],
    derived: &[(String, Vec<Trial>)],
    derived_aligned: &[Scored],
) {
    println!("\n# ALIGNED YARDSTICK (a second scoring, not the evaluation above)");
    println!(
        "Each recording's reference is resampled at k + lag + 0.5 (interpolated), the same for every method, VQF included:"
    );
    println!("every method turns the interval that ends at sample k by sample k's rate, so a gyro timed just as that");
    println!("step expects measures a lag of -0.5 and needs no shift.");
    println!(
        "The lag is measured without any estimator: the gyro's rate cross-correlated with the reference's body rate"
    );
    println!("(central differences of q_ref, sensor frame, samples with a reference), peak refined by a parabola;");
    println!("lag > 0: the reference is late; lag < 0: it is early (the gyro is late), and is resampled earlier.");
    println!("\n## IMU-to-reference lag per BROAD trial\n{:40} {:>8} {:>8} {:>6}", "trial", "samples", "ms", "peak r");
    for (t, l) in trials.iter().zip(lags) {
        match l {
            Some((s, ms, r)) => println!("{:40} {s:8.3} {ms:8.3} {r:6.4}", t.name),
            None => println!("{:40} no peak within +-{} ms: scored unshifted", t.name, 1e3 * lag::MAX_LAG_S),
        }
    }
    let mut v: Vec<f64> = lags.iter().flatten().map(|l| l.0).collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if !v.is_empty() {
        println!(
            "lag in samples: median {:.3}, range {:.3} .. {:.3} ({} of {} trials)",
            v[v.len() / 2],
            v[0],
            v[v.len() - 1],
            v.len(),
            lags.len()
        );
    }
    let broad: Vec<&str> = modes.iter().map(|m| m.as_str()).collect();
    print_set("BROAD whole trials, aligned", trials, &broad, per, false, false);
    for ((title, set), (modes, per, lags)) in derived.iter().zip(derived_aligned) {
        if set.is_empty() {
            continue;
        }
        let mut v = lags.clone();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        println!(
            "\n{title}, aligned: lag in samples median {:.3}, range {:.3} .. {:.3}",
            v[v.len() / 2],
            v[0],
            v[v.len() - 1]
        );
        print_set(&format!("{title}, aligned"), set, modes, per, false, false);
    }
}

/// Waves scored (seeds 1..=WAVES). Their heading over 60 s is mostly the bias's random walk, which differs by ~1 deg
/// between seeds: a mean over 8 has a standard error (~0.15 deg) larger than the differences between methods.
const WAVES: u32 = 40;

/// The recordings of derive.rs, by set: BROAD cut in motion, BROAD without its later rests, the long walks, the waves.
fn derived_sets(trials: &[Trial], sim: Option<&str>) -> Vec<(String, Vec<Trial>)> {
    let cuts: Vec<Trial> = trials.iter().filter_map(derive::cut_in_motion).collect();
    let norest: Vec<Trial> = trials.iter().map(|t| derive::without_later_rests(t, "norest_")).collect();
    let mut sets = vec![
        ("BROAD cut to end in motion 10-30 s before its motion ends, at the fastest sample there".to_string(), cuts),
        ("BROAD with every rest after the first removed".to_string(), norest),
    ];
    match sim {
        Some(path) => {
            let walks: Result<Vec<Trial>, String> = (1..=4).map(|seed| derive::long_walk(path, seed, 8)).collect();
            match walks {
                Ok(w) => {
                    sets.push(("virtual sensor: walk-normal tiled 8 times, rests after the first removed".into(), w))
                }
                Err(e) => eprintln!("[accuracy] long walks skipped: {e}"),
            }
            match (1..=WAVES).map(|seed| derive::wave(path, seed)).collect::<Result<Vec<Trial>, String>>() {
                Ok(w) => sets.push((
                    "virtual sensor: wave, a stick waved with no rest after its first 3 s, ending mid-swing".into(),
                    w,
                )),
                Err(e) => eprintln!("[accuracy] waves skipped: {e}"),
            }
        }
        None => eprintln!("[accuracy] long walks skipped: no --sim PATH (firmware/build/pitatto-sim)"),
    }
    sets
}

/// Means per mode on one derived set, then, per trial, where 6d offline is worse than 6d online. Returns the same
/// estimates scored against each recording's lag-aligned reference, and those lags (samples), for
/// [`aligned_section`].
/// Also returns the recordings with their aligned reference unbent (gyrofit.rs) and the metrics against them.
fn derived_table<'a>(
    title: &str,
    set: &[Trial],
    base: &Params,
    vqf: &str,
    has_vqf: bool,
) -> (Scored<'a>, (Vec<Trial>, Vec<Vec<Metrics>>)) {
    let mut modes = vec!["gyro-exact-auto", "6d", "6d-offline"];
    if has_vqf {
        modes.extend(["vqf-online", "vqf-offline"]);
    }
    let lags: Vec<Option<f64>> = set.iter().map(|t| lag::measure(t).map(|l| l.0)).collect();
    let aligned: Vec<Trial> =
        set.iter().zip(&lags).map(|(t, l)| lag::aligned(t, l.map_or(0.0, lag::scoring_shift))).collect();
    let unbent: Vec<Trial> = set
        .iter()
        .zip(&lags)
        .zip(&aligned)
        .map(|((t, l), a)| {
            let bend = gyrofit::measure_compliance(&lag::aligned(t, l.unwrap_or(0.0)));
            gyrofit::unbent(a, bend.unwrap_or((0.0, 0.0)))
        })
        .collect();
    let lags: Vec<f64> = lags.iter().map(|l| l.unwrap_or(0.0)).collect();
    let mut per: Vec<Vec<Metrics>> = Vec::new();
    let (mut per_aligned, mut per_unbent): (Vec<Vec<Metrics>>, Vec<Vec<Metrics>>) = (Vec::new(), Vec::new());
    for m in &modes {
        let (mut ms, mut al, mut ub) = (Vec::new(), Vec::new(), Vec::new());
        for ((t, a), u) in set.iter().zip(&aligned).zip(&unbent) {
            let q = run_mode(m, t, base, vqf);
            ms.push(metrics(t, &q));
            al.push(metrics(a, &q));
            ub.push(metrics(u, &q));
        }
        per.push(ms);
        per_aligned.push(al);
        per_unbent.push(ub);
    }
    print_set(title, set, &modes, &per, true, has_vqf);
    ((modes, per_aligned, lags), (unbent, per_unbent))
}

/// The table of means per mode on one set, then, per trial, where 6d offline is worse than 6d online; with
/// `targets`, the issue's verdict lines (and, `has_vqf`, the held-out set's).
fn print_set(title: &str, set: &[Trial], modes: &[&str], per: &[Vec<Metrics>], targets: bool, has_vqf: bool) {
    let secs: f64 = set.iter().map(|t| t.t.last().unwrap() - t.t[0]).sum::<f64>() / set.len().max(1) as f64;
    println!("\n## {title}: {} recordings, mean {secs:.0} s", set.len());
    if set.is_empty() {
        return;
    }
    println!(
        "{:24} {:>6} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6}",
        "mode", "W10", "W10h", "W60", "W60h", "inc", "inc_hf", "end10"
    );
    let mean = |ms: &[Metrics], f: &dyn Fn(&Metrics) -> f64| {
        let v: Vec<f64> = ms.iter().map(f).filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    type Field<'a> = (&'a str, &'a dyn Fn(&Metrics) -> f64);
    let fields: [Field; 7] = [
        ("W10", &|x| x.w10),
        ("W10h", &|x| x.w10h),
        ("W60", &|x| x.w60),
        ("W60h", &|x| x.w60h),
        ("inc", &|x| x.inc),
        ("inc_hf", &|x| x.inc_hf),
        ("end10", &|x| x.end10),
    ];
    for (m, ms) in modes.iter().zip(per) {
        let v: Vec<f64> = fields.iter().map(|(_, f)| mean(ms, f)).collect();
        println!(
            "{:24} {:6.2} {:6.2} {:6.2} {:6.2} | {:6.2} {:6.2} {:6.2}",
            m, v[0], v[1], v[2], v[3], v[4], v[5], v[6]
        );
    }
    // offline <= online, per trial and metric (0.005 deg: the printed resolution)
    let at = |name: &str| modes.iter().position(|m| *m == name).expect("6d and 6d-offline are scored");
    let (on, off) = (&per[at("6d")], &per[at("6d-offline")]);
    let mut worse = Vec::new();
    for (name, f) in &fields {
        let bad: Vec<String> = set
            .iter()
            .zip(on.iter().zip(off))
            .filter(|(_, (a, b))| f(b) > f(a) + 0.005)
            .map(|(t, (a, b))| format!("{} {:.2}>{:.2}", t.name, f(b), f(a)))
            .collect();
        println!(
            "6d-offline > 6d per trial, {name:6}: {} of {}{}",
            bad.len(),
            set.len(),
            if bad.is_empty() { String::new() } else { format!(" ({})", bad.join("; ")) }
        );
        worse.push(bad.len());
    }
    if !targets {
        return;
    }
    let total: usize = worse.iter().sum();
    println!(
        "target: 6d-offline <= 6d online on every trial and metric: {}",
        if total == 0 { "met" } else { "NOT met" }
    );
    if has_vqf {
        // the held-out set's targets, judged on this set: 6d online <= VQF online, 6d offline <= VQF offline
        for (ours, theirs) in [(1usize, 3usize), (2, 4)] {
            for (name, f) in [fields[0], fields[2], fields[5], fields[6]] {
                let (a, b) = (mean(&per[ours], f), mean(&per[theirs], f));
                let verdict = if a <= b + 1e-9 { "met" } else { "NOT met" };
                println!("target: {:10} {name:6} <= {:11}: {a:6.3} <= {b:6.3}  {verdict}", modes[ours], modes[theirs]);
            }
        }
    }
}
