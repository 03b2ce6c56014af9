//! The streaming step allocates nothing, in every mode (a counting global allocator watches it).
use pitatto_core::reconstruct::{BiasMode, Mode, Params, Reconstructor, Sample};
use pitatto_core::rest::BiasTrack;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
}
#[global_allocator]
static A: Counting = Counting;

#[test]
fn step_allocates_nothing() {
    let samples: Vec<Sample> = (0..20_000)
        .map(|k| {
            let t = k as f64 * 0.005;
            let moving = (t as u64 / 10) % 2 == 1; // 10 s rest, 10 s motion, ...
            let w = if moving { [(t).sin(), (0.7 * t).cos(), 0.3] } else { [0.002, -0.001, 0.003] };
            Sample { time_s: t, gyro_rad_s: w, acc_m_s2: [0.1 * w[0], 0.2, 9.8] }
        })
        .collect();
    let track = BiasTrack::detect(Default::default(), samples.iter().map(|s| (s.time_s, s.gyro_rad_s, s.acc_m_s2)));
    // (params, why)
    let p = Params::default();
    let cases = [
        (Params { mode: Mode::Gyro, bias: BiasMode::None, ..p }, "gyro, no bias"),
        (Params { mode: Mode::Gyro, bias: BiasMode::Start, ..p }, "gyro, first-rest bias (rest detector running)"),
        (Params { mode: Mode::Gyro, bias: BiasMode::Auto, ..p }, "gyro, auto bias"),
        (Params { mode: Mode::Gyro, bias: BiasMode::Offline, ..p }, "gyro, offline bias track lookup"),
        (Params { mode: Mode::SixD, bias: BiasMode::Auto, ..p }, "6d Kalman filter"),
    ];
    for (p, why) in cases {
        let mut r = Reconstructor::new(p).with_bias_track(track.clone());
        let before = ALLOCS.load(Ordering::SeqCst);
        for s in &samples {
            r.step(s).unwrap();
        }
        let _ = r.step(&Sample { time_s: f64::NAN, ..samples[0] }); // the error path too
        let n = ALLOCS.load(Ordering::SeqCst) - before;
        assert_eq!(n, 0, "{why}: {n} allocations in 20k steps");
    }
}
