//! COBS beyond the shared vectors: refusals of untrusted input and round trips.

mod common;

use common::Rng;
use pitatto_core::cobs::{self, CobsError};

/// (why, encoded input, output capacity, expected decoded bytes or error)
type DecodeCase = (&'static str, Vec<u8>, usize, Result<Vec<u8>, CobsError>);

#[test]
fn decode_refuses_bad_input() {
    let full_block: Vec<u8> = [&[0xFF][..], &[0x01; 254], &[0x02, 0x07]].concat();
    let full_block_raw: Vec<u8> = [&[0x01; 254][..], &[0x07]].concat();
    let cases: Vec<DecodeCase> = vec![
        ("no input decodes to no bytes", vec![], 8, Ok(vec![])),
        ("a code byte past the end", vec![0x05, 0x11, 0x22], 8, Err(CobsError::PastEnd)),
        ("a second block past the end", vec![0x02, 0x11, 0x03, 0x22], 8, Err(CobsError::PastEnd)),
        ("a zero code byte is never valid COBS", vec![0x00], 8, Err(CobsError::ZeroByte)),
        ("a zero inside a block is never valid COBS", vec![0x03, 0x11, 0x00], 8, Err(CobsError::ZeroByte)),
        ("data longer than the output", vec![0x04, 0x11, 0x22, 0x33], 2, Err(CobsError::OutputFull)),
        ("an implied zero longer than the output", vec![0x02, 0x11, 0x02, 0x22], 1, Err(CobsError::OutputFull)),
        ("a full 254-byte block implies no zero before the next", full_block, 300, Ok(full_block_raw)),
    ];
    for (why, enc, cap, want) in cases {
        let mut out = vec![0u8; cap];
        let got = cobs::decode(&mut out, &enc).map(|n| out[..n].to_vec());
        assert_eq!(got, want, "{why}");
    }
}

#[test]
fn encode_refuses_a_short_buffer() {
    let mut out = [0u8; 4];
    assert_eq!(cobs::encode(&mut out, &[1, 2, 3, 4]), Err(CobsError::OutputFull), "needs 5 bytes");
    assert_eq!(cobs::encode(&mut [], &[]), Err(CobsError::OutputFull), "even no input needs its code byte");
    assert_eq!(cobs::encode(&mut out, &[]), Ok(1), "no input encodes as 01");
    assert_eq!(out[0], 1);
}

#[test]
fn random_round_trips() {
    let mut rng = Rng::new(0xC0B5);
    for _ in 0..2000 {
        let len = rng.below(600);
        let mut raw = vec![0u8; len];
        rng.fill(&mut raw);
        if rng.below(2) == 0 {
            for b in raw.iter_mut() {
                *b = (*b).min(3); // many zeros
            }
        }
        let mut enc = vec![0u8; cobs::encoded_len_max(len)];
        let n = cobs::encode(&mut enc, &raw).unwrap();
        assert!(!enc[..n].contains(&0), "I1: no zero in encoded data");
        let mut back = vec![0u8; len];
        let m = cobs::decode(&mut back, &enc[..n]).unwrap();
        assert_eq!(&back[..m], &raw[..], "round trip of {len} bytes");
    }
}
