//! The 6d filter's Kalman part: covariance propagation over one update block, the sequential updates from the
//! low-passed gravity direction and (at rest) from the mean gyro, and the reset of the error state.
#![allow(clippy::needless_range_loop)] // index loops over small fixed-size matrices read best as such

use super::{Coefficients, Params, State};
use crate::attitude::{norm, tilt_to_vertical, E123};

// error state: phi (2, horizontal attitude error, reference frame) | psi (2, the same error as seen by the
// low-passed gravity) | b (3) | s (6: xx yy zz xy xz yz)
pub(super) const N: usize = 13;
pub(super) const PSI: usize = 2;
pub(super) const B: usize = 4;
pub(super) const S: usize = 7;

/// Propagate the covariance over the block, then update from gravity (and from the gyro at rest), apply the
/// corrections and reset the error state.
pub(super) fn kalman(p: &Params, c: &Coefficients, st: &mut State) {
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
    let settling = six.settling(p);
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
    if settling {
        // levelling again after a gap: what the attitude error does now says nothing of the bias or the gain
        for i in 0..B {
            for j in B..m {
                pm[i][j] = 0.0;
                pm[j][i] = 0.0;
            }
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
    // the mean gyro at rest, one block late: the block before counts only if the rest lasted through this one
    let (sum, n, rest_s, block_s) = six.held;
    if six.rest_open && n > 0 {
        let nn = n as f64;
        let b = st.bias_rad_s;
        let y = [sum[0] / nn - b[0], sum[1] / nn - b[1], sum[2] / nn - b[2]];
        // rest_var is for one block's samples; a longer stretch (a rest's first update) weighs more
        let rv = if rest_s > block_s { c.rest_var * block_s / rest_s } else { c.rest_var };
        update(pm, &mut x, m, B, 3, &y, rv);
    }
    six.held =
        if six.rest_open { (six.rest_sum, six.rest_n, six.rest_s, six.block_s) } else { ([0.0; 3], 0, 0.0, 0.0) };
    // apply the error state
    six.kf_att.rotate_in_reference([x[0], x[1], 0.0]);
    if p.out_tau_s > 0.0 {
        // output path: turn the attitude so that the low-passed gravity is vertical
        let r = tilt_to_vertical(six.out_lp2);
        if r != [0.0; 3] {
            st.attitude.rotate_in_reference(r);
            six.turn.rotate_in_reference(r);
            six.turn.orthonormalise();
            let mut t = E123 { e: [six.out_lp, six.out_lp2, [0.0; 3]] };
            t.rotate_in_reference(r);
            six.out_lp = t.e[0];
            six.out_lp2 = t.e[1];
        }
    } else {
        st.attitude = six.kf_att;
        six.turn.rotate_in_reference([x[0], x[1], 0.0]);
        six.turn.orthonormalise();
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
    six.rest_s = 0.0;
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
