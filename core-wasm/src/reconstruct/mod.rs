//! Gyro-only and 6-axis reconstruction.
//!
//! Layout follows VQF: [`Params`] (what the caller chooses), [`Coefficients`] (derived once from the params),
//! [`State`] (what changes per sample: plain data, copy it to save, [`Reconstructor::set_state`] to restore).
//! [`Reconstructor::step`] is the primitive and allocates nothing; [`reconstruct`] is a thin batch loop over it.
//!
//! Time comes from the device timestamps: the rate of sample k applies over `(t[k-1], t[k]]`, so jitter and small gaps
//! are integrated exactly. An interval above [`Params::gap_max_s`] holds the attitude and sets [`FLAG_GAP`]. The first
//! sample is not integrated: its attitude is the start attitude (identity in gyro mode, levelled from the
//! accelerometer in 6-axis mode).
//!
//! 6-axis mode ("6d"): the gyro, corrected by the estimated bias b and a symmetric gain matrix (I + S)
//! (scale and cross-axis, 6 numbers), is integrated with the Rodrigues step. The accelerometer, rotated into the
//! reference frame, is low-passed there (dynamic acceleration is the derivative of a bounded velocity, so it averages
//! out in that frame, an idea from VQF). A 13-state error Kalman filter (2 inclination errors, the same 2 as seen
//! through the low-pass, 3 bias, 6 gain) is
//! propagated with the Jacobians accumulated per sample and updated every `update_period_s` from the direction of the
//! low-passed gravity; at rest, also from the mean gyro. As the sensor turns, the changing direction of gravity makes
//! every bias and gain component observable, which is what removes most of the heading drift. Heading is relative
//! (never corrected).
#![allow(clippy::needless_range_loop)] // index loops over small fixed-size matrices read best as such

//!
//! Files: this one holds the types and the streaming step; `sixd.rs` the 6d filter's per-sample step, `kalman.rs`
//! its covariance propagation and update, `batch.rs` the batch calls, `smooth.rs` the 6d
//! offline smoother (and the offline uncertainty), `uncertainty.rs` the calibrated uncertainty of the public attitude.

mod batch;
mod kalman;
mod sixd;
mod smooth;
mod uncertainty;

pub use batch::{reconstruct, reconstruct_flagged, reconstruct_uncertain, BatchReport, Finding, SHORT_S};
pub use smooth::Uncertainty;
pub use uncertainty::Tracker as UncertaintyTracker;

use crate::attitude::{Rodrigues, Vec3, E123, STANDARD_GRAVITY_M_S2};
use crate::rest::{BiasTrack, RestDetector, RestEvent, RestParams};
use core::fmt;
use sixd::{six_step, SixD};

/// Which sensors drive the reconstruction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Gyro only (the paper's algorithm).
    Gyro,
    /// Gyro + accelerometer: inclination corrected, bias and gain estimated in motion, heading relative.
    SixD,
}

/// Where the gyro bias comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BiasMode {
    /// No bias removal (6d: bias still estimated from motion).
    None,
    /// Mean gyro of the first rest (running while it lasts, then frozen).
    Start,
    /// Re-estimated at every rest, held in between (causal).
    Auto,
    /// Every rest of the recording, interpolated between them; needs the whole recording (batch, or
    /// [`Reconstructor::with_bias_track`] when streaming). 6d (batch only): the online filter (as [`BiasMode::Auto`]),
    /// then its inclination smoothed forward and backward in the gyro's own frame (no lag; the last sample of a
    /// recording that ends in motion is the online one); heading the online one.
    Offline,
}

/// Settings. Copy [`Params::default`] and change what you need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Gyro only, or 6-axis. Default gyro.
    pub mode: Mode,
    /// Trigonometry of the Rodrigues step. Default exact.
    pub rodrigues: Rodrigues,
    /// Bias source. Default auto.
    pub bias: BiasMode,
    /// Rest-detection thresholds.
    pub rest: RestParams,
    /// An interval longer than this (s) is a gap: the attitude is held and the sample flagged. Default 0.5.
    pub gap_max_s: f64,
    /// 6d: time constant of the reference-frame accelerometer low-pass, s. Default 3.0.
    pub acc_tau_s: f64,
    /// 6d: time constant of the output path's accelerometer low-pass (two cascaded stages), s; 0 = output the
    /// filter's own attitude. Default 2.0.
    pub out_tau_s: f64,
    /// 6d: Kalman update period, s. Default 0.04.
    pub update_period_s: f64,
    /// 6d: std of the low-passed gravity direction per update, rad. Default 0.1.
    pub acc_noise_rad: f64,
    /// 6d: gyro white-noise density, rad/s/sqrt(Hz) (attitude process noise). Default 0.005.
    pub gyro_noise_rad_s: f64,
    /// 6d: prior std of the bias, rad/s. Default 0.01.
    pub bias_init_rad_s: f64,
    /// 6d: bias random walk, rad/s/sqrt(s). Default 1e-4.
    pub bias_walk: f64,
    /// 6d: prior std of each gain-matrix element (scale and cross-axis), 1. Default 0.005; 0 disables gain estimation.
    pub gain_init: f64,
    /// 6d: prior std of a scale common to the three axes (time base, supply), 1; correlates the three scale
    /// priors so a well-observed axis informs the others. Default 0.005.
    pub gain_common: f64,
    /// 6d: gain random walk, 1/sqrt(s). Default 1e-6.
    pub gain_walk: f64,
    /// 6d: std of the mean gyro over one update at rest, rad/s. Default 0.003.
    pub rest_noise_rad_s: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mode: Mode::Gyro,
            rodrigues: Rodrigues::Exact,
            bias: BiasMode::Auto,
            rest: RestParams::default(),
            gap_max_s: 0.5,
            acc_tau_s: 3.0,
            out_tau_s: 2.0,
            update_period_s: 0.04,
            acc_noise_rad: 0.1,
            gyro_noise_rad_s: 0.005,
            bias_init_rad_s: 0.01,
            bias_walk: 1e-4,
            gain_init: 0.005,
            gain_common: 0.005,
            gain_walk: 1e-6,
            rest_noise_rad_s: 0.003,
        }
    }
}

/// Numbers derived once from [`Params`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Gravity, m/s^2, used to judge the low-passed acceleration.
    pub gravity_m_s2: f64,
    gyro_var: f64,
    acc_var: f64,
    rest_var: f64,
    gain_on: bool,
}

impl Coefficients {
    /// Derive from params.
    pub fn new(p: &Params) -> Self {
        Coefficients {
            gravity_m_s2: STANDARD_GRAVITY_M_S2,
            gyro_var: p.gyro_noise_rad_s * p.gyro_noise_rad_s,
            acc_var: p.acc_noise_rad * p.acc_noise_rad,
            rest_var: p.rest_noise_rad_s * p.rest_noise_rad_s,
            gain_on: p.gain_init > 0.0,
        }
    }
}

/// One input sample. `repr(C)`: 7 `f64` in field order (time, gx gy gz, ax ay az), which the WASM boundary shares.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Sample {
    /// Device time, s; strictly increasing.
    pub time_s: f64,
    /// Angular rate, sensor frame, rad/s.
    pub gyro_rad_s: Vec3,
    /// Specific force, sensor frame, m/s^2 (about +`STANDARD_GRAVITY_M_S2` on the upward axis at rest). Ignored in gyro mode unless
    /// the bias mode needs rest detection; pass zeros if there is no accelerometer (rest then uses the gyro alone).
    pub acc_m_s2: Vec3,
}

/// Step flag: the sample is at rest.
pub const FLAG_REST: u8 = 1;
/// Step flag: the interval before this sample exceeded `gap_max_s`; the attitude was held.
pub const FLAG_GAP: u8 = 2;
/// Step flag: first sample of the stream.
pub const FLAG_FIRST: u8 = 4;

/// What is wrong with a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ErrorKind {
    /// A value is NaN or infinite; `field` names it (`time`, `gx` .. `az`).
    NonFinite {
        /// `time`, `gx`, `gy`, `gz`, `ax`, `ay` or `az`.
        field: &'static str,
    },
    /// The time does not increase: it goes backwards or repeats.
    TimeNotIncreasing {
        /// Time of the last accepted sample, s.
        previous_s: f64,
        /// Time of the rejected sample, s.
        time_s: f64,
    },
}

/// A rejected sample: its 0-based index in the stream and the problem. The state is unchanged by a rejected sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReconError {
    /// 0-based index of the sample in the stream (batch: in the slice).
    pub index: u64,
    /// The problem.
    pub kind: ErrorKind,
}

impl fmt::Display for ReconError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            ErrorKind::NonFinite { field } => write!(f, "sample {}: {} is not a finite number", self.index, field),
            ErrorKind::TimeNotIncreasing { previous_s, time_s } => write!(
                f,
                "sample {}: time {} s does not increase (previous sample at {} s)",
                self.index, time_s, previous_s
            ),
        }
    }
}

impl std::error::Error for ReconError {}

/// Re-orthonormalise every this many steps (the sensor-frame Rodrigues step does not amplify the error).
const ORTH_EVERY: u32 = 8;

/// Everything that changes per sample. Plain data: copying it saves it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Current attitude.
    pub attitude: E123,
    /// Current bias estimate, rad/s.
    pub bias_rad_s: Vec3,
    /// Samples accepted so far.
    pub count: u64,
    /// Time of the last accepted sample, s.
    pub last_time_s: f64,
    rest: RestDetector,
    first_rest_over: bool,
    cursor: usize,
    since_orth: u32,
    six: SixD,
}

impl State {
    /// The start state for these params.
    pub fn new(p: &Params) -> Self {
        State {
            attitude: E123::IDENTITY,
            bias_rad_s: [0.0; 3],
            count: 0,
            last_time_s: 0.0,
            rest: RestDetector::new(p.rest),
            first_rest_over: false,
            cursor: 0,
            since_orth: 0,
            six: SixD::new(p),
        }
    }

    /// 6d: the estimated symmetric gain correction S (xx yy zz xy xz yz); the corrected rate is (I + S)(w - b).
    pub fn gain(&self) -> [f64; 6] {
        self.six.gain
    }
}

/// Streaming reconstructor: params, coefficients and state, kept apart.
#[derive(Clone, Debug)]
pub struct Reconstructor {
    params: Params,
    coeffs: Coefficients,
    state: State,
    track: Option<BiasTrack>,
}

impl Reconstructor {
    /// A reconstructor at its start state. With [`BiasMode::Offline`] call [`Reconstructor::with_bias_track`]
    /// first (until then the bias is zero), or use [`reconstruct`].
    pub fn new(params: Params) -> Self {
        Reconstructor { params, coeffs: Coefficients::new(&params), state: State::new(&params), track: None }
    }

    /// Offline bias: the rests of the whole recording (see [`BiasTrack::detect`]).
    pub fn with_bias_track(mut self, track: BiasTrack) -> Self {
        self.track = Some(track);
        self
    }

    /// The params in use.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The current state (copy it to save).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Restore a saved state.
    pub fn set_state(&mut self, s: State) {
        self.state = s;
    }

    /// The current attitude.
    pub fn attitude(&self) -> &E123 {
        &self.state.attitude
    }

    /// Consume a run of samples: `out[i]` and `flags[i]` get each sample's attitude and flags, exactly as
    /// [`Reconstructor::step`] would give them (the same code, with the gyro-only paths kept in locals so that the
    /// loop is fast). Stops at the first bad sample and returns its error; the samples before it are consumed.
    /// Panics if `out` or `flags` is shorter than `samples`. Allocates nothing.
    pub fn step_many(&mut self, samples: &[Sample], out: &mut [E123], flags: &mut [u8]) -> Result<(), ReconError> {
        assert!(out.len() >= samples.len() && flags.len() >= samples.len(), "step_many: output slices too short");
        let p = self.params;
        if p.mode == Mode::Gyro && matches!(p.bias, BiasMode::None | BiasMode::Offline) {
            // no rest detection: attitude, time and bias live in locals
            let st = &mut self.state;
            let (mut e, mut last, mut count, mut since, mut bias) =
                (st.attitude, st.last_time_s, st.count, st.since_orth, st.bias_rad_s);
            let mut cursor = st.cursor;
            let mut res = Ok(());
            for (i, s) in samples.iter().enumerate() {
                if let Err(err) = check(s, count) {
                    res = Err(err);
                    break;
                }
                let first = count == 0;
                if !first && s.time_s <= last {
                    res = Err(ReconError {
                        index: count,
                        kind: ErrorKind::TimeNotIncreasing { previous_s: last, time_s: s.time_s },
                    });
                    break;
                }
                let dt = if first { 0.0 } else { s.time_s - last };
                last = s.time_s;
                count += 1;
                let gap = dt > p.gap_max_s;
                if let (BiasMode::Offline, Some(t)) = (p.bias, &self.track) {
                    bias = t.bias_at(s.time_s, &mut cursor);
                }
                if !gap && dt > 0.0 {
                    let w = [s.gyro_rad_s[0] - bias[0], s.gyro_rad_s[1] - bias[1], s.gyro_rad_s[2] - bias[2]];
                    e.rodrigues_step(w, dt, p.rodrigues);
                    since += 1;
                    if since >= ORTH_EVERY {
                        since = 0;
                        e.orthonormalise();
                    }
                }
                out[i] = e;
                flags[i] = if first { FLAG_FIRST } else { 0 } | if gap { FLAG_GAP } else { 0 };
            }
            st.attitude = e;
            st.last_time_s = last;
            st.count = count;
            st.since_orth = since;
            st.bias_rad_s = bias;
            st.cursor = cursor;
            return res;
        }
        for (i, s) in samples.iter().enumerate() {
            flags[i] = self.step(s)?;
            out[i] = self.state.attitude;
        }
        Ok(())
    }

    /// Consume one sample; returns its flags ([`FLAG_REST`], [`FLAG_GAP`], [`FLAG_FIRST`]). A bad sample (NaN/Inf,
    /// time not increasing) is rejected with its index and leaves the state unchanged. Allocates nothing.
    #[inline(always)]
    pub fn step(&mut self, s: &Sample) -> Result<u8, ReconError> {
        let st = &mut self.state;
        let idx = st.count;
        check(s, idx)?;
        let first = st.count == 0;
        if !first && s.time_s <= st.last_time_s {
            return Err(ReconError {
                index: idx,
                kind: ErrorKind::TimeNotIncreasing { previous_s: st.last_time_s, time_s: s.time_s },
            });
        }
        let dt = if first { 0.0 } else { s.time_s - st.last_time_s };
        st.count += 1;
        st.last_time_s = s.time_s;
        let mut flags = if first { FLAG_FIRST } else { 0 };
        let gap = dt > self.params.gap_max_s;
        if gap {
            flags |= FLAG_GAP;
        }
        let p = &self.params;
        // bias source
        let needs_rest = p.mode == Mode::SixD || matches!(p.bias, BiasMode::Start | BiasMode::Auto);
        let mut at_rest = false;
        if needs_rest {
            if gap {
                // the sensor may have moved during the gap: a quiet stretch does not span it
                if st.rest.at_rest() {
                    st.first_rest_over = true;
                }
                st.rest = RestDetector::new(p.rest);
            }
            let ev = st.rest.update(s.time_s, s.gyro_rad_s, s.acc_m_s2);
            at_rest = ev == RestEvent::Rest;
            if let RestEvent::Ended(_) = ev {
                st.first_rest_over = true;
            }
        }
        if at_rest {
            flags |= FLAG_REST;
        }
        match p.mode {
            Mode::Gyro => {
                match p.bias {
                    BiasMode::None => {}
                    BiasMode::Start => {
                        if at_rest && !st.first_rest_over {
                            st.bias_rad_s = st.rest.current_mean().unwrap_or(st.bias_rad_s);
                        }
                    }
                    BiasMode::Auto => {
                        if at_rest {
                            st.bias_rad_s = st.rest.current_mean().unwrap_or(st.bias_rad_s);
                        }
                    }
                    BiasMode::Offline => {
                        if let Some(t) = &self.track {
                            st.bias_rad_s = t.bias_at(s.time_s, &mut st.cursor);
                        }
                    }
                }
                if !gap && dt > 0.0 {
                    let b = st.bias_rad_s;
                    let w = [s.gyro_rad_s[0] - b[0], s.gyro_rad_s[1] - b[1], s.gyro_rad_s[2] - b[2]];
                    st.attitude.rodrigues_step(w, dt, p.rodrigues);
                    st.since_orth += 1;
                    if st.since_orth >= ORTH_EVERY {
                        st.since_orth = 0;
                        st.attitude.orthonormalise();
                    }
                }
            }
            Mode::SixD => {
                let rest_ok = match p.bias {
                    BiasMode::None => false,
                    BiasMode::Start => !st.first_rest_over,
                    BiasMode::Auto | BiasMode::Offline => true,
                };
                six_step(p, &self.coeffs, st, s, dt, gap, at_rest && rest_ok);
            }
        }
        Ok(flags)
    }
}

#[inline(always)]
fn check(s: &Sample, index: u64) -> Result<(), ReconError> {
    // fast path: a sum of finite values is finite (NaN/Inf, or an overflowing sum, take the slow path)
    let sum =
        s.time_s + s.gyro_rad_s[0] + s.gyro_rad_s[1] + s.gyro_rad_s[2] + s.acc_m_s2[0] + s.acc_m_s2[1] + s.acc_m_s2[2];
    if sum.is_finite() {
        return Ok(());
    }
    const NAMES: [&str; 6] = ["gx", "gy", "gz", "ax", "ay", "az"];
    if !s.time_s.is_finite() {
        return Err(ReconError { index, kind: ErrorKind::NonFinite { field: "time" } });
    }
    let v = [s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2], s.acc_m_s2[0], s.acc_m_s2[1], s.acc_m_s2[2]];
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(ReconError { index, kind: ErrorKind::NonFinite { field: NAMES[i] } });
        }
    }
    Ok(())
}
