//! 6d offline: a zero-lag smoother of the online output path, built not to lose to the online pass.
//!
//! The forward pass is the online filter itself, so its attitude at every instant is what a live device shows. Its
//! public attitude is the gyro's attitude (with the learned bias and gain) turned, at every update, so that a
//! two-stage low-pass H (time constant `out_tau_s` each) of the accelerometer is vertical. With those turns taken
//! off (`turn`, kept by the filter), the attitude is the gyro's alone: a frame where gravity stands still up to the
//! gyro's slow residual drift. In that frame the online estimate of gravity is simply H applied to the rotated
//! accelerometer, and the dynamic acceleration leaks into it through H, with H's lag.
//!
//! Offline, the same two stages run once more backwards over that estimate (forward-backward filtering): the
//! dynamic acceleration then leaks through |H|^2 <= |H| at every frequency and there is no lag, so the drift of the
//! gyro's frame is followed too. Heading stays the online one (only the inclination is turned): no pass observes
//! heading, so the learned bias and gain can add no heading drift the online result does not have.
//!
//! The ends: the backward stages start at the end of the recording (and before each gap, across which nothing is
//! known of the turn) from the online estimate there, so the last sample is the online one. The part of the
//! backward memory that would lie beyond the end (its start value's weight, 1 at the end, decaying over about
//! 2 `out_tau_s`) is filled with the online estimate at the same instant instead: near the end the result is the
//! online one, and the backward pass's own information takes over as it grows.
//!
//! Rests (declared, with the quiet stretch before the declaration): the accelerometer measures gravity alone, so
//! there the estimate is the mean accelerometer of the rest, in the sensor frame (the sensor does not turn, whatever
//! the gyro's not yet learned bias does meanwhile): so far in the forward stages, the whole rest's in the backward
//! ones. Both stages leave a rest from that mean.
//!
//! Measured (`npm run bench -- accuracy`, and tests/reconstruct_offline.rs): on simulated recordings (exact truth)
//! the inclination error is 3-15x smaller than online's; on BROAD the mean equals the previous smoother's, but the
//! fast translation trial (15) is worse than online, where removing the online pass's leakage at the motion's
//! frequency makes the error against the optical reference larger. The bench prints each trial that loses.

use super::kalman::B;
use super::uncertainty::FLOOR_RAD;
use super::{Params, Sample, State, FLAG_GAP, FLAG_REST};
use crate::attitude::{norm, tilt_to_vertical, Vec3, E123};

/// The uncertainty of one sample's 6d attitude (standard deviations).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Uncertainty {
    /// Inclination (tilt from vertical) error, rad: small once gravity has been seen, large after a gap or levelling
    /// from a moving sensor.
    pub inclination_rad: f64,
    /// Error of the gyro bias about the vertical, rad/s: how fast heading may drift from here (heading itself is
    /// relative and never corrected). Large when the sensor has not yet turned enough, or rested, to learn it.
    pub heading_rate_rad_s: f64,
    /// the inclination's parts the offline smoother combines (uncertainty.rs): the std of the gyro frame's error
    /// from levelling, clipping and the bias (rad), and the variance of the dynamic acceleration's leak (rad^2)
    pub(super) start_rad: f64,
    pub(super) leak_rad2: f64,
}

impl State {
    /// 6d: the filter's own error covariance of its internal attitude, as stds. Zero in gyro mode. Its inclination
    /// uses the filter's tuning noises, so it is conservative (about 3x on BROAD) and nearly constant; the public
    /// attitude's calibrated figure is [`UncertaintyTracker`](super::UncertaintyTracker)'s, which
    /// [`reconstruct_uncertain`](super::reconstruct_uncertain) gives.
    pub fn uncertainty(&self) -> Uncertainty {
        let six = &self.six;
        if !six.levelled {
            return Uncertainty::default();
        }
        let v = [six.kf_att.e[0][2], six.kf_att.e[1][2], six.kf_att.e[2][2]]; // the vertical, sensor frame
        let mut hv = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                hv += v[i] * six.p[B + i][B + j] * v[j];
            }
        }
        Uncertainty {
            inclination_rad: (0.5 * (six.p[0][0] + six.p[1][1])).max(0.0).sqrt(),
            heading_rate_rad_s: hv.max(0.0).sqrt(),
            ..Uncertainty::default()
        }
    }
}

/// What the forward (online) pass leaves for the smoother, per sample: the accelerometer in the frame of the gyro
/// alone (the public attitude with its tilt corrections taken off), and the corrections themselves.
#[derive(Default)]
pub(super) struct Forward {
    /// accelerometer in the gyro-alone reference frame, m/s^2
    pub(super) acc_g: Vec<Vec3>,
    /// (first sample, composed tilt corrections from it on): the public attitude is turn * gyro-alone's
    pub(super) turns: Vec<(usize, E123)>,
    /// the sample belongs to a rest: declared, or the quiet stretch before it was declared
    pub(super) still: Vec<bool>,
}

impl Forward {
    pub(super) fn with_capacity(n: usize) -> Self {
        Forward { acc_g: Vec::with_capacity(n), turns: Vec::new(), still: Vec::with_capacity(n) }
    }

    /// Record one forward sample (after its step; `flags` its step flags).
    pub(super) fn push(&mut self, st: &State, s: &Sample, flags: u8) {
        let rest = flags & FLAG_REST != 0;
        self.still.push(rest);
        let n = self.still.len();
        if rest && !(n >= 2 && self.still[n - 2]) {
            // a rest was just declared: its quiet stretch began before
            if let Some(seg) = st.rest.finish() {
                let from = n.saturating_sub(seg.samples as usize);
                self.still[from..].iter_mut().for_each(|x| *x = true);
            }
        }
        let turn = st.six.turn;
        if self.turns.last().map_or(true, |(_, t)| *t != turn) {
            self.turns.push((self.acc_g.len(), turn));
        }
        self.acc_g.push(turn.rotate_inv(st.attitude.rotate(s.acc_m_s2)));
    }
}

/// One low-pass gain per interval, reusing the last one while the interval repeats (the usual case).
struct Gain {
    tau_s: f64,
    dt_s: f64,
    k: f64,
}

impl Gain {
    fn at(&mut self, dt_s: f64) -> f64 {
        if dt_s != self.dt_s {
            self.dt_s = dt_s;
            self.k = 1.0 - (-dt_s / self.tau_s).exp();
        }
        self.k
    }
}

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Turn `e` in the reference frame by the smallest rotation that takes the direction of `v` (reference frame) to
/// +z: `e.rotate_in_reference(tilt_to_vertical(v))`, with the angle's cosine and sine taken from `v` itself instead
/// of through atan2 and sin_cos (this runs once per sample).
fn level_along(e: &mut E123, v: Vec3) {
    let l = norm(v);
    let h = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if l == 0.0 || h < 1e-15 * l {
        if v[2] < 0.0 {
            e.rotate_in_reference(tilt_to_vertical(v)); // upside down: a half turn
        }
        return;
    }
    let (c, sn) = (v[2] / l, h / l);
    let r = [v[1] / h, -v[0] / h, 0.0]; // v x z, unit
    let one_c = 1.0 - c;
    for p in e.e.iter_mut() {
        let rp = (r[0] * p[0] + r[1] * p[1]) * one_c;
        let rx = [r[1] * p[2], -r[0] * p[2], r[0] * p[1] - r[1] * p[0]]; // r x p
        *p = [p[0] * c + r[0] * rp + rx[0] * sn, p[1] * c + r[1] * rp + rx[1] * sn, p[2] * c + rx[2] * sn];
    }
}

/// Smooth: `out` holds the forward attitudes and `flags` their step flags; on return `out` is the smoothed
/// attitude. `unc`, if given, holds the forward uncertainties and gets the smoothed ones.
pub(super) fn smooth(
    params: &Params,
    samples: &[Sample],
    flags: &[u8],
    fwd: &mut Forward,
    out: &mut [E123],
    mut unc: Option<&mut [Uncertainty]>,
) {
    let n = samples.len();
    let gap = |k: usize| flags[k] & FLAG_GAP != 0;
    if n < 2 || params.out_tau_s <= 0.0 || fwd.acc_g.len() != n {
        return;
    }
    let mut gain = Gain { tau_s: params.out_tau_s, dt_s: f64::NAN, k: 0.0 };
    let (turns, still) = (&fwd.turns, &fwd.still);
    // gyro-alone attitude at k: the forward attitude with its tilt corrections taken off
    let gyro_alone = |turn: &E123, e: &E123| turn.transpose().mul(e);
    // forward: the online output path's two stages in the gyro-alone frame; `f` ends up holding the second stage
    let f = &mut fwd.acc_g;
    let (mut f1, mut f2) = (f[0], f[0]);
    let (mut rest_sum, mut rest_n) = ([0.0; 3], 0.0);
    let mut cur = 0;
    for k in 0..n {
        while cur + 1 < turns.len() && turns[cur + 1].0 <= k {
            cur += 1;
        }
        if still[k] {
            let a = samples[k].acc_m_s2;
            for i in 0..3 {
                rest_sum[i] += a[i];
            }
            rest_n += 1.0;
            let mean = [rest_sum[0] / rest_n, rest_sum[1] / rest_n, rest_sum[2] / rest_n];
            f1 = gyro_alone(&turns[cur].1, &out[k]).rotate(mean);
            f2 = f1;
        } else {
            (rest_sum, rest_n) = ([0.0; 3], 0.0);
            let y = f[k];
            if k == 0 || gap(k) {
                (f1, f2) = (y, y); // as the online path: unknown turn during a gap
            } else {
                let g = gain.at(samples[k].time_s - samples[k - 1].time_s);
                for i in 0..3 {
                    f1[i] += g * (y[i] - f1[i]);
                    f2[i] += g * (f1[i] - f2[i]);
                }
            }
        }
        f[k] = f2;
    }
    // backward: the same two stages over `f` from the end. (m1, m2): the weight they give their start value.
    let (mut b1, mut b2, mut start) = (f[n - 1], f[n - 1], f[n - 1]);
    let (mut m1, mut m2) = (0.0, 0.0);
    // the whole rest's mean accelerometer, sensor frame
    let mut rest_mean = [0.0; 3];
    // the uncertainty's parts through the same stages: the start error's std (correlated: averaged as a std) and
    // the leak's variance
    let (mut s1, mut s2, mut l1, mut l2) = (0.0, 0.0, 0.0, 0.0);
    for k in (0..n).rev() {
        while turns[cur].0 > k {
            cur -= 1;
        }
        let turn = &turns[cur].1;
        let (sf, lf) = unc.as_deref().map_or((0.0, 0.0), |u| (u[k].start_rad, u[k].leak_rad2));
        let end = k == n - 1 || gap(k + 1);
        if still[k] {
            let g = gyro_alone(turn, &out[k]);
            if end || !still[k + 1] {
                rest_mean = g.rotate_inv(f[k]); // the forward mean at the rest's last sample: the whole rest's
            }
            b1 = g.rotate(rest_mean);
            b2 = b1;
            (m1, m2) = (0.0, 0.0);
            // the whole rest's mean accelerometer: no dynamic acceleration, no error of the gyro's frame
            (s1, s2, l1, l2) = (0.0, 0.0, 0.0, 0.0);
        } else if end {
            // the online vertical, in the gyro-alone frame: the last sample stays the online one
            start = turn.rotate_inv([0.0, 0.0, norm(f[k])]);
            (b1, b2) = (start, start);
            (m1, m2) = (1.0, 1.0);
            (s1, s2, l1, l2) = (sf, sf, lf, lf);
            continue;
        } else {
            let g = gain.at(samples[k + 1].time_s - samples[k].time_s);
            for i in 0..3 {
                b1[i] += g * (f[k][i] - b1[i]);
                b2[i] += g * (b1[i] - b2[i]);
            }
            m1 -= g * m1;
            m2 += g * (m1 - m2);
            s1 += g * (sf - s1);
            s2 += g * (s1 - s2);
            l1 += g * (lf - l1);
            l2 += g * (l1 - l2);
        }
        // the start value's share is filled with the online estimate at this instant
        let d = sub(f[k], start);
        let z = [b2[0] + m2 * d[0], b2[1] + m2 * d[1], b2[2] + m2 * d[2]];
        level_along(&mut out[k], turn.rotate(z));
        if let Some(u) = unc.as_deref_mut() {
            // forward-backward: the leak passes |H|^2, 5/8 of H's variance; the start value's share m2 is the online
            // estimate's (errors taken as fully correlated: stds add)
            let off = (s2 * s2 + 0.625 * l2 + FLOOR_RAD * FLOOR_RAD).sqrt();
            let on = u[k].inclination_rad;
            u[k].inclination_rad = (1.0 - m2) * off + m2 * on;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_along_is_the_rotation_tilt_to_vertical_gives() {
        // (v, why)
        for (v, why) in [
            ([0.3, -0.2, 9.7], "a small tilt"),
            ([5.0, 4.0, -1.0], "more than 90 deg"),
            ([0.0, 0.0, 9.8], "already vertical"),
            ([0.0, 0.0, -9.8], "upside down"),
            ([1e-9, 0.0, 1.0], "a tilt near rounding"),
        ] {
            let mut a = E123::from_quat(crate::attitude::Quat::from_rotvec([0.4, -0.7, 1.1]));
            let mut b = a;
            a.rotate_in_reference(tilt_to_vertical(v));
            level_along(&mut b, v);
            assert!(a.angle_to(&b) < 1e-12, "{why}: {:e} rad apart", a.angle_to(&b));
        }
    }
}
