//! Pitatto's host core: the wire-protocol decoder (docs/protocol.md). Built natively for its
//! tests, and to WebAssembly for the page and the CLI (`node web/tools/build-wasm.mjs`).
//!
//! The library knows nothing of JavaScript. Every `#[wasm_bindgen]` export lives in
//! `wasm.rs`, which is compiled only for `wasm32` targets.

#![warn(missing_docs)]

pub mod cobs;
pub mod crc16;
pub mod protocol;

#[cfg(target_arch = "wasm32")]
mod wasm;
