//! The uncertainty of the public 6d inclination, from what makes it wrong (issue 17).
//!
//! The Kalman filter's own covariance describes the filter's internal attitude with its tuning noises (the gravity
//! direction's 0.1 rad per update is a weight, not a measured noise), so on BROAD it was about 3x too large and
//! nearly constant. The public attitude is the output path: the gyro's attitude turned so that a two-stage
//! low-pass H (time constant `out_tau_s` each) of the accelerometer is vertical. Its inclination error has three
//! causes, each modelled here per axis:
//! - dynamic acceleration leaking through H: for acceleration with correlation time `tau_c` much shorter than
//!   `out_tau_s`, the leak's variance is the acceleration's variance times `tau_c / (2 out_tau_s)` (the integral of
//!   H's squared impulse response is 1 / (4 out_tau_s)), over g^2. The local variance of the horizontal dynamic
//!   acceleration (accelerometer in the reference frame minus gravity) is taken through H itself. `tau_c` is
//!   [`DYN_ACC_CORR_S`], set on the accuracy bench's tune half.
//! - an error of the gyro's own frame, which H then corrects with its step response. Levelling from one sample (at
//!   the start, or at the first update after a gap) is off by that sample's unknown dynamic acceleration, whose
//!   spread is taken from the dynamic acceleration of the [`LEVEL_WINDOW_S`] that follow (the prior counting as
//!   one sample); until that update the attitude is the one held across the gap, off by the turn it missed (the
//!   rate before the gap times its length, at most 90 deg). A clipped gyro sample loses the rate beyond full
//!   scale; the bias error (the filter's horizontal bias std) turns the frame all the time. Such an error, once
//!   made, fades as H's weight on its past, 1 at first, then (1 + t / tau) exp(-t / tau): two low-pass stages
//!   carry it (errors taken as fully correlated, so their stds add). The figure stops at 90 deg: unknown.
//! - a floor for what no pass estimates: the accelerometer's residual offset and misalignment, [`FLOOR_RAD`].
//!
//! Offline (smooth.rs) the leak passes |H|^2 instead of H: 5/8 of the online variance. The gyro frame's error is
//! averaged by the backward stages as it is: the forward-backward pass follows a steady drift without lag, but not
//! one that changes as the bias is learned (without rests it left errors 3x this figure's when it was dropped).

use super::kalman::B;
use super::smooth::Uncertainty;
use super::{Params, Sample, State, FLAG_FIRST, FLAG_GAP};
use crate::attitude::STANDARD_GRAVITY_M_S2;

/// Correlation time of the dynamic acceleration, s (the leak model's one figure). Set on the accuracy bench's tune
/// half (even BROAD trials), checked on the odd ones: see README "Attitude uncertainty".
pub const DYN_ACC_CORR_S: f64 = 0.012;

/// The floor, rad per axis (accelerometer offset and misalignment, not estimated). Set on the tune half with
/// [`DYN_ACC_CORR_S`].
pub const FLOOR_RAD: f64 = 0.1 * core::f64::consts::PI / 180.0;

/// A gyro axis is taken as clipped when, above this rate (rad/s), it sits at the largest magnitude it has had so far
/// for [`CLIP_RUN`] samples in a row, to the last bit: the flat top of clipping, which motion does not repeat. The
/// rate lost beyond full scale is then taken as large as the clipped value (1 sigma).
pub const CLIP_MIN_RAD_S: f64 = 1.0;

/// See [`CLIP_MIN_RAD_S`].
pub const CLIP_RUN: u32 = 3;

/// The levelling prior, rad per axis: the error of an attitude levelled from one sample of a moving sensor (the
/// same prior as the filter's, sixd.rs).
pub const LEVEL_PRIOR_RAD: f64 = 0.05;

/// After levelling, the dynamic acceleration of this long (s) tells how far off the levelling sample was.
pub const LEVEL_WINDOW_S: f64 = 0.5;

/// Streaming: the calibrated uncertainty of every sample's public 6d attitude. Plain data; allocates nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracker {
    /// H applied to the squared horizontal dynamic acceleration (m^2/s^4), its two stages
    acc1: f64,
    acc2: f64,
    /// the levelling error: H's two stages' weight on the levelling sample, the sum (rad^2, the prior first) and
    /// count of the squared per-axis dynamic acceleration over g^2 since, and when it happened (s)
    level1: f64,
    level2: f64,
    level_sum: f64,
    level_n: f64,
    level_s: f64,
    /// the gyro frame's error from clipping as H's two stages still hold it, rad (std)
    frame1: f64,
    frame2: f64,
    /// the same from the bias error
    drift1: f64,
    drift2: f64,
    last_time_s: f64,
    /// after a gap, until the filter's next update: the held attitude's error, rad (0: none)
    held_rad: f64,
    last_rate_rad_s: f64,
    last_block_s: f64,
    /// per gyro axis: the largest magnitude so far, and for how many samples in a row it has been repeated
    top_rad_s: [f64; 3],
    top_run: [u32; 3],
}

impl Default for Tracker {
    fn default() -> Self {
        Tracker {
            acc1: 0.0,
            acc2: 0.0,
            level1: 0.0,
            level2: 0.0,
            level_sum: 0.0,
            level_n: 0.0,
            level_s: 0.0,
            frame1: 0.0,
            frame2: 0.0,
            drift1: 0.0,
            drift2: 0.0,
            last_time_s: 0.0,
            held_rad: 0.0,
            last_rate_rad_s: 0.0,
            last_block_s: 0.0,
            top_rad_s: [0.0; 3],
            top_run: [0; 3],
        }
    }
}

impl Tracker {
    /// The uncertainty after the reconstructor's step on `s` (its state `st`, step flags `flags`). 6d only; zero
    /// until the filter has levelled, and zero when `out_tau_s` is 0 (no output path: the filter's own figure is
    /// [`State::uncertainty`]).
    pub fn step(&mut self, p: &Params, st: &State, s: &Sample, flags: u8) -> Uncertainty {
        let own = st.uncertainty();
        if own == Uncertainty::default() || p.out_tau_s <= 0.0 {
            return own;
        }
        let g = STANDARD_GRAVITY_M_S2;
        let a = st.attitude.rotate(s.acc_m_s2);
        let dh2 = a[0] * a[0] + a[1] * a[1];
        if flags & (FLAG_FIRST | FLAG_GAP) != 0 || st.count <= 1 {
            // levelled from this one sample: its dynamic acceleration is the frame's error (earlier errors are gone);
            // after a gap the motion before it is the prior
            let prior2 = (LEVEL_PRIOR_RAD * LEVEL_PRIOR_RAD).max(0.5 * self.acc2 / (g * g));
            (self.level1, self.level2, self.level_sum, self.level_n) = (1.0, 1.0, prior2, 1.0);
            (self.frame1, self.frame2, self.drift1, self.drift2) = (0.0, 0.0, 0.0, 0.0);
            self.level_s = s.time_s;
            if flags & FLAG_GAP != 0 {
                let turn = self.last_rate_rad_s * (s.time_s - self.last_time_s);
                self.held_rad = turn.clamp(LEVEL_PRIOR_RAD, core::f64::consts::FRAC_PI_2);
            }
        } else {
            let dt = s.time_s - self.last_time_s;
            let k = 1.0 - (-dt / p.out_tau_s).exp();
            self.acc1 += k * (dh2 - self.acc1);
            self.acc2 += k * (self.acc1 - self.acc2);
            if self.held_rad > 0.0 && st.six.block_s < self.last_block_s {
                // the first update after the gap has levelled the attitude: the window starts now
                self.held_rad = 0.0;
                self.level_s = s.time_s;
            }
            if self.held_rad == 0.0 && s.time_s - self.level_s <= LEVEL_WINDOW_S {
                self.level_sum += 0.5 * dh2 / (g * g);
                self.level_n += 1.0;
            }
            self.level1 -= k * self.level1;
            self.level2 += k * (self.level1 - self.level2);
            // clipping: the rate lost beyond full scale turns the gyro's frame
            let mut cut2 = 0.0;
            for i in 0..3 {
                let w = s.gyro_rad_s[i].abs();
                if w > self.top_rad_s[i] {
                    (self.top_rad_s[i], self.top_run[i]) = (w, 1);
                } else if w == self.top_rad_s[i] {
                    self.top_run[i] += 1;
                } else {
                    self.top_run[i] = 0;
                }
                if w >= CLIP_MIN_RAD_S && self.top_run[i] >= CLIP_RUN {
                    cut2 += w * w;
                }
            }
            let cut = cut2.sqrt() * dt;
            self.frame1 += cut - k * self.frame1;
            self.frame2 += cut + k * (self.frame1 - self.frame2);
            let drift = st.horizontal_bias_std_rad_s() * dt;
            self.drift1 += drift - k * self.drift1;
            self.drift2 += drift + k * (self.drift1 - self.drift2);
        }
        self.last_time_s = s.time_s;
        self.last_rate_rad_s = (s.gyro_rad_s[0].powi(2) + s.gyro_rad_s[1].powi(2) + s.gyro_rad_s[2].powi(2)).sqrt();
        self.last_block_s = st.six.block_s;
        let leak_rad2 = DYN_ACC_CORR_S / (2.0 * p.out_tau_s) * 0.5 * self.acc2 / (g * g);
        let level_rad = if self.held_rad > 0.0 { self.held_rad } else { (self.level_sum / self.level_n).sqrt() };
        // past 90 deg the inclination is simply unknown
        let start_rad = (self.level2 * level_rad + self.frame2 + self.drift2).min(core::f64::consts::FRAC_PI_2);
        Uncertainty {
            inclination_rad: (start_rad * start_rad + leak_rad2 + FLOOR_RAD * FLOOR_RAD)
                .sqrt()
                .min(core::f64::consts::FRAC_PI_2),
            heading_rate_rad_s: own.heading_rate_rad_s,
            start_rad,
            leak_rad2,
        }
    }
}

impl State {
    /// The filter's std of the bias about a horizontal axis (per axis), rad/s.
    fn horizontal_bias_std_rad_s(&self) -> f64 {
        let six = &self.six;
        let v = [six.kf_att.e[0][2], six.kf_att.e[1][2], six.kf_att.e[2][2]]; // the vertical, sensor frame
        let (mut tr, mut vv) = (0.0, 0.0);
        for i in 0..3 {
            tr += six.p[B + i][B + i];
            for j in 0..3 {
                vv += v[i] * six.p[B + i][B + j] * v[j];
            }
        }
        (0.5 * (tr - vv)).max(0.0).sqrt()
    }
}
