//! Pitatto's host core: the wire-protocol decoder (docs/protocol.md) and the reconstruction
//! of attitude from raw samples. Built natively for its tests, and to WebAssembly for the page
//! and the CLI (`node web/tools/build-wasm.mjs`).
//!
//! - [`protocol`] (with [`cobs`], [`crc16`]): bytes in any chunking to frames and counts.
//! - [`attitude`]: E123 / quaternion types, the paper's Rodrigues step, re-orthonormalisation, registration.
//! - [`rest`]: rest detection and gyro-bias estimates (first rest, every rest, offline interpolation).
//! - [`reconstruct`]: gyro-only and 6-axis reconstruction; streaming is the primitive, batch is a thin loop.
//! - [`gait`]: rests, walking bouts and turns; steps, shank twist, swing, stride; two bouts compared.
//!
//! The library knows nothing of JavaScript. Every `#[wasm_bindgen]` export lives in
//! `wasm.rs`, which is compiled only for `wasm32` targets.

#![warn(missing_docs)]

pub mod attitude;
pub mod cobs;
pub mod crc16;
pub mod gait;
pub mod protocol;
pub mod reconstruct;
pub mod rest;

#[cfg(target_arch = "wasm32")]
mod wasm;
