//! Native speed of the gait analysis on a recording: `cargo run --release --example gait_bench -- FILE.csv [REPEAT]`.
//! The CSV has a header and t,gx,gy,gz,ax,ay,az first (extra columns ignored). Prints JSON: samples, the best time
//! of the whole analysis and of its reconstruction alone, ms. `npm run bench -- gait` prints these beside WASM.
use pitatto_core::gait::{analyse, GaitInput, GaitParams};
use pitatto_core::reconstruct::{reconstruct, BiasMode, Mode, Params, Sample};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).expect("usage: gait_bench FILE.csv [REPEAT]");
    let repeat: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let text = std::fs::read_to_string(path).expect("read the CSV");
    let (mut t, mut g, mut a) = (Vec::new(), Vec::new(), Vec::new());
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').take(7).map(|x| x.parse().unwrap_or(0.0)).collect();
        t.push(f[0]);
        g.extend_from_slice(&f[1..4]);
        a.extend_from_slice(&f[4..7]);
    }
    let input = GaitInput { t_s: &t, gyro_rad_s: &g, accel_m_s2: Some(&a) };
    let (mut best, mut best_recon, mut bouts) = (f64::INFINITY, f64::INFINITY, 0);
    for _ in 0..repeat {
        let t0 = Instant::now();
        let r = analyse(&GaitParams::default(), &input).expect("analyse");
        best = best.min(t0.elapsed().as_secs_f64() * 1e3);
        bouts = r.bouts.len();
        let samples: Vec<Sample> = (0..t.len())
            .map(|k| Sample {
                time_s: t[k],
                gyro_rad_s: [g[3 * k], g[3 * k + 1], g[3 * k + 2]],
                acc_m_s2: [a[3 * k], a[3 * k + 1], a[3 * k + 2]],
            })
            .collect();
        let t1 = Instant::now();
        let mut att = Vec::new();
        reconstruct(&Params { mode: Mode::Gyro, bias: BiasMode::Offline, ..Params::default() }, &samples, &mut att)
            .unwrap();
        best_recon = best_recon.min(t1.elapsed().as_secs_f64() * 1e3);
    }
    println!("{{\"samples\":{},\"bouts\":{bouts},\"best_ms\":{best:.3},\"reconstruct_ms\":{best_recon:.3}}}", t.len());
}
