//! Batch reconstruction: a thin loop over the streaming step; the offline bias modes add their passes here.

use super::smooth::{smooth, Forward, Uncertainty};
use super::uncertainty::Tracker;
use super::{BiasMode, Mode, Params, ReconError, Reconstructor, Sample, FLAG_GAP, FLAG_REST};
use crate::attitude::E123;
use crate::rest::BiasTrack;
use core::fmt;

/// What a batch run reports besides the attitudes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchReport {
    /// Indices of samples that followed a gap (attitude held).
    pub gaps: Vec<usize>,
    /// Number of samples at rest.
    pub rest_samples: usize,
    /// Rests used by the offline bias (empty for the other modes).
    pub rests: usize,
    /// What the user should know about this recording: the result is still given, but may be poorer.
    pub findings: Vec<Finding>,
}

/// Something about a recording that limits its reconstruction. None of them stops it: every sample still gets an
/// attitude (finite, orthonormal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Finding {
    /// Shorter than [`SHORT_S`]: no rest can be found, and 6d has too few samples to settle its inclination.
    TooShort {
        /// Duration of the recording, s.
        duration_s: f64,
    },
    /// No rest anywhere (needed by the bias modes start, auto and offline): the gyro bias comes from motion only
    /// (6d) or is not removed (gyro).
    NoRest,
    /// A gap longer than [`Params::gap_max_s`] before sample `index`: the attitude was held across it.
    Gap {
        /// 0-based index of the sample after the gap.
        index: usize,
        /// Length of the gap, s.
        duration_s: f64,
    },
    /// The last sample is at the sensor's full scale (clipped): the motion beyond it was lost, so the final
    /// attitude may be off by the rate that was cut.
    EndsSaturated {
        /// 0-based index of the last sample.
        index: usize,
    },
}

/// Recordings shorter than this (s) get [`Finding::TooShort`].
pub const SHORT_S: f64 = 1.0;

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Finding::TooShort { duration_s } => write!(
                f,
                "the recording lasts {duration_s:.2} s: too short to find a rest or settle the inclination; record at least a few seconds, starting still"
            ),
            Finding::NoRest => write!(
                f,
                "no rest found: the gyro bias was not measured; hold the sensor still for 2 s at the start of a recording"
            ),
            Finding::Gap { index, duration_s } => write!(
                f,
                "sample {index}: {duration_s:.2} s of data missing before it; the attitude was held across the gap, so any turn during it is lost"
            ),
            Finding::EndsSaturated { index } => write!(
                f,
                "sample {index}: the recording ends at the sensor's full scale (clipped); the last attitude may be off"
            ),
        }
    }
}

/// True when some gyro or accelerometer axis of the last sample sits at that axis's largest magnitude, and at least
/// three samples share exactly that magnitude: the flat top of clipping, which natural motion does not repeat.
fn ends_saturated(samples: &[Sample]) -> bool {
    let Some(last) = samples.last() else { return false };
    let axis = |s: &Sample, i: usize| if i < 3 { s.gyro_rad_s[i] } else { s.acc_m_s2[i - 3] }.abs();
    (0..6).any(|i| {
        let top = samples.iter().map(|s| axis(s, i)).fold(0.0, f64::max);
        top > 0.0 && axis(last, i) == top && samples.iter().filter(|s| axis(s, i) == top).count() >= 3
    })
}

fn findings(params: &Params, samples: &[Sample], rep: &mut BatchReport) {
    let (Some(first), Some(last)) = (samples.first(), samples.last()) else { return };
    let duration_s = last.time_s - first.time_s;
    if duration_s < SHORT_S {
        rep.findings.push(Finding::TooShort { duration_s });
    }
    let needs_rest = matches!(params.bias, BiasMode::Start | BiasMode::Auto | BiasMode::Offline);
    if needs_rest && duration_s >= SHORT_S && rep.rest_samples == 0 && rep.rests == 0 {
        rep.findings.push(Finding::NoRest);
    }
    for &index in &rep.gaps {
        rep.findings.push(Finding::Gap { index, duration_s: samples[index].time_s - samples[index - 1].time_s });
    }
    if ends_saturated(samples) {
        rep.findings.push(Finding::EndsSaturated { index: samples.len() - 1 });
    }
}

/// Batch reconstruction: every sample's attitude into `out` (cleared first). Offline bias detects the rests in a
/// first pass; 6d offline is the online filter followed by a zero-lag smoother of its inclination (see `smooth.rs`).
/// Errors name the sample index (0-based in `samples`).
pub fn reconstruct(params: &Params, samples: &[Sample], out: &mut Vec<E123>) -> Result<BatchReport, ReconError> {
    reconstruct_flagged(params, samples, out, &mut Vec::new())
}

/// [`reconstruct`], also giving every sample's step flags ([`FLAG_REST`], [`FLAG_GAP`],
/// [`FLAG_FIRST`](super::FLAG_FIRST)) in `flags` (cleared first). On error both outputs hold the samples before
/// the bad one (offline: nothing).
pub fn reconstruct_flagged(
    params: &Params,
    samples: &[Sample],
    out: &mut Vec<E123>,
    flags: &mut Vec<u8>,
) -> Result<BatchReport, ReconError> {
    run(params, samples, out, flags, None)
}

/// [`reconstruct_flagged`], also giving every sample's [`Uncertainty`] in `unc` (cleared first; 6d only, zero in
/// gyro mode). Offline, the inclination uncertainty combines the online one with that of the smoother's backward
/// average (an approximation, see `smooth.rs`); the heading rate's is the online one.
pub fn reconstruct_uncertain(
    params: &Params,
    samples: &[Sample],
    out: &mut Vec<E123>,
    flags: &mut Vec<u8>,
    unc: &mut Vec<Uncertainty>,
) -> Result<BatchReport, ReconError> {
    run(params, samples, out, flags, Some(unc))
}

fn run(
    params: &Params,
    samples: &[Sample],
    out: &mut Vec<E123>,
    flags: &mut Vec<u8>,
    unc: Option<&mut Vec<Uncertainty>>,
) -> Result<BatchReport, ReconError> {
    out.clear();
    out.reserve(samples.len());
    flags.clear();
    flags.reserve(samples.len());
    let mut rep = BatchReport::default();
    let mut r = Reconstructor::new(*params);
    let smoothing = params.bias == BiasMode::Offline && params.mode == Mode::SixD;
    if params.bias == BiasMode::Offline && params.mode == Mode::Gyro {
        // validate first so that an error names the sample before the rests are detected (6d: the forward pass
        // validates)
        let mut probe = Reconstructor::new(Params { bias: BiasMode::None, ..*params });
        for s in samples {
            probe.step(s)?;
        }
        let track = BiasTrack::detect(params.rest, samples.iter().map(|s| (s.time_s, s.gyro_rad_s, s.acc_m_s2)));
        rep.rests = track.rests.len();
        r = r.with_bias_track(track);
    }
    let mut fwd_unc = Vec::new();
    let mut tracker = Tracker::default();
    let keep_unc = unc.is_some();
    let mut fwd = if smoothing { Forward::with_capacity(samples.len()) } else { Forward::default() };
    if keep_unc {
        fwd_unc.reserve(samples.len());
    }
    for (i, s) in samples.iter().enumerate() {
        let f = match r.step(s) {
            Ok(f) => f,
            Err(e) if smoothing => {
                out.clear();
                flags.clear();
                return Err(e);
            }
            Err(e) => return Err(e),
        };
        if f & FLAG_GAP != 0 {
            rep.gaps.push(i);
        }
        if f & FLAG_REST != 0 {
            rep.rest_samples += 1;
        }
        flags.push(f);
        out.push(r.state.attitude);
        if keep_unc {
            fwd_unc.push(tracker.step(params, &r.state, s, f));
        }
        if smoothing {
            fwd.push(&r.state, s, f);
        }
    }
    findings(params, samples, &mut rep);
    if smoothing {
        smooth(params, samples, flags, &mut fwd, out, keep_unc.then_some(&mut fwd_unc[..]));
    }
    if let Some(u) = unc {
        *u = fwd_unc;
    }
    Ok(rep)
}
