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

use crate::attitude::{cross, norm, Rodrigues, Vec3, E123};
use crate::rest::{BiasTrack, RestDetector, RestEvent, RestParams};
use core::fmt;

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
    /// [`Reconstructor::with_bias_track`] when streaming). 6d (batch only): three passes: forward to learn bias and
    /// gain, forward again from them, backward from the end; inclination is the mean of the last two.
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
            gravity_m_s2: 9.81,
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
    /// Specific force, sensor frame, m/s^2 (about +9.81 on the upward axis at rest). Ignored in gyro mode unless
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

// error state: phi (2, horizontal attitude error, reference frame) | psi (2, the same error as seen by the
// low-passed gravity) | b (3) | s (6: xx yy zz xy xz yz)
const N: usize = 13;
/// Re-orthonormalise every this many steps (the sensor-frame Rodrigues step does not amplify the error).
const ORTH_EVERY: u32 = 8;
const PSI: usize = 2;
const B: usize = 4;
const S: usize = 7;

/// The 6d filter's part of the state.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SixD {
    levelled: bool,
    /// the filter's own attitude; the public attitude is the output path (full inclination correction)
    kf_att: E123,
    lp: Vec3,
    out_lp: Vec3,
    out_lp2: Vec3,
    gain: [f64; 6],
    p: [[f64; N]; N],
    // block transition since the last update: phi <- phi + tft theta; psi <- tpf phi + tpp psi + tpt theta
    tft: [[f64; 9]; 2],
    tpf: f64,
    tpp: f64,
    tpt: [[f64; 9]; 2],
    qphi: f64,
    block_s: f64,
    rest_sum: Vec3,
    rest_n: u32,
}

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
        let mut six = SixD {
            levelled: false,
            kf_att: E123::IDENTITY,
            lp: [0.0; 3],
            out_lp: [0.0; 3],
            out_lp2: [0.0; 3],
            gain: [0.0; 6],
            p: [[0.0; N]; N],
            tft: [[0.0; 9]; 2],
            tpf: 0.0,
            tpp: 1.0,
            tpt: [[0.0; 9]; 2],
            qphi: 0.0,
            block_s: 0.0,
            rest_sum: [0.0; 3],
            rest_n: 0,
        };
        for i in 0..B {
            for j in 0..B {
                if i % 2 == j % 2 {
                    six.p[i][j] = 0.05f64.powi(2); // phi and psi start equal (levelled from one sample)
                }
            }
        }
        for i in B..S {
            six.p[i][i] = p.bias_init_rad_s * p.bias_init_rad_s;
        }
        for i in S..N {
            six.p[i][i] = p.gain_init * p.gain_init;
        }
        if p.gain_init > 0.0 {
            for i in S..S + 3 {
                for j in S..S + 3 {
                    six.p[i][j] += p.gain_common * p.gain_common;
                }
            }
        }
        State {
            attitude: E123::IDENTITY,
            bias_rad_s: [0.0; 3],
            count: 0,
            last_time_s: 0.0,
            rest: RestDetector::new(p.rest),
            first_rest_over: false,
            cursor: 0,
            since_orth: 0,
            six,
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

/// Start attitude from one accelerometer sample: the smallest rotation taking the sensor-frame direction `a` to +z.
fn level_from(a: Vec3) -> E123 {
    let n = norm(a);
    if n == 0.0 {
        return E123::IDENTITY;
    }
    let u = [a[0] / n, a[1] / n, a[2] / n];
    let axis = cross(u, [0.0, 0.0, 1.0]);
    let s = norm(axis);
    let c = u[2];
    let mut e = E123::IDENTITY;
    if s > 1e-12 {
        let ang = s.atan2(c);
        e.rotate_in_reference([axis[0] / s * ang, axis[1] / s * ang, axis[2] / s * ang]);
    } else if c < 0.0 {
        e.rotate_in_reference([core::f64::consts::PI, 0.0, 0.0]);
    }
    e
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn six_step(p: &Params, c: &Coefficients, st: &mut State, s: &Sample, dt: f64, gap: bool, rest_upd: bool) {
    let six = &mut st.six;
    if !six.levelled {
        six.levelled = true;
        six.kf_att = level_from(s.acc_m_s2);
        st.attitude = six.kf_att;
        six.lp = six.kf_att.rotate(s.acc_m_s2);
        six.out_lp = six.lp;
        six.out_lp2 = six.lp;
    }
    if gap {
        // unknown motion during the gap: hold, forget the low-pass, open the inclination covariance
        six.lp = six.kf_att.rotate(s.acc_m_s2);
        six.out_lp = st.attitude.rotate(s.acc_m_s2);
        six.out_lp2 = six.out_lp;
        six.p[0][0] += 0.1;
        six.p[1][1] += 0.1;
        return;
    }
    if dt <= 0.0 {
        return;
    }
    let b = st.bias_rad_s;
    let u = [s.gyro_rad_s[0] - b[0], s.gyro_rad_s[1] - b[1], s.gyro_rad_s[2] - b[2]];
    let g = six.gain;
    let w = [
        u[0] + g[0] * u[0] + g[3] * u[1] + g[4] * u[2],
        u[1] + g[3] * u[0] + g[1] * u[1] + g[5] * u[2],
        u[2] + g[4] * u[0] + g[5] * u[1] + g[2] * u[2],
    ];
    six.kf_att.rodrigues_step(w, dt, p.rodrigues);
    six.kf_att.orthonormalise();
    st.attitude.rodrigues_step(w, dt, p.rodrigues);
    st.attitude.orthonormalise();
    // Jacobians of the horizontal attitude error w.r.t. bias and gain errors, accumulated over the block; the
    // low-passed gravity sees the error through the same first-order low-pass
    let e = &six.kf_att.e;
    let k = 1.0 - (-dt / p.acc_tau_s).exp();
    for r in 0..2 {
        let a = [e[0][r], e[1][r], e[2][r]]; // row r of E
        let t = &mut six.tft[r];
        t[0] -= dt * a[0];
        t[1] -= dt * a[1];
        t[2] -= dt * a[2];
        if c.gain_on {
            t[3] += dt * a[0] * u[0];
            t[4] += dt * a[1] * u[1];
            t[5] += dt * a[2] * u[2];
            t[6] += dt * (a[0] * u[1] + a[1] * u[0]);
            t[7] += dt * (a[0] * u[2] + a[2] * u[0]);
            t[8] += dt * (a[1] * u[2] + a[2] * u[1]);
        }
        for j in 0..9 {
            six.tpt[r][j] += k * (six.tft[r][j] - six.tpt[r][j]);
        }
    }
    six.tpf += k * (1.0 - six.tpf);
    six.tpp *= 1.0 - k;
    six.qphi += c.gyro_var * dt;
    // reference-frame low-pass of the accelerometer
    let aw = six.kf_att.rotate(s.acc_m_s2);
    for i in 0..3 {
        six.lp[i] += k * (aw[i] - six.lp[i]);
    }
    if p.out_tau_s > 0.0 {
        let ao = st.attitude.rotate(s.acc_m_s2);
        let ko = 1.0 - (-dt / p.out_tau_s).exp();
        for i in 0..3 {
            six.out_lp[i] += ko * (ao[i] - six.out_lp[i]);
            six.out_lp2[i] += ko * (six.out_lp[i] - six.out_lp2[i]);
        }
    }
    if rest_upd {
        for i in 0..3 {
            six.rest_sum[i] += s.gyro_rad_s[i];
        }
        six.rest_n += 1;
    }
    six.block_s += dt;
    if six.block_s >= p.update_period_s {
        kalman(p, c, st);
    }
}

/// Propagate the covariance over the block, then update from gravity (and from the gyro at rest), apply the
/// corrections and reset the error state.
fn kalman(p: &Params, c: &Coefficients, st: &mut State) {
    let six = &mut st.six;
    let m = if c.gain_on { N } else { S };
    // T: identity except the phi and psi rows
    let mut tm = [[0.0; N]; N];
    for (i, row) in tm.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for r in 0..2 {
        tm[PSI + r][r] = six.tpf;
        tm[PSI + r][PSI + r] = six.tpp;
        for j in 0..9 {
            tm[r][B + j] = six.tft[r][j];
            tm[PSI + r][B + j] = six.tpt[r][j];
        }
    }
    let pm = &mut six.p;
    // P <- T P T^T; only rows/columns 0..B of T differ from the identity
    let mut tp = [[0.0; N]; B];
    for i in 0..B {
        for j in 0..m {
            let mut acc = 0.0;
            for k in 0..m {
                acc += tm[i][k] * pm[k][j];
            }
            tp[i][j] = acc;
        }
    }
    let mut tpt = [[0.0; B]; B];
    for i in 0..B {
        for j in 0..B {
            let mut acc = 0.0;
            for k in 0..m {
                acc += tp[i][k] * tm[j][k];
            }
            tpt[i][j] = acc;
        }
    }
    for i in 0..B {
        for j in 0..B {
            pm[i][j] = tpt[i][j];
        }
        for j in B..m {
            pm[i][j] = tp[i][j];
            pm[j][i] = tp[i][j];
        }
    }
    // process noise: gyro noise on phi, seen by psi through the low-pass
    let q = six.qphi;
    let kq = 1.0 - six.tpp;
    for r in 0..2 {
        pm[r][r] += q;
        pm[PSI + r][PSI + r] += kq * kq * q;
        pm[r][PSI + r] += kq * q;
        pm[PSI + r][r] += kq * q;
    }
    let t = six.block_s;
    for i in B..S {
        pm[i][i] += p.bias_walk * p.bias_walk * t;
    }
    if c.gain_on {
        for i in S..N {
            pm[i][i] += p.gain_walk * p.gain_walk * t;
        }
    }
    let mut x = [0.0; N];
    // gravity update: y = (n_y, -n_x) measures (phi_x, phi_y)
    let ln = norm(six.lp);
    if ln > 0.0 {
        let n = [six.lp[0] / ln, six.lp[1] / ln];
        let y = [n[1], -n[0]];
        let dev = (ln - c.gravity_m_s2).abs() / c.gravity_m_s2;
        let rv = c.acc_var + dev * dev;
        update(pm, &mut x, m, PSI, 2, &y, rv);
    }
    if six.rest_n > 0 {
        let nn = six.rest_n as f64;
        let b = st.bias_rad_s;
        let y = [six.rest_sum[0] / nn - b[0], six.rest_sum[1] / nn - b[1], six.rest_sum[2] / nn - b[2]];
        update(pm, &mut x, m, B, 3, &y, c.rest_var);
    }
    // apply the error state
    six.kf_att.rotate_in_reference([x[0], x[1], 0.0]);
    if p.out_tau_s > 0.0 {
        // output path: turn the attitude so that the low-passed gravity is vertical
        let l = norm(six.out_lp2);
        if l > 0.0 {
            let v = [six.out_lp2[0] / l, six.out_lp2[1] / l, six.out_lp2[2] / l];
            let ax = cross(v, [0.0, 0.0, 1.0]);
            let sa = norm(ax);
            if sa > 1e-15 {
                let ang = sa.atan2(v[2]);
                let r = [ax[0] / sa * ang, ax[1] / sa * ang, ax[2] / sa * ang];
                st.attitude.rotate_in_reference(r);
                let mut t = E123 { e: [six.out_lp, six.out_lp2, [0.0; 3]] };
                t.rotate_in_reference(r);
                six.out_lp = t.e[0];
                six.out_lp2 = t.e[1];
            }
        }
    } else {
        st.attitude = six.kf_att;
    }
    let lp = six.lp;
    let mut tmp = E123 { e: [lp, [0.0; 3], [0.0; 3]] };
    tmp.rotate_in_reference([x[PSI], x[PSI + 1], 0.0]);
    six.lp = tmp.e[0];
    for i in 0..3 {
        st.bias_rad_s[i] += x[B + i];
    }
    if c.gain_on {
        for i in 0..6 {
            six.gain[i] += x[S + i];
        }
    }
    // symmetrise
    for i in 0..m {
        for j in 0..i {
            let v = 0.5 * (pm[i][j] + pm[j][i]);
            pm[i][j] = v;
            pm[j][i] = v;
        }
    }
    six.tft = [[0.0; 9]; 2];
    six.tpt = [[0.0; 9]; 2];
    six.tpf = 0.0;
    six.tpp = 1.0;
    six.qphi = 0.0;
    six.block_s = 0.0;
    six.rest_sum = [0.0; 3];
    six.rest_n = 0;
}

/// Sequential Kalman update for a measurement y of states off..off+len (identity H), isotropic noise variance rv,
/// given the error state x already updated by earlier measurements in this block.
fn update(pm: &mut [[f64; N]; N], x: &mut [f64; N], m: usize, off: usize, len: usize, y: &[f64], rv: f64) {
    // innovation, S = P_hh + R
    let mut inn = [0.0; 3];
    let mut s = [[0.0; 3]; 3];
    for i in 0..len {
        inn[i] = y[i] - x[off + i];
        for j in 0..len {
            s[i][j] = pm[off + i][off + j];
        }
        s[i][i] += rv;
    }
    let si = inv_sym(&s, len);
    // K = P[:, h] S^-1  (m x len)
    let mut kk = [[0.0; 3]; N];
    for r in 0..m {
        for j in 0..len {
            let mut acc = 0.0;
            for i in 0..len {
                acc += pm[r][off + i] * si[i][j];
            }
            kk[r][j] = acc;
        }
    }
    for r in 0..m {
        let mut acc = 0.0;
        for j in 0..len {
            acc += kk[r][j] * inn[j];
        }
        x[r] += acc;
    }
    // P <- P - K P[h, :]
    let mut ph = [[0.0; N]; 3];
    ph[..len].copy_from_slice(&pm[off..off + len]);
    for r in 0..m {
        for q in 0..m {
            let mut acc = 0.0;
            for j in 0..len {
                acc += kk[r][j] * ph[j][q];
            }
            pm[r][q] -= acc;
        }
    }
}

fn inv_sym(s: &[[f64; 3]; 3], n: usize) -> [[f64; 3]; 3] {
    let mut o = [[0.0; 3]; 3];
    match n {
        2 => {
            let d = s[0][0] * s[1][1] - s[0][1] * s[1][0];
            o[0][0] = s[1][1] / d;
            o[1][1] = s[0][0] / d;
            o[0][1] = -s[0][1] / d;
            o[1][0] = -s[1][0] / d;
        }
        3 => {
            let a = s;
            let c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
            let c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
            let c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
            let d = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
            o[0][0] = c00 / d;
            o[1][0] = c01 / d;
            o[2][0] = c02 / d;
            o[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / d;
            o[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / d;
            o[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / d;
            o[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / d;
            o[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / d;
            o[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / d;
        }
        _ => o[0][0] = 1.0 / s[0][0],
    }
    o
}

/// 6d offline, last pass: run the filter backwards in time from the forward pass's final calibration (so the rests
/// after each movement count too), then give every sample the mean of the forward and backward gravity directions
/// (a zero-lag inclination); the forward heading is kept.
fn smooth_inclination(params: &Params, fwd: &Reconstructor, samples: &[Sample], out: &mut [E123]) {
    let n = samples.len();
    // reversed stream: time -t[k], rate -w[k+1] (the rate that moved k to k+1), acc a[k]
    let mut b = Reconstructor::new(*params);
    let learned = fwd.state;
    let mut st = State::new(params);
    st.six.gain = learned.six.gain;
    st.bias_rad_s = [-learned.bias_rad_s[0], -learned.bias_rad_s[1], -learned.bias_rad_s[2]];
    for i in B..N {
        for j in B..N {
            // bias errors flip sign with the rate; the gain errors do not
            let sg = if (i < S) != (j < S) { -1.0 } else { 1.0 };
            st.six.p[i][j] = sg * learned.six.p[i][j];
        }
    }
    b.set_state(st);
    for k in (0..n).rev() {
        let w = if k + 1 < n { samples[k + 1].gyro_rad_s } else { [0.0; 3] };
        let rs =
            Sample { time_s: -samples[k].time_s, gyro_rad_s: [-w[0], -w[1], -w[2]], acc_m_s2: samples[k].acc_m_s2 };
        if b.step(&rs).is_err() {
            return; // cannot happen after the validation pass; keep the forward result
        }
        let eb = b.state.attitude;
        let ef = &mut out[k];
        // gravity direction in the sensor frame: the third row of E
        let zf = [ef.e[0][2], ef.e[1][2], ef.e[2][2]];
        let zb = [eb.e[0][2], eb.e[1][2], eb.e[2][2]];
        let zs = [zf[0] + zb[0], zf[1] + zb[1], zf[2] + zb[2]];
        let l = norm(zs);
        if l < 1e-9 {
            continue;
        }
        let v = ef.rotate([zs[0] / l, zs[1] / l, zs[2] / l]);
        let ax = cross(v, [0.0, 0.0, 1.0]);
        let sa = norm(ax);
        if sa > 1e-15 {
            let ang = sa.atan2(v[2]);
            ef.rotate_in_reference([ax[0] / sa * ang, ax[1] / sa * ang, ax[2] / sa * ang]);
        }
    }
}

/// What a batch run reports besides the attitudes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchReport {
    /// Indices of samples that followed a gap (attitude held).
    pub gaps: Vec<usize>,
    /// Number of samples at rest.
    pub rest_samples: usize,
    /// Rests used by the offline bias (empty for the other modes).
    pub rests: usize,
}

/// Batch reconstruction: every sample's attitude into `out` (cleared first). Offline bias detects the rests in a
/// first pass; 6d offline runs the filter twice and starts the second pass with the gain learned by the first.
/// Errors name the sample index (0-based in `samples`).
pub fn reconstruct(params: &Params, samples: &[Sample], out: &mut Vec<E123>) -> Result<BatchReport, ReconError> {
    reconstruct_flagged(params, samples, out, &mut Vec::new())
}

/// [`reconstruct`], also giving every sample's step flags ([`FLAG_REST`], [`FLAG_GAP`], [`FLAG_FIRST`]) in `flags`
/// (cleared first). On error both outputs hold the samples before the bad one (offline: nothing).
pub fn reconstruct_flagged(
    params: &Params,
    samples: &[Sample],
    out: &mut Vec<E123>,
    flags: &mut Vec<u8>,
) -> Result<BatchReport, ReconError> {
    out.clear();
    out.reserve(samples.len());
    flags.clear();
    flags.reserve(samples.len());
    let mut rep = BatchReport::default();
    let mut r = Reconstructor::new(*params);
    if params.bias == BiasMode::Offline {
        // validate first so that an error names the sample before any pass runs
        let mut probe = Reconstructor::new(Params { mode: Mode::Gyro, bias: BiasMode::None, ..*params });
        for s in samples {
            probe.step(s)?;
        }
        match params.mode {
            Mode::Gyro => {
                let track =
                    BiasTrack::detect(params.rest, samples.iter().map(|s| (s.time_s, s.gyro_rad_s, s.acc_m_s2)));
                rep.rests = track.rests.len();
                r = r.with_bias_track(track);
            }
            Mode::SixD => {
                // first pass learns the gain and bias; the second starts from them, with their uncertainty
                let mut first = Reconstructor::new(*params);
                for s in samples {
                    first.step(s)?;
                }
                let learned = first.state;
                let mut st = State::new(params);
                st.six.gain = learned.six.gain;
                st.bias_rad_s = learned.bias_rad_s;
                for i in B..N {
                    for j in B..N {
                        st.six.p[i][j] = learned.six.p[i][j];
                    }
                }
                r.set_state(st);
            }
        }
    }
    for (i, s) in samples.iter().enumerate() {
        let f = r.step(s)?;
        if f & FLAG_GAP != 0 {
            rep.gaps.push(i);
        }
        if f & FLAG_REST != 0 {
            rep.rest_samples += 1;
        }
        flags.push(f);
        out.push(r.state.attitude);
    }
    if params.bias == BiasMode::Offline && params.mode == Mode::SixD && samples.len() > 1 {
        smooth_inclination(params, &r, samples, out);
    }
    Ok(rep)
}
