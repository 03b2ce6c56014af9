//! The 6d filter's per-sample part: its state, levelling, the corrected Rodrigues step, the Jacobians of the
//! horizontal attitude error accumulated over one update block, and the two accelerometer low-passes.

use super::kalman::{kalman, B, N, PSI, S};
use super::{Coefficients, Params, Sample, State};
use crate::attitude::{tilt_to_vertical, Vec3, E123};

/// The 6d filter's part of the state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct SixD {
    pub(super) levelled: bool,
    /// the filter's own attitude; the public attitude is the output path (full inclination correction)
    pub(super) kf_att: E123,
    pub(super) lp: Vec3,
    pub(super) out_lp: Vec3,
    pub(super) out_lp2: Vec3,
    pub(super) gain: [f64; 6],
    pub(super) p: [[f64; N]; N],
    // block transition since the last update: phi <- phi + tft theta; psi <- tpf phi + tpp psi + tpt theta
    pub(super) tft: [[f64; 9]; 2],
    pub(super) tpf: f64,
    pub(super) tpp: f64,
    pub(super) tpt: [[f64; 9]; 2],
    pub(super) qphi: f64,
    pub(super) block_s: f64,
    pub(super) rest_sum: Vec3,
    pub(super) rest_n: u32,
    /// time the block's rest samples cover, s (more than the block at the first update of a rest)
    pub(super) rest_s: f64,
    /// the current rest's earlier samples have been handed to the filter
    pub(super) rest_open: bool,
    /// the block before's rest evidence (sum, samples, time, block time), held back until the rest outlasts it: a
    /// motion's onset stays under the rest thresholds for a moment, so the last quiet samples are not yet known to be
    /// still
    pub(super) held: ([f64; 3], u32, f64, f64),
    /// every tilt correction the public attitude has had, composed (reference frame): the attitude is `turn` times
    /// the gyro alone's (with the learned bias and gain), which the offline smoother needs
    pub(super) turn: E123,
    /// time since the low-passes restarted at a gap, s (infinite before any gap)
    pub(super) since_gap_s: f64,
}

impl SixD {
    /// The start state: not yet levelled, covariance at its priors.
    pub(super) fn new(p: &Params) -> Self {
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
            rest_s: 0.0,
            rest_open: false,
            held: ([0.0; 3], 0, 0.0, 0.0),
            turn: E123::IDENTITY,
            since_gap_s: f64::INFINITY,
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
        six
    }

    /// Levelling again after a gap: for GAP_SETTLE_TAUS low-pass time constants the updates correct the attitude alone.
    pub(super) fn settling(&self, p: &Params) -> bool {
        self.since_gap_s < GAP_SETTLE_TAUS * p.acc_tau_s
    }
}

/// Inclination variance (rad^2) after a gap, levelled from one moving sample: its dynamic acceleration's tilt, up to
/// about 18 deg (1 sigma), as the gap's held-attitude variance always was.
const GAP_INCLINATION_VAR: f64 = 0.1;
/// After a gap, the updates correct the attitude alone for this many low-pass time constants (the re-levelling's
/// error has decayed to 5 % by then): while it decays, its correlation with the motion would read as a gyro gain.
const GAP_SETTLE_TAUS: f64 = 3.0;

/// One 6d step: integrate the corrected rate into both attitudes, accumulate the block's Jacobians and low-passes,
/// and run the Kalman update when the block is full. `rest_upd`: this sample's gyro may update the bias; at the first
/// such sample of a rest, the whole quiet stretch so far does (the samples before the rest was declared), so that
/// the bias about the vertical, which motion may never show, is as good as the gyro-only modes' rest mean.
#[inline]
pub(super) fn six_step(p: &Params, c: &Coefficients, st: &mut State, s: &Sample, dt: f64, gap: bool, rest_upd: bool) {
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
        // unknown motion during the gap: the held attitude may be far off. Level it again from this sample (the
        // smallest turn, so heading stays as held), restart the low-passes there, and open the inclination
        // covariance with no correlation to the bias and gain: the error now comes from this one sample's dynamic
        // acceleration, not from anything the gyro did, so the updates that remove it must not move what the
        // filter learned before the gap.
        let r = tilt_to_vertical(six.kf_att.rotate(s.acc_m_s2));
        six.kf_att.rotate_in_reference(r);
        let r = tilt_to_vertical(st.attitude.rotate(s.acc_m_s2));
        st.attitude.rotate_in_reference(r);
        six.turn.rotate_in_reference(r);
        six.turn.orthonormalise();
        six.lp = six.kf_att.rotate(s.acc_m_s2);
        six.out_lp = st.attitude.rotate(s.acc_m_s2);
        six.out_lp2 = six.out_lp;
        for i in 0..B {
            for j in 0..N {
                six.p[i][j] = 0.0;
                six.p[j][i] = 0.0;
            }
        }
        // the low-pass restarts at this sample, so it sees the same error: psi = phi, fully correlated
        for r in 0..2 {
            for (i, j) in [(r, r), (r, PSI + r), (PSI + r, r), (PSI + r, PSI + r)] {
                six.p[i][j] = GAP_INCLINATION_VAR;
            }
        }
        six.since_gap_s = 0.0;
        six.held.1 = 0; // the rest it belonged to cannot span the gap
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
    // after a gap each low-pass is the running mean of what came since, until its own memory is shorter: a
    // restart from one moving sample would otherwise hold that sample's dynamic acceleration for several tau
    six.since_gap_s += dt;
    let fresh = dt / six.since_gap_s;
    // Jacobians of the horizontal attitude error w.r.t. bias and gain errors, accumulated over the block; the
    // low-passed gravity sees the error through the same first-order low-pass
    let e = &six.kf_att.e;
    let k = (1.0 - (-dt / p.acc_tau_s).exp()).max(fresh);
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
        let ko = (1.0 - (-dt / p.out_tau_s).exp()).max(fresh);
        for i in 0..3 {
            six.out_lp[i] += ko * (ao[i] - six.out_lp[i]);
            six.out_lp2[i] += ko * (six.out_lp[i] - six.out_lp2[i]);
        }
    }
    if rest_upd {
        match st.rest.finish() {
            Some(seg) if !six.rest_open => {
                // the stretch includes this sample
                for i in 0..3 {
                    six.rest_sum[i] += seg.mean_gyro_rad_s[i] * seg.samples as f64;
                }
                six.rest_n += seg.samples as u32;
                six.rest_s += seg.end_s - seg.start_s;
            }
            _ => {
                for i in 0..3 {
                    six.rest_sum[i] += s.gyro_rad_s[i];
                }
                six.rest_n += 1;
            }
        }
        six.rest_s += dt;
        six.rest_open = true;
    } else {
        six.rest_open = false;
    }
    six.block_s += dt;
    if six.block_s >= p.update_period_s {
        kalman(p, c, st);
    }
}

/// Start attitude from one accelerometer sample: the smallest rotation taking the sensor-frame direction `a` to +z.
fn level_from(a: Vec3) -> E123 {
    let mut e = E123::IDENTITY;
    e.rotate_in_reference(tilt_to_vertical(a));
    e
}
