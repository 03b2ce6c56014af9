//! Every `#[wasm_bindgen]` export: the only code that knows JavaScript.
//!
//! The decoder is driven through buffers in WASM memory, so nothing is allocated or copied
//! per frame across the boundary: JS writes bytes into the input buffer, calls
//! [`StreamDecoder::decode`], and reads fixed-stride `f64` records from the output buffer
//! and the counters from the stats buffer, all through typed-array views. The record layout
//! is the contract with `web/src/gyro/stream.ts` (the `REC_*` offsets below).

use wasm_bindgen::prelude::*;

use crate::protocol::{Body, Decoder, Frame, INFO_NAME_MAX};

/// Input buffer size in bytes; JS pushes larger chunks in pieces.
const INPUT_CAPACITY: usize = 4096;
/// Output buffer size in frames; `decode` stops early when it is full.
const OUTPUT_FRAMES: usize = 64;
/// `f64` slots per output record.
const STRIDE: usize = 48;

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

/// Stats buffer slots, in this order.
const STATS_LEN: usize = 16;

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

    /// Byte address of the stats (`f64` × 16): bytes frames info sample compact event lost
    /// restarts resyncs oversize cobs short crc version unknown_type length.
    #[wasm_bindgen(js_name = statsPtr)]
    pub fn stats_ptr(&self) -> usize {
        self.stats.as_ptr() as usize
    }

    /// Decodes `input[start..end]` until it ends or the output is full; returns the number
    /// of records written from the start of the output. [`consumed`](Self::consumed) then
    /// says where to start the next call. Errors if the range is outside the input buffer.
    pub fn decode(&mut self, start: usize, end: usize) -> Result<usize, JsError> {
        if start > end || end > INPUT_CAPACITY {
            return Err(JsError::new("StreamDecoder.decode: range outside the input buffer"));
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
        let r = &s.rejects;
        let values = [
            s.bytes,
            s.frames,
            s.info,
            s.sample,
            s.compact,
            s.event,
            s.lost,
            s.restarts,
            s.resyncs,
            r.oversize,
            r.cobs,
            r.short,
            r.crc,
            r.version,
            r.unknown_type,
            r.length,
        ];
        for (slot, v) in self.stats.iter_mut().zip(values) {
            *slot = v as f64;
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
            rec[REC_TYPE] = 2.0;
            put(rec, REC_E123, s.e123());
            put(rec, REC_GYRO, s.gyro_rad_s());
            put(rec, REC_ACCEL, s.accel_m_s2());
            put(rec, REC_GYRO_COUNTS, s.gyro_counts.map(f64::from));
            put(rec, REC_ACCEL_COUNTS, s.accel_counts.map(f64::from));
            rec[REC_STATUS] = f64::from(s.status);
            rec[REC_RANGES] = f64::from(s.ranges);
        }
        Body::Compact(c) => {
            rec[REC_TYPE] = 3.0;
            put(rec, REC_E123, c.e123());
            put(rec, REC_GYRO, c.gyro_rad_s());
            put(rec, REC_ACCEL, [f64::NAN; 3]);
            put(rec, REC_GYRO_COUNTS, c.gyro_counts.map(f64::from));
            rec[REC_STATUS] = f64::from(c.status);
            rec[REC_RANGES] = f64::from(c.ranges);
            put(rec, REC_QUAT_Q14, c.quat_q14.map(f64::from));
        }
        Body::Info(i) => {
            rec[REC_TYPE] = 1.0;
            put(rec, REC_FW, i.fw_version.map(f64::from));
            rec[REC_MODEL] = f64::from(i.sensor_model);
            rec[REC_RATE_HZ] = f64::from(i.rate_hz);
            rec[REC_GYRO_FS_DPS] = f64::from(i.gyro_fs_dps);
            rec[REC_ACCEL_FS_G] = f64::from(i.accel_fs_g);
            rec[REC_NAME_UNITS] = utf16_lossy(i.name(), &mut rec[REC_NAME..REC_NAME + INFO_NAME_MAX]) as f64;
        }
        Body::Event(e) => {
            rec[REC_TYPE] = 4.0;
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
