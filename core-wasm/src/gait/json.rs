//! [`GaitResult`] as JSON, with the field names of the TypeScript API (web/src/gyro/gait.ts). Hand-written: the
//! shape is small and fixed. A non-finite number (never produced; defence only) is written as 0.
use super::{Comparison, GaitBout, GaitResult, GaitStep, Mounting, MountingSource, Stats};
use core::fmt::Write;

struct Out(String);

impl Out {
    #[inline(never)] // called from many places: one copy keeps the WASM build small
    fn raw(&mut self, s: &str) {
        self.0.push_str(s);
    }

    #[inline(never)]
    fn num(&mut self, x: f64) {
        let x = if x.is_finite() { x } else { 0.0 };
        let _ = write!(self.0, "{x}");
    }

    #[inline(never)]
    fn int(&mut self, x: usize) {
        let _ = write!(self.0, "{x}");
    }

    #[inline(never)]
    fn string(&mut self, s: &str) {
        self.0.push('"');
        for c in s.chars() {
            match c {
                '"' => self.0.push_str("\\\""),
                '\\' => self.0.push_str("\\\\"),
                c if (c as u32) < 0x20 => {
                    let _ = write!(self.0, "\\u{:04x}", c as u32);
                }
                c => self.0.push(c),
            }
        }
        self.0.push('"');
    }

    #[inline(never)]
    fn key(&mut self, first: bool, k: &str) {
        if !first {
            self.0.push(',');
        }
        self.string(k);
        self.0.push(':');
    }

    #[inline(never)]
    fn field(&mut self, first: bool, k: &str, x: f64) {
        self.key(first, k);
        self.num(x);
    }

    #[inline(never)]
    fn nums(&mut self, xs: &[f64]) {
        self.0.push('[');
        for (i, &x) in xs.iter().enumerate() {
            if i > 0 {
                self.0.push(',');
            }
            self.num(x);
        }
        self.0.push(']');
    }

    #[inline(never)]
    fn stats(&mut self, k: &str, s: &Stats) {
        self.key(false, k);
        self.raw("{");
        self.field(true, "mean", s.mean);
        self.field(false, "sd", s.sd);
        self.key(false, "n");
        self.int(s.n);
        self.raw("}");
    }

    fn step(&mut self, s: &GaitStep) {
        self.raw("{");
        self.key(true, "bout");
        self.int(s.bout);
        self.key(false, "index");
        self.int(s.index);
        self.field(false, "toeOff_s", s.toe_off_s);
        self.field(false, "midSwing_s", s.mid_swing_s);
        self.field(false, "heelStrike_s", s.heel_strike_s);
        self.field(false, "twist_deg", s.twist_deg);
        self.field(false, "deviation_deg", s.deviation_deg);
        self.field(false, "swingRange_deg", s.swing_range_deg);
        self.field(false, "strideTime_s", s.stride_time_s);
        self.raw("}");
    }

    fn bout(&mut self, b: &GaitBout) {
        self.raw("{");
        self.key(true, "index");
        self.int(b.index);
        self.field(false, "start_s", b.start_s);
        self.field(false, "end_s", b.end_s);
        self.key(false, "steps");
        self.raw("[");
        for (i, s) in b.steps.iter().enumerate() {
            if i > 0 {
                self.raw(",");
            }
            self.step(s);
        }
        self.raw("]");
        self.key(false, "excludedSteps");
        self.int(b.excluded_steps);
        self.stats("twist_deg", &b.twist_deg);
        self.stats("deviation_deg", &b.deviation_deg);
        self.stats("swingRange_deg", &b.swing_range_deg);
        self.stats("strideTime_s", &b.stride_time_s);
        self.raw("}");
    }

    fn comparison(&mut self, c: &Comparison) {
        self.raw("{");
        self.key(true, "a");
        self.int(c.a);
        self.key(false, "b");
        self.int(c.b);
        self.field(false, "twistDiff_deg", c.twist_diff_deg);
        self.key(false, "twistDiffCi95_deg");
        self.nums(&c.twist_diff_ci95_deg);
        self.field(false, "swingDiff_deg", c.swing_diff_deg);
        self.key(false, "swingDiffCi95_deg");
        self.nums(&c.swing_diff_ci95_deg);
        self.key(false, "distinct");
        self.raw(if c.distinct { "true" } else { "false" });
        self.raw("}");
    }

    fn mounting(&mut self, m: &Mounting) {
        self.raw("{");
        self.key(true, "longAxis");
        self.nums(&m.long_axis);
        self.key(false, "sagittalAxis");
        self.nums(&m.sagittal_axis);
        self.key(false, "source");
        self.string(match m.source {
            MountingSource::Estimated => "estimated",
            MountingSource::User => "user",
        });
        self.field(false, "confidence", m.confidence);
        self.raw("}");
    }
}

/// The whole result.
pub fn result(r: &GaitResult) -> String {
    let steps: usize = r.bouts.iter().map(|b| b.steps.len()).sum();
    let mut o = Out(String::with_capacity(512 + 64 * r.segments.len() + 256 * steps));
    o.raw("{");
    o.key(true, "segments");
    o.raw("[");
    for (i, s) in r.segments.iter().enumerate() {
        if i > 0 {
            o.raw(",");
        }
        o.raw("{");
        o.key(true, "kind");
        o.string(s.kind.name());
        o.field(false, "start_s", s.start_s);
        o.field(false, "end_s", s.end_s);
        o.raw("}");
    }
    o.raw("]");
    o.key(false, "bouts");
    o.raw("[");
    for (i, b) in r.bouts.iter().enumerate() {
        if i > 0 {
            o.raw(",");
        }
        o.bout(b);
    }
    o.raw("]");
    o.key(false, "comparison");
    match &r.comparison {
        Some(c) => o.comparison(c),
        None => o.raw("null"),
    }
    o.key(false, "mounting");
    match &r.mounting {
        Some(m) => o.mounting(m),
        None => o.raw("null"),
    }
    o.key(false, "findings");
    o.raw("[");
    for (i, f) in r.findings.iter().enumerate() {
        if i > 0 {
            o.raw(",");
        }
        o.string(f);
    }
    o.raw("]}");
    o.0
}
