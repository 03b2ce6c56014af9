//! Every `#[wasm_bindgen]` export: the only code that knows JavaScript.
//!
//! The decoder is driven through buffers in WASM memory, so nothing is allocated or copied
//! per frame across the boundary: JS writes bytes into the input buffer, calls
//! [`StreamDecoder::decode`], and reads fixed-stride `f64` records from the output buffer
//! and the counters from the stats buffer, all through typed-array views.
//!
//! Reconstruction: [`reconstruct`] is the batch call (columns in, one `Float64Array` of
//! [`RECON_STRIDE`] values per sample out, registered at the first sample); [`StreamReconstructor`]
//! steps samples written into its WASM-side buffer, allocating nothing per call;
//! [`register_series`] and [`relative_attitude`] register an attitude series.
//!
//! The contract with TypeScript has one source, this file: [`contract`] returns every layout
//! below (record offsets, stats slots, strides, flag bits) as JSON, and `web/tools/build-wasm.mjs`
//! writes it to `web/src/gyro/wasm/contract.ts` at each build, which `stream.ts`,
//! `reconstruct.ts` and `attitude-stream.ts` read; `web/src/gyro/test/contract.test.ts` fails when
//! the generated file and this build disagree. Every error is a [`CoreError`] (`{ index, problem }`).

use wasm_bindgen::prelude::*;

use crate::attitude::{register_at, relative, Rodrigues, E123};
use crate::protocol::{Body, Decoder, Frame, Stats, INFO_NAME_MAX};
use crate::reconstruct::{
    reconstruct_flagged, BiasMode, Mode, Params, ReconError, Reconstructor, Sample, FLAG_FIRST, FLAG_GAP, FLAG_REST,
};

/// A refused call or sample, thrown to JS: `index` is the 0-based sample that is wrong (`undefined`
/// for an error of the call itself: lengths, names, ranges), `problem` says what is wrong in plain
/// words. JS reads both and must call `free()`.
#[wasm_bindgen(getter_with_clone)]
pub struct CoreError {
    /// 0-based index of the bad sample, or none.
    #[wasm_bindgen(readonly)]
    pub index: Option<f64>,
    /// What is wrong, e.g. "gx is not a finite number".
    #[wasm_bindgen(readonly)]
    pub problem: String,
}

impl CoreError {
    fn call(problem: impl Into<String>) -> CoreError {
        CoreError { index: None, problem: problem.into() }
    }

    /// A rejected sample: its index, and the message without its `sample N: ` prefix.
    fn sample(e: &ReconError) -> CoreError {
        let full = e.to_string();
        let prefix = format!("sample {}: ", e.index);
        let problem = full.strip_prefix(&prefix).map_or_else(|| full.clone(), str::to_owned);
        CoreError { index: Some(e.index as f64), problem }
    }
}

/// Input buffer size in bytes; JS pushes larger chunks in pieces.
const INPUT_CAPACITY: usize = 4096;
/// Output buffer size in frames; `decode` stops early when it is full.
const OUTPUT_FRAMES: usize = 64;
/// `f64` slots per output record.
const STRIDE: usize = 48;

// Record type codes (REC_TYPE): the protocol's frame types.
const TYPE_INFO: usize = 1;
const TYPE_SAMPLE: usize = 2;
const TYPE_COMPACT: usize = 3;
const TYPE_EVENT: usize = 4;

// Record layout, common part.
const REC_TYPE: usize = 0; // protocol frame type 1..4
const REC_SEQ: usize = 1;
const REC_T_US: usize = 2; // unwrapped µs (exact up to 2^53)
const REC_TIME_US: usize = 3; // raw u32 µs
                              // sample (type 2) and compact (type 3)
const REC_E123: usize = 4; // 9
const REC_GYRO: usize = 13; // 3, rad/s
const REC_ACCEL: usize = 16; // 3, m/s² (NaN for compact)
const REC_GYRO_COUNTS: usize = 19; // 3
const REC_ACCEL_COUNTS: usize = 22; // 3 (0 for compact)
const REC_STATUS: usize = 25;
const REC_RANGES: usize = 26;
const REC_QUAT_Q14: usize = 27; // 4 (compact only, else 0)
                                // info (type 1)
const REC_FW: usize = 4; // 3
const REC_MODEL: usize = 7;
const REC_RATE_HZ: usize = 8;
const REC_GYRO_FS_DPS: usize = 9;
const REC_ACCEL_FS_G: usize = 10;
const REC_NAME_UNITS: usize = 11; // count of UTF-16 units that follow
const REC_NAME: usize = 12; // up to INFO_NAME_MAX UTF-16 units (invalid UTF-8 → U+FFFD)
                            // event (type 4)
const REC_KIND: usize = 4;
const REC_VALUE: usize = 5;

const _: () = assert!(REC_NAME + INFO_NAME_MAX <= STRIDE && REC_QUAT_Q14 + 4 <= STRIDE);

/// The record layout as exported by [`contract`]: (name in TypeScript, offset).
const RECORD_LAYOUT: &[(&str, usize)] = &[
    ("type", REC_TYPE),
    ("seq", REC_SEQ),
    ("t_us", REC_T_US),
    ("time_us", REC_TIME_US),
    ("e123", REC_E123),
    ("gyro", REC_GYRO),
    ("accel", REC_ACCEL),
    ("gyroCounts", REC_GYRO_COUNTS),
    ("accelCounts", REC_ACCEL_COUNTS),
    ("status", REC_STATUS),
    ("ranges", REC_RANGES),
    ("quat_q14", REC_QUAT_Q14),
    ("fw", REC_FW),
    ("model", REC_MODEL),
    ("rateHz", REC_RATE_HZ),
    ("gyroFsDps", REC_GYRO_FS_DPS),
    ("accelFsG", REC_ACCEL_FS_G),
    ("nameUnits", REC_NAME_UNITS),
    ("name", REC_NAME),
    ("kind", REC_KIND),
    ("value", REC_VALUE),
    ("stride", STRIDE),
];

/// The stats buffer, one slot per line, in this order: the slot's name (its key in TypeScript's
/// `FrameStream.counts`) and how to read it. Adding a slot is one line here; the TypeScript side
/// picks it up from the generated contract.
const STAT_SLOTS: &[(&str, fn(&Stats) -> u64)] = &[
    ("bytes", |s| s.bytes),
    ("frames", |s| s.frames),
    ("info", |s| s.info),
    ("sample", |s| s.sample),
    ("compact", |s| s.compact),
    ("event", |s| s.event),
    ("lost", |s| s.lost),
    ("restarts", |s| s.restarts),
    ("resyncs", |s| s.resyncs),
    ("oversize", |s| s.rejects.oversize),
    ("cobs", |s| s.rejects.cobs),
    ("short", |s| s.rejects.short),
    ("crc", |s| s.rejects.crc),
    ("version", |s| s.rejects.version),
    ("unknown_type", |s| s.rejects.unknown_type),
    ("length", |s| s.rejects.length),
    ("duplicates", |s| s.duplicates),
];
const STATS_LEN: usize = STAT_SLOTS.len();

/// The decoder with its boundary buffers; JS owns it and must call `free()`.
#[wasm_bindgen]
pub struct StreamDecoder {
    decoder: Decoder,
    input: Box<[u8; INPUT_CAPACITY]>,
    output: Box<[[f64; STRIDE]; OUTPUT_FRAMES]>,
    stats: Box<[f64; STATS_LEN]>,
    consumed: usize,
}

#[wasm_bindgen]
impl StreamDecoder {
    /// A fresh decoder; allocates its three buffers once, here.
    #[wasm_bindgen(constructor)]
    pub fn new() -> StreamDecoder {
        let mut d = StreamDecoder {
            decoder: Decoder::new(),
            input: Box::new([0; INPUT_CAPACITY]),
            output: Box::new([[0.0; STRIDE]; OUTPUT_FRAMES]),
            stats: Box::new([0.0; STATS_LEN]),
            consumed: 0,
        };
        d.write_stats();
        d
    }

    /// Byte address of the input buffer in WASM memory.
    #[wasm_bindgen(js_name = inputPtr)]
    pub fn input_ptr(&self) -> usize {
        self.input.as_ptr() as usize
    }

    /// Input buffer size in bytes.
    #[wasm_bindgen(js_name = inputCapacity)]
    pub fn input_capacity(&self) -> usize {
        INPUT_CAPACITY
    }

    /// Byte address of the output records (`f64`, 8-aligned).
    #[wasm_bindgen(js_name = outputPtr)]
    pub fn output_ptr(&self) -> usize {
        self.output.as_ptr() as usize
    }

    /// Output capacity in records.
    #[wasm_bindgen(js_name = outputFrames)]
    pub fn output_frames(&self) -> usize {
        OUTPUT_FRAMES
    }

    /// `f64` slots per output record.
    #[wasm_bindgen(js_name = stride)]
    pub fn stride(&self) -> usize {
        STRIDE
    }

    /// Byte address of the stats (`f64`, one per slot of `STAT_SLOTS`, in its order).
    #[wasm_bindgen(js_name = statsPtr)]
    pub fn stats_ptr(&self) -> usize {
        self.stats.as_ptr() as usize
    }

    /// Decodes `input[start..end]` until it ends or the output is full; returns the number
    /// of records written from the start of the output. [`consumed`](Self::consumed) then
    /// says where to start the next call. Errors if the range is outside the input buffer.
    pub fn decode(&mut self, start: usize, end: usize) -> Result<usize, CoreError> {
        if start > end || end > INPUT_CAPACITY {
            return Err(CoreError::call("StreamDecoder.decode: range outside the input buffer"));
        }
        let mut written = 0;
        let mut at = start;
        for &byte in &self.input[start..end] {
            let Some(rec) = self.output.get_mut(written) else { break };
            if let Some(frame) = self.decoder.push_byte(byte) {
                write_record(rec, &frame);
                written += 1;
            }
            at += 1;
        }
        self.consumed = at;
        self.write_stats();
        Ok(written)
    }

    /// Input index where the last [`decode`](Self::decode) stopped.
    pub fn consumed(&self) -> usize {
        self.consumed
    }

    /// Forgets the partial frame, the sequence and clock state and the counts.
    pub fn reset(&mut self) {
        self.decoder.reset();
        self.consumed = 0;
        self.write_stats();
    }

    fn write_stats(&mut self) {
        let s = self.decoder.stats();
        for (slot, (_, read)) in self.stats.iter_mut().zip(STAT_SLOTS) {
            *slot = read(s) as f64;
        }
    }
}

impl Default for StreamDecoder {
    fn default() -> Self {
        Self::new()
    }
}

fn write_record(rec: &mut [f64; STRIDE], f: &Frame) {
    rec.fill(0.0);
    rec[REC_SEQ] = f64::from(f.seq);
    rec[REC_T_US] = f.t_us as f64;
    rec[REC_TIME_US] = f64::from(f.time_us);
    match &f.body {
        Body::Sample(s) => {
            rec[REC_TYPE] = TYPE_SAMPLE as f64;
            put(rec, REC_E123, s.e123());
            put(rec, REC_GYRO, s.gyro_rad_s());
            put(rec, REC_ACCEL, s.accel_m_s2());
            put(rec, REC_GYRO_COUNTS, s.gyro_counts.map(f64::from));
            put(rec, REC_ACCEL_COUNTS, s.accel_counts.map(f64::from));
            rec[REC_STATUS] = f64::from(s.status);
            rec[REC_RANGES] = f64::from(s.ranges);
        }
        Body::Compact(c) => {
            rec[REC_TYPE] = TYPE_COMPACT as f64;
            put(rec, REC_E123, c.e123());
            put(rec, REC_GYRO, c.gyro_rad_s());
            put(rec, REC_ACCEL, [f64::NAN; 3]);
            put(rec, REC_GYRO_COUNTS, c.gyro_counts.map(f64::from));
            rec[REC_STATUS] = f64::from(c.status);
            rec[REC_RANGES] = f64::from(c.ranges);
            put(rec, REC_QUAT_Q14, c.quat_q14.map(f64::from));
        }
        Body::Info(i) => {
            rec[REC_TYPE] = TYPE_INFO as f64;
            put(rec, REC_FW, i.fw_version.map(f64::from));
            rec[REC_MODEL] = f64::from(i.sensor_model);
            rec[REC_RATE_HZ] = f64::from(i.rate_hz);
            rec[REC_GYRO_FS_DPS] = f64::from(i.gyro_fs_dps);
            rec[REC_ACCEL_FS_G] = f64::from(i.accel_fs_g);
            rec[REC_NAME_UNITS] = utf16_lossy(i.name(), &mut rec[REC_NAME..REC_NAME + INFO_NAME_MAX]) as f64;
        }
        Body::Event(e) => {
            rec[REC_TYPE] = TYPE_EVENT as f64;
            rec[REC_KIND] = f64::from(e.kind);
            rec[REC_VALUE] = f64::from(e.value);
        }
    }
}

/// Writes `src` at `rec[at..at + N]`; `at` is a constant offset, so the bound is checked at compile time.
#[inline(always)]
fn put<const N: usize>(rec: &mut [f64; STRIDE], at: usize, src: [f64; N]) {
    rec[at..at + N].copy_from_slice(&src);
}

/// Writes `bytes` as UTF-16 code units into `out`, each maximal invalid UTF-8 subpart
/// replaced by U+FFFD (as `TextDecoder` does); returns the number of units. No unit count
/// exceeds the byte count, so `out.len() >= bytes.len()` always suffices; extra units are
/// dropped rather than written out of bounds.
fn utf16_lossy(bytes: &[u8], out: &mut [f64]) -> usize {
    let mut n = 0;
    let mut emit = |unit: u16| {
        if let Some(slot) = out.get_mut(n) {
            *slot = f64::from(unit);
            n += 1;
        }
    };
    for chunk in bytes.utf8_chunks() {
        for c in chunk.valid().chars() {
            let mut buf = [0u16; 2];
            for &unit in c.encode_utf16(&mut buf).iter() {
                emit(unit);
            }
        }
        if !chunk.invalid().is_empty() {
            emit(0xFFFD);
        }
    }
    n
}

// ---------------------------------------------------------------------------------------------
// Reconstruction

/// `f64` slots per record of [`reconstruct`], [`register_series`] and [`relative_attitude`]:
/// E123 column-major (9: e1x e1y e1z e2x e2y e2z e3x e3y e3z), quaternion w x y z (4, Hamilton,
/// sensor to frame, w >= 0), flags (1: FLAG_REST 1, FLAG_GAP 2, FLAG_FIRST 4; 0 for registration).
pub const RECON_STRIDE: usize = 14;
const REC_QUAT: usize = 9;
const REC_FLAGS: usize = 13;
/// `f64` slots per input sample of [`StreamReconstructor`]: t (s), gx gy gz (rad/s), ax ay az (m/s²).
const SAMPLE_F64: usize = 7;
const _: () =
    assert!(core::mem::size_of::<Sample>() == SAMPLE_F64 * 8 && core::mem::size_of::<E123>() == STREAM_OUT_F64 * 8);

/// Params from the CLI's names: mode `gyro`|`6d`, bias `none`|`start`|`auto`|`offline`,
/// rodrigues `exact`|`one-sine`; the rest are the tuned defaults.
fn params_from(mode: &str, bias: &str, rodrigues: &str) -> Result<Params, CoreError> {
    let mode = match mode {
        "gyro" => Mode::Gyro,
        "6d" => Mode::SixD,
        _ => return Err(CoreError::call(format!("unknown mode '{mode}' (gyro, 6d)"))),
    };
    let bias = match bias {
        "none" => BiasMode::None,
        "start" => BiasMode::Start,
        "auto" => BiasMode::Auto,
        "offline" => BiasMode::Offline,
        _ => return Err(CoreError::call(format!("unknown bias '{bias}' (none, start, auto, offline)"))),
    };
    let rodrigues = match rodrigues {
        "exact" => Rodrigues::Exact,
        "one-sine" => Rodrigues::OneSine,
        _ => return Err(CoreError::call(format!("unknown rodrigues '{rodrigues}' (exact, one-sine)"))),
    };
    Ok(Params { mode, bias, rodrigues, ..Params::default() })
}

/// Writes E123 and its quaternion into the first 13 slots of `rec`.
fn put_attitude(rec: &mut [f64], e: &E123) {
    for (c, col) in e.e.iter().enumerate() {
        rec[3 * c..3 * c + 3].copy_from_slice(col);
    }
    let q = e.to_quat();
    rec[REC_QUAT..REC_QUAT + 4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
}

/// Batch reconstruction of a whole recording. `time_s`: n device times (s, strictly increasing);
/// `gyro`: 3n rates (gx gy gz interleaved, rad/s); `accel`: 3n specific forces (m/s²) or empty
/// (gyro mode only; rest detection then uses the gyro alone). Returns n records of
/// [`RECON_STRIDE`] `f64`, registered at the first sample, so record 0 is the identity (6d's
/// levelled start frame included). Errors: wrong lengths, unknown names, 6d without
/// accelerometer, or a bad sample (`index` set: NaN/Inf, time not increasing).
#[wasm_bindgen]
pub fn reconstruct(
    time_s: &[f64],
    gyro: &[f64],
    accel: &[f64],
    mode: &str,
    bias: &str,
    rodrigues: &str,
) -> Result<Vec<f64>, CoreError> {
    let params = params_from(mode, bias, rodrigues)?;
    let n = time_s.len();
    let samples = samples_from(time_s, gyro, accel, &params)?;
    let (mut att, mut flags) = (Vec::new(), Vec::new());
    reconstruct_flagged(&params, &samples, &mut att, &mut flags).map_err(|e| CoreError::sample(&e))?;
    let mut out = vec![0.0; n * RECON_STRIDE];
    if n == 0 {
        return Ok(out);
    }
    let mut registered = vec![E123::IDENTITY; n];
    register_at(&att, 0, &mut registered);
    for ((rec, e), f) in out.chunks_exact_mut(RECON_STRIDE).zip(&registered).zip(&flags) {
        put_attitude(rec, e);
        rec[REC_FLAGS] = f64::from(*f);
    }
    Ok(out)
}

/// An attitude series from records of `stride` `f64` (>= 9) whose first 9 are E123 column-major.
fn series(records: &[f64], stride: usize) -> Result<Vec<E123>, CoreError> {
    if stride < 9 || records.len() % stride != 0 {
        return Err(CoreError::call(format!(
            "registration: {} values is not a whole number of records of stride {stride} (>= 9)",
            records.len()
        )));
    }
    Ok(records
        .chunks_exact(stride)
        .map(|r| E123 { e: [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]] })
        .collect())
}

fn check_index(what: &str, index: usize, n: usize) -> Result<(), CoreError> {
    if index >= n {
        return Err(CoreError::call(format!("registration: {what} {index} is outside the series (0..{n})")));
    }
    Ok(())
}

/// Registers a series at sample `index`: record k becomes E_index^T E_k (so record `index` is the
/// identity), as [`RECON_STRIDE`] records with flags 0. `records`: `stride` `f64` each, E123 first
/// (e.g. [`reconstruct`]'s output with stride 14, or plain E123 with stride 9). Registering twice
/// equals registering once at the later instant: the raw series is never lost.
#[wasm_bindgen(js_name = registerSeries)]
pub fn register_series(records: &[f64], stride: usize, index: usize) -> Result<Vec<f64>, CoreError> {
    let att = series(records, stride)?;
    check_index("index", index, att.len())?;
    let mut reg = vec![E123::IDENTITY; att.len()];
    register_at(&att, index, &mut reg);
    let mut out = vec![0.0; att.len() * RECON_STRIDE];
    for (rec, e) in out.chunks_exact_mut(RECON_STRIDE).zip(&reg) {
        put_attitude(rec, e);
    }
    Ok(out)
}

/// Relative attitude from sample `i` to sample `j`: E_i^T E_j (the sensor at j in the frame of the
/// sensor at i), as one [`RECON_STRIDE`] record. Same `records`/`stride` as [`register_series`].
#[wasm_bindgen(js_name = relativeAttitude)]
pub fn relative_attitude(records: &[f64], stride: usize, i: usize, j: usize) -> Result<Vec<f64>, CoreError> {
    let att = series(records, stride)?;
    check_index("from", i, att.len())?;
    check_index("to", j, att.len())?;
    let mut out = vec![0.0; RECON_STRIDE];
    put_attitude(&mut out, &relative(&att, i, j));
    Ok(out)
}

/// Values per output record of [`StreamReconstructor`]: E123 column-major.
const STREAM_OUT_F64: usize = 9;

/// Streaming reconstruction over buffers in WASM memory (no allocation per call): JS writes up to
/// `capacity` samples of 7 `f64` (t, gx gy gz, ax ay az) at [`input_ptr`](Self::input_ptr), calls
/// [`step`](Self::step), and reads 9 `f64` of E123 (column-major) per sample at
/// [`output_ptr`](Self::output_ptr) and one flag byte per sample at [`flags_ptr`](Self::flags_ptr).
/// The attitudes are not registered (gyro mode starts at the identity; 6d at the levelled
/// attitude). Offline bias needs the whole recording, so it is batch only. JS must call `free()`.
#[wasm_bindgen]
pub struct StreamReconstructor {
    recon: Reconstructor,
    input: Vec<Sample>,
    output: Vec<E123>,
    flags: Vec<u8>,
}

#[wasm_bindgen]
impl StreamReconstructor {
    /// A reconstructor at its start state with buffers for `capacity` (>= 1) samples, allocated
    /// once here. Names as in [`reconstruct`]; `offline` is refused.
    #[wasm_bindgen(constructor)]
    pub fn new(mode: &str, bias: &str, rodrigues: &str, capacity: usize) -> Result<StreamReconstructor, CoreError> {
        let params = params_from(mode, bias, rodrigues)?;
        if params.bias == BiasMode::Offline {
            return Err(CoreError::call(
                "StreamReconstructor: bias 'offline' needs the whole recording: use reconstruct()",
            ));
        }
        if capacity == 0 || capacity > (1 << 24) {
            return Err(CoreError::call("StreamReconstructor: capacity must be 1 ..= 16777216 samples"));
        }
        let zero = Sample { time_s: 0.0, gyro_rad_s: [0.0; 3], acc_m_s2: [0.0; 3] };
        Ok(StreamReconstructor {
            recon: Reconstructor::new(params),
            input: vec![zero; capacity],
            output: vec![E123::IDENTITY; capacity],
            flags: vec![0; capacity],
        })
    }

    /// Buffer size in samples.
    pub fn capacity(&self) -> usize {
        self.input.len()
    }

    /// Byte address of the input samples (7 `f64` each, 8-aligned).
    #[wasm_bindgen(js_name = inputPtr)]
    pub fn input_ptr(&mut self) -> usize {
        self.input.as_mut_ptr() as usize
    }

    /// Byte address of the output attitudes (9 `f64` each, column-major).
    #[wasm_bindgen(js_name = outputPtr)]
    pub fn output_ptr(&self) -> usize {
        self.output.as_ptr() as usize
    }

    /// Byte address of the output flags (1 byte each).
    #[wasm_bindgen(js_name = flagsPtr)]
    pub fn flags_ptr(&self) -> usize {
        self.flags.as_ptr() as usize
    }

    /// Steps the first `n` input samples; returns `n`. Errors if `n > capacity`, or at the first
    /// bad sample (`index` counted over the whole stream): the samples before it are
    /// consumed and their outputs written; the bad one leaves the state unchanged.
    pub fn step(&mut self, n: usize) -> Result<usize, CoreError> {
        if n > self.input.len() {
            return Err(CoreError::call("StreamReconstructor.step: n exceeds the capacity"));
        }
        self.recon
            .step_many(&self.input[..n], &mut self.output[..n], &mut self.flags[..n])
            .map_err(|e| CoreError::sample(&e))?;
        Ok(n)
    }

    /// Samples accepted so far.
    pub fn count(&self) -> f64 {
        self.recon.state().count as f64
    }

    /// Back to the start state (same params); the buffers stay.
    pub fn reset(&mut self) {
        self.recon = Reconstructor::new(*self.recon.params());
    }
}

// ---------------------------------------------------------------------------------------------
// Gait analysis (web/src/gyro/gait.ts)

/// Gait analysis of a whole session ([`crate::gait::analyse`]). `time_s`: n times (s); `gyro`: 3n
/// rates (rad/s); `accel`: 3n specific forces (m/s²) or empty; `long_axis`: 3 values (sensor frame,
/// up the shank) or empty to estimate it; `compare`: 2 bout indices or empty (the first two).
/// Returns the result as JSON (the field names of `GaitResult` in gait.ts). Errors: wrong lengths,
/// a bad sample (`index` set), a bad long axis or compare.
#[wasm_bindgen(js_name = analyseGait)]
pub fn analyse_gait(
    time_s: &[f64],
    gyro: &[f64],
    accel: &[f64],
    long_axis: &[f64],
    compare: &[f64],
) -> Result<String, CoreError> {
    use crate::gait::{analyse, GaitError, GaitInput, GaitParams};
    let long_axis = match long_axis {
        [] => None,
        [x, y, z] => Some([*x, *y, *z]),
        _ => return Err(CoreError::call("gait: longAxis must be 3 numbers (x, y, z)")),
    };
    let compare = match compare {
        [] => None,
        [a, b] if *a >= 0.0 && *b >= 0.0 && a.fract() == 0.0 && b.fract() == 0.0 => Some((*a as usize, *b as usize)),
        _ => return Err(CoreError::call("gait: compare must be 2 bout indices (whole numbers >= 0)")),
    };
    let input =
        GaitInput { t_s: time_s, gyro_rad_s: gyro, accel_m_s2: if accel.is_empty() { None } else { Some(accel) } };
    let params = GaitParams { long_axis, compare, ..GaitParams::default() };
    analyse(&params, &input).map(|r| r.to_json()).map_err(|e| match e {
        GaitError::Sample(e) => CoreError::sample(&e),
        e => CoreError::call(e.to_string()),
    })
}

// ---------------------------------------------------------------------------------------------
// The contract, for web/tools/build-wasm.mjs

/// Every layout the TypeScript side reads, as JSON: `decoder` (the record offsets of
/// `RECORD_LAYOUT`, the type codes and buffer sizes), `stats` (the slot names of `STAT_SLOTS` in
/// order), `recon` (record stride and offsets, stream sample and output strides, flag bits).
/// `web/tools/build-wasm.mjs` writes it to `web/src/gyro/wasm/contract.ts`.
#[wasm_bindgen]
pub fn contract() -> String {
    let fields =
        |pairs: &[(&str, usize)]| pairs.iter().map(|(k, v)| format!("\"{k}\":{v}")).collect::<Vec<_>>().join(",");
    let record = fields(RECORD_LAYOUT);
    let types =
        fields(&[("info", TYPE_INFO), ("sample", TYPE_SAMPLE), ("compact", TYPE_COMPACT), ("event", TYPE_EVENT)]);
    let sizes =
        fields(&[("inputCapacity", INPUT_CAPACITY), ("outputFrames", OUTPUT_FRAMES), ("nameUnitsMax", INFO_NAME_MAX)]);
    let stats = STAT_SLOTS.iter().map(|(k, _)| format!("\"{k}\"")).collect::<Vec<_>>().join(",");
    let recon = fields(&[
        ("stride", RECON_STRIDE),
        ("quat", REC_QUAT),
        ("flags", REC_FLAGS),
        ("sampleStride", SAMPLE_F64),
        ("outputStride", STREAM_OUT_F64),
    ]);
    let flags = fields(&[("rest", FLAG_REST.into()), ("gap", FLAG_GAP.into()), ("first", FLAG_FIRST.into())]);
    format!(
        "{{\"decoder\":{{\"record\":{{{record}}},\"types\":{{{types}}},{sizes}}},\"stats\":[{stats}],\"recon\":{{{recon},\"flagBits\":{{{flags}}}}}}}"
    )
}

// ---------------------------------------------------------------------------------------------
// Reconstruction quality (issue 17): the attitude's uncertainty and the recording's findings

/// `f64` slots per sample of [`reconstruct_uncertainty`]: inclination std (deg), heading-rate std (deg/s).
pub const UNCERTAINTY_STRIDE: usize = 2;

/// The samples of [`reconstruct`]'s columns, checked (6d needs the accelerometer).
fn samples_from(time_s: &[f64], gyro: &[f64], accel: &[f64], params: &Params) -> Result<Vec<Sample>, CoreError> {
    let n = time_s.len();
    if gyro.len() != 3 * n {
        return Err(CoreError::call(format!("reconstruct: gyro has {} values, expected 3 × {n}", gyro.len())));
    }
    if !accel.is_empty() && accel.len() != 3 * n {
        return Err(CoreError::call(format!(
            "reconstruct: accel has {} values, expected 3 × {n} or none",
            accel.len()
        )));
    }
    if accel.is_empty() && params.mode == Mode::SixD && n > 0 {
        return Err(CoreError::call("reconstruct: mode 6d needs the accelerometer (ax, ay, az)"));
    }
    Ok((0..n)
        .map(|k| Sample {
            time_s: time_s[k],
            gyro_rad_s: [gyro[3 * k], gyro[3 * k + 1], gyro[3 * k + 2]],
            acc_m_s2: if accel.is_empty() { [0.0; 3] } else { [accel[3 * k], accel[3 * k + 1], accel[3 * k + 2]] },
        })
        .collect())
}

/// The uncertainty of every sample's attitude for the same arguments as [`reconstruct`] (mode `6d`; bias `offline`
/// gives the smoothed one): n × [`UNCERTAINTY_STRIDE`] values, inclination std in degrees (1 sigma per horizontal
/// axis, calibrated against BROAD's reference: README "Attitude uncertainty") and the std of the bias about the
/// vertical in deg/s (how fast heading may drift). Errors as [`reconstruct`]'s, and mode `gyro`, which estimates
/// no uncertainty.
#[wasm_bindgen(js_name = reconstructUncertainty)]
pub fn reconstruct_uncertainty(
    time_s: &[f64],
    gyro: &[f64],
    accel: &[f64],
    mode: &str,
    bias: &str,
) -> Result<Vec<f64>, CoreError> {
    use crate::reconstruct::reconstruct_uncertain;
    let params = params_from(mode, bias, "exact")?;
    if params.mode != Mode::SixD {
        return Err(CoreError::call("reconstructUncertainty: only mode 6d estimates its uncertainty"));
    }
    let samples = samples_from(time_s, gyro, accel, &params)?;
    let (mut att, mut flags, mut unc) = (Vec::new(), Vec::new(), Vec::new());
    reconstruct_uncertain(&params, &samples, &mut att, &mut flags, &mut unc).map_err(|e| CoreError::sample(&e))?;
    let mut out = Vec::with_capacity(unc.len() * UNCERTAINTY_STRIDE);
    for u in &unc {
        out.extend_from_slice(&[u.inclination_rad.to_degrees(), u.heading_rate_rad_s.to_degrees()]);
    }
    Ok(out)
}

/// What limits the reconstruction of this recording, as JSON: `[{"kind": "too-short" | "no-rest" | "gap" |
/// "ends-saturated", "index": N (sample, or -1), "problem": "…"}]`, empty when nothing does. Same arguments and
/// errors as [`reconstruct`].
#[wasm_bindgen(js_name = reconstructFindings)]
pub fn reconstruct_findings(
    time_s: &[f64],
    gyro: &[f64],
    accel: &[f64],
    mode: &str,
    bias: &str,
) -> Result<String, CoreError> {
    use crate::reconstruct::{reconstruct, Finding};
    let params = params_from(mode, bias, "exact")?;
    let samples = samples_from(time_s, gyro, accel, &params)?;
    let rep = reconstruct(&params, &samples, &mut Vec::new()).map_err(|e| CoreError::sample(&e))?;
    let items: Vec<String> = rep
        .findings
        .iter()
        .map(|f| {
            let (kind, index) = match *f {
                Finding::TooShort { .. } => ("too-short", -1),
                Finding::NoRest => ("no-rest", -1),
                Finding::Gap { index, .. } => ("gap", index as i64),
                Finding::EndsSaturated { index } => ("ends-saturated", index as i64),
            };
            format!("{{\"kind\":\"{kind}\",\"index\":{index},\"problem\":\"{}\"}}", f.to_string().replace('"', "'"))
        })
        .collect();
    Ok(format!("[{}]", items.join(",")))
}
