//! The shank's axes in the sensor frame, for any mounting.
//!
//! - Long axis: the mean accelerometer over the rests (standing: gravity reads +g up the shank), normalised; so it
//!   points up the shank whichever way the sensor is strapped, upside down included. Without a rest, the mean over
//!   the whole session (dynamic acceleration averages out; less accurate). The caller may give it instead.
//! - Sagittal axis: the dominant axis of the gyro while moving, within the plane across the long axis (a 2x2 PCA
//!   of the projected rate, uncentred), so that twist and turns, which are about the long axis, do not tilt it.
//!   Its sign makes the forward swing positive: swing peaks (4-6 rad/s) outweigh stance (1-3 rad/s), so the third
//!   moment of the rate about it is positive.
//! - Confidence: (l1 - l2) / (l1 + l2) of that PCA (1 = a purely planar swing), times 1 for >= 1 s of rest whose
//!   mean is within 10 % of g (0.5 otherwise; 0.3 without a rest; 1 for the caller's axis).
//! - The vertical in the reconstruction's frame (for turns and progression): sum of E a over the rests (or the
//!   whole session), or the long axis at the first rest when there is no accelerometer.
use super::segment::G_M_S2;
use super::{accel, gyro, Dec, GaitInput, GaitParams, Mounting, MountingSource};
use crate::attitude::{cross, dot, norm, Vec3, E123};
use core::ops::Range;

/// The axes and the frame facts the measures need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axes {
    /// Long and sagittal axes, source, confidence.
    pub mounting: Mounting,
    /// Forward axis, sensor frame: long x sagittal (the direction the ankle moves in forward swing).
    pub forward: Vec3,
    /// The vertical (up) in the reconstruction's reference frame, unit.
    pub up_ref: Vec3,
}

fn unit(v: Vec3) -> Option<Vec3> {
    let m = norm(v);
    if m.is_finite() && m > 1e-9 {
        Some([v[0] / m, v[1] / m, v[2] / m])
    } else {
        None
    }
}

fn in_rest(rests: &[Range<usize>], k: usize, cursor: &mut usize) -> bool {
    while *cursor < rests.len() && rests[*cursor].end <= k {
        *cursor += 1;
    }
    *cursor < rests.len() && rests[*cursor].contains(&k)
}

/// Estimates the axes (or takes the caller's long axis, unit). Returns `None`, with a finding, when they cannot
/// be found: no accelerometer and no long axis given, or no motion to find the swing from.
pub fn estimate(
    _p: &GaitParams,
    input: &GaitInput,
    rests: &[Range<usize>],
    att: &[E123],
    user_axis: Option<Vec3>,
    findings: &mut Vec<String>,
) -> Option<Axes> {
    let n = input.t_s.len();
    let rest_s: f64 = rests.iter().map(|r| input.t_s[r.end - 1] - input.t_s[r.start]).sum();
    let sum_over = |ks: &mut dyn Iterator<Item = usize>, f: &dyn Fn(usize) -> Vec3| {
        let mut s = [0.0; 3];
        for k in ks {
            let v = f(k);
            s = [s[0] + v[0], s[1] + v[1], s[2] + v[2]];
        }
        s
    };
    let rest_samples = || rests.iter().flat_map(|r| r.clone());
    let has_accel = input.accel_m_s2.is_some();

    let (long, gravity_quality, source) = if let Some(l) = user_axis {
        (l, 1.0, MountingSource::User)
    } else if !has_accel {
        findings.push(
            "no accelerometer: the shank's long axis cannot be estimated; give it (longAxis, or --long-axis x,y,z)"
                .to_string(),
        );
        return None;
    } else if !rests.is_empty() {
        let count = rests.iter().map(|r| r.len()).sum::<usize>() as f64;
        let s = sum_over(&mut rest_samples(), &|k| accel(input, k).unwrap_or([0.0; 3]));
        let mean = [s[0] / count, s[1] / count, s[2] / count];
        let good = rest_s >= 1.0 && (norm(mean) - G_M_S2).abs() < 0.1 * G_M_S2;
        let Some(l) = unit(mean) else {
            findings.push("the accelerometer reads zero at rest: the long axis cannot be estimated".to_string());
            return None;
        };
        (l, if good { 1.0 } else { 0.5 }, MountingSource::Estimated)
    } else {
        findings.push(
            "no standing rest found: the long axis comes from the mean acceleration of the whole session (less \
             accurate); stand still for a second before walking, or give the long axis"
                .to_string(),
        );
        let s = sum_over(&mut (0..n), &|k| accel(input, k).unwrap_or([0.0; 3]));
        let Some(l) = unit(s) else {
            findings.push("the accelerometer reads zero: the long axis cannot be estimated".to_string());
            return None;
        };
        (l, 0.3, MountingSource::Estimated)
    };

    // a basis (u, v) of the plane across the long axis
    let pick = if long[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let u = unit(cross(long, pick))?;
    let v = cross(long, u);
    let (mut suu, mut suv, mut svv) = (0.0, 0.0, 0.0);
    let mut cursor = 0;
    for k in 0..n {
        if in_rest(rests, k, &mut cursor) {
            continue;
        }
        let w = gyro(input, k);
        let (a, b) = (dot(w, u), dot(w, v));
        suu += a * a;
        suv += a * b;
        svv += b * b;
    }
    if suu + svv < 1e-6 * n as f64 {
        findings.push("the sensor hardly moved: there is no swing to find the leg's axes from".to_string());
        return None;
    }
    let phi = 0.5 * (2.0 * suv).atan2(suu - svv);
    let (sp, cp) = phi.sin_cos();
    let mut sag = [cp * u[0] + sp * v[0], cp * u[1] + sp * v[1], cp * u[2] + sp * v[2]];
    let half = 0.5 * (suu + svv);
    let root = (0.25 * (suu - svv) * (suu - svv) + suv * suv).sqrt();
    let planarity = if half > 0.0 { root / half } else { 0.0 };
    let mut m3 = 0.0;
    cursor = 0;
    for k in 0..n {
        if !in_rest(rests, k, &mut cursor) {
            m3 += dot(gyro(input, k), sag).powi(3);
        }
    }
    if m3 < 0.0 {
        sag = [-sag[0], -sag[1], -sag[2]];
    }
    let forward = cross(long, sag);

    let up_ref = if has_accel {
        let s = if rests.is_empty() {
            sum_over(&mut (0..n), &|k| att[k].rotate(accel(input, k).unwrap_or([0.0; 3])))
        } else {
            sum_over(&mut rest_samples(), &|k| att[k].rotate(accel(input, k).unwrap_or([0.0; 3])))
        };
        unit(s).unwrap_or_else(|| att[0].rotate(long))
    } else {
        att[rests.first().map_or(0, |r| r.start)].rotate(long)
    };

    let confidence = (planarity * gravity_quality).clamp(0.0, 1.0);
    if source == MountingSource::Estimated {
        let (i, big) = (0..3).map(|i| (i, long[i])).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap_or((0, 1.0));
        if !(i == 0 && big > 0.0) {
            let sign = if big < 0.0 { '-' } else { '+' };
            let axis = ['x', 'y', 'z'][i];
            let how = if i == 0 { "upside down" } else { "sideways" };
            findings.push(format!(
                "the shank's long axis is along the sensor's {sign}{axis} axis (mounted {how}?): the analysis corrects for it"
            ));
        }
    }
    if confidence < 0.5 {
        findings.push(format!(
            "the mounting estimate is uncertain (confidence {}): strap the sensor firmly below the knee, \
             stand still before walking, or give the long axis",
            Dec(confidence, 2)
        ));
    }
    Some(Axes { mounting: Mounting { long_axis: long, sagittal_axis: sag, source, confidence }, forward, up_ref })
}
