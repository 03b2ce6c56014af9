//! Recordings that do not look like BROAD, made from BROAD and from the virtual sensor (issue 17):
//! - [`cut_in_motion`]: a trial cut so that it ends in motion, 10-30 s before the end of its motion, at the fastest
//!   sample of that stretch (the worst place to stop a recording);
//! - [`without_later_rests`]: a trial with every rest after the first removed, so motion runs on without a break
//!   (the attitude does not change during a removed rest, so the splice is continuous; time is re-stitched at the
//!   median sample interval);
//! - [`long_walk`]: the virtual sensor's walk (firmware/build/pitatto-sim, walk-normal) tiled end to end with its
//!   rests after the first removed: minutes of walking with no rest, its truth turned about the vertical so that
//!   each tile starts where the last one ended;
//! - [`wave`]: the virtual sensor's wave, a stick waved by hand with no rest after its first 3 s that ends mid-swing
//!   at 3-4 rad/s: the failure modes of the held-out set of issue 17 (continuous waving, rests only at the start,
//!   recordings that end in motion), which BROAD does not show.
use crate::Trial;
use pitatto_core::attitude::Quat;
use pitatto_core::reconstruct::Sample;
use std::fmt::Write as _;

fn median_dt(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(|a, b| a.partial_cmp(b).unwrap());
    d[d.len() / 2]
}

fn take(tr: &Trial, idx: &[usize], name: String) -> Trial {
    let dt = median_dt(&tr.t);
    let mut out = Trial { name, t: vec![], samples: vec![], qref: vec![], moving: vec![] };
    let mut prev: Option<usize> = None;
    for &k in idx {
        let t = match (prev, out.t.last()) {
            (Some(p), Some(&last)) if p + 1 == k => last + (tr.t[k] - tr.t[p]),
            (Some(_), Some(&last)) => last + dt,
            _ => tr.t[k],
        };
        out.t.push(t);
        out.samples.push(Sample { time_s: t, ..tr.samples[k] });
        out.qref.push(tr.qref[k]);
        out.moving.push(tr.moving[k]);
        prev = Some(k);
    }
    out
}

/// The trial up to its fastest moving sample between 30 s and 10 s before the end of its motion (BROAD trials end
/// with a rest of their own, which would otherwise hold most such cuts); `None` if it does not move there.
pub fn cut_in_motion(tr: &Trial) -> Option<Trial> {
    let end = tr.t[tr.moving.iter().rposition(|&m| m)?];
    let speed = |s: &Sample| pitatto_core::attitude::norm(s.gyro_rad_s);
    let best = (0..tr.t.len())
        .filter(|&k| tr.moving[k] && tr.t[k] >= end - 30.0 && tr.t[k] <= end - 10.0)
        .max_by(|&a, &b| speed(&tr.samples[a]).partial_cmp(&speed(&tr.samples[b])).unwrap())?;
    let idx: Vec<usize> = (0..=best).collect();
    Some(take(tr, &idx, format!("cut_{}", tr.name)))
}

/// The trial with every sample at rest after the first moving one removed.
pub fn without_later_rests(tr: &Trial, prefix: &str) -> Trial {
    let first = tr.moving.iter().position(|&m| m).unwrap_or(tr.t.len());
    let idx: Vec<usize> = (0..tr.t.len()).filter(|&k| k < first || tr.moving[k]).collect();
    take(tr, &idx, format!("{prefix}{}", tr.name))
}

/// One run of the virtual sensor as a trial; `moving` is true within 0.1 s of any change of the true attitude.
fn sim_trial(sim: &str, scenario: &str, seed: u32) -> Result<Trial, String> {
    let out = std::process::Command::new(sim)
        .args(["--scenario", scenario, "--format", "csv", "--rate", "100", "--seed", &seed.to_string()])
        .output()
        .map_err(|e| format!("cannot run {sim}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{sim} --scenario {scenario} --seed {seed} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let text = String::from_utf8(out.stdout).map_err(|e| e.to_string())?;
    let mut tr = Trial { name: String::new(), t: vec![], samples: vec![], qref: vec![], moving: vec![] };
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect();
        tr.t.push(f[0]);
        tr.samples.push(Sample { time_s: f[0], gyro_rad_s: [f[1], f[2], f[3]], acc_m_s2: [f[4], f[5], f[6]] });
        tr.qref.push(Some(Quat { w: f[7], x: f[8], y: f[9], z: f[10] }.normalised()));
    }
    let n = tr.t.len();
    let changed: Vec<bool> =
        (0..n).map(|k| k + 1 < n && tr.qref[k].unwrap().conj().mul(tr.qref[k + 1].unwrap()).angle() > 1e-7).collect();
    tr.moving = (0..n).map(|k| changed[k.saturating_sub(10)..(k + 10).min(n)].iter().any(|&c| c)).collect();
    Ok(tr)
}

/// `tiles` copies of the walk of `seed`, end to end, rests after the first removed.
pub fn long_walk(sim: &str, seed: u32, tiles: usize) -> Result<Trial, String> {
    let one = sim_trial(sim, "walk-normal", seed)?;
    let n = one.t.len();
    let dt = median_dt(&one.t);
    let mut tr =
        Trial { name: format!("walk_seed{seed}_x{tiles}"), t: vec![], samples: vec![], qref: vec![], moving: vec![] };
    let mut turn = Quat::IDENTITY;
    for _ in 0..tiles {
        let t0 = tr.t.last().map_or(0.0, |&t| t + dt);
        for k in 0..n {
            let t = t0 + one.t[k];
            tr.t.push(t);
            tr.samples.push(Sample { time_s: t, ..one.samples[k] });
            tr.qref.push(Some(turn.mul(one.qref[k].unwrap())));
            tr.moving.push(one.moving[k]);
        }
        // the next tile starts where this one ended: both stand, so the turn is about the vertical
        turn = tr.qref.last().unwrap().unwrap().mul(one.qref[0].unwrap().conj());
    }
    let name = tr.name.clone();
    Ok(without_later_rests(&tr, "").renamed(name))
}

/// The wave of `seed`, as the virtual sensor makes it.
pub fn wave(sim: &str, seed: u32) -> Result<Trial, String> {
    Ok(sim_trial(sim, "wave", seed)?.renamed(format!("wave_seed{seed}")))
}

impl Trial {
    fn renamed(mut self, name: String) -> Trial {
        self.name = name;
        self
    }
}

/// Write a trial as CSV with BROAD's columns (t,gx,gy,gz,ax,ay,az,qw,qx,qy,qz,moving) for the VQF baseline.
pub fn write_csv(tr: &Trial, dir: &str) -> std::io::Result<()> {
    let mut s = String::from("t,gx,gy,gz,ax,ay,az,qw,qx,qy,qz,moving\n");
    for k in 0..tr.t.len() {
        let x = &tr.samples[k];
        let (g, a) = (x.gyro_rad_s, x.acc_m_s2);
        let _ = write!(s, "{:.6},{},{},{},{},{},{},", tr.t[k], g[0], g[1], g[2], a[0], a[1], a[2]);
        let _ = match tr.qref[k] {
            Some(q) => write!(s, "{},{},{},{}", q.w, q.x, q.y, q.z),
            None => write!(s, "nan,nan,nan,nan"),
        };
        let _ = writeln!(s, ",{}", u8::from(tr.moving[k]));
    }
    std::fs::write(format!("{dir}/{}.csv", tr.name), s)
}
