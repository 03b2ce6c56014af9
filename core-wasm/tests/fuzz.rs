//! Property tests of the decoder (invariant I7): any bytes, any chunking, any corruption;
//! it never panics, and its counts add up. Seeded, so a failure reproduces.

mod common;

use common::{event_wire, info_wire, sample_wire, Rng};
use pitatto_core::protocol::{Body, Decoder, Frame, Stats};

/// Invariants every decoder state must satisfy.
fn check_counts(s: &Stats, bytes: usize, what: &str) {
    assert_eq!(s.bytes, bytes as u64, "{what}: bytes");
    assert_eq!(s.frames, s.info + s.sample + s.compact + s.event, "{what}: frames = sum of types");
    assert_eq!(s.resyncs, s.rejects.total(), "{what}: one reason per resync");
    // every delivered frame and every rejected segment ends at a distinct 00
    assert!(s.frames + s.resyncs <= bytes as u64, "{what}: more outcomes than delimiters");
}

fn frames_of(d: &mut Decoder, bytes: &[u8], chunks: &mut Rng) -> Vec<Frame> {
    let mut out = Vec::new();
    let mut rest = bytes;
    while !rest.is_empty() {
        let n = 1 + chunks.below(80).min(rest.len() - 1);
        d.push(&rest[..n], |f| out.push(*f));
        rest = &rest[n..];
    }
    out
}

/// A valid recording: boot, then samples with an info frame every 100 and a few events.
fn recording(n: u16) -> Vec<u8> {
    let mut b = vec![0u8];
    b.extend(info_wire(0, 0, b"pitatto-sim"));
    b.extend(event_wire(0, 0, 3, 0));
    for k in 0..n {
        let t = u32::from(k) * 10_000;
        b.extend(sample_wire(k, t, k as i16));
        if k % 100 == 99 {
            b.extend(info_wire(k / 100 + 1, t, b"pitatto-sim"));
        }
        if k % 250 == 7 {
            b.extend(event_wire(k / 250 + 1, t, 1, i32::from(k)));
        }
    }
    b
}

#[test]
fn one_megabyte_of_random_bytes() {
    let mut rng = Rng::new(1);
    let mut bytes = vec![0u8; 1 << 20];
    rng.fill(&mut bytes);
    let mut d = Decoder::new();
    let frames = frames_of(&mut d, &bytes, &mut Rng::new(2));
    let s = *d.stats();
    check_counts(&s, bytes.len(), "1 MB random");
    // ~4096 zeros, so ~4096 segments: nearly all rejected, by more than one reason
    assert!(s.resyncs > 3000, "{s:?}");
    assert!(s.rejects.cobs > 0 && s.rejects.oversize > 0, "{s:?}");
    assert!(frames.len() as u64 == s.frames && s.frames < 5, "a random frame needs a 1-in-65536 CRC: {s:?}");
}

#[test]
fn random_bytes_in_any_chunking_give_the_same_result() {
    let mut rng = Rng::new(3);
    for round in 0..200 {
        let len = rng.below(3000);
        let mut bytes = vec![0u8; len];
        rng.fill(&mut bytes);
        // bias towards zeros and small codes so short segments and COBS walks are common
        if round % 2 == 0 {
            for b in bytes.iter_mut() {
                if *b < 0x80 {
                    *b &= 0x07;
                }
            }
        }
        let mut whole = Decoder::new();
        let mut want = Vec::new();
        whole.push(&bytes, |f| want.push(*f));
        let mut chunked = Decoder::new();
        let got = frames_of(&mut chunked, &bytes, &mut Rng::new(round + 10));
        assert_eq!(got, want, "round {round}");
        assert_eq!(chunked.stats(), whole.stats(), "round {round}");
        check_counts(whole.stats(), len, &format!("round {round}"));
    }
}

#[test]
fn corrupted_recordings_lose_only_what_was_touched() {
    let clean = recording(1000);
    let mut d = Decoder::new();
    let frames = frames_of(&mut d, &clean, &mut Rng::new(4));
    let total = d.stats().frames;
    assert_eq!((d.stats().resyncs, d.stats().lost, d.stats().restarts), (0, 0, 0), "the clean recording");
    assert_eq!(frames.iter().filter(|f| matches!(f.body, Body::Sample(_))).count(), 1000);

    let mut rng = Rng::new(5);
    for round in 0..300 {
        let mut bytes = clean.clone();
        let hits = 1 + rng.below(8);
        for _ in 0..hits {
            let at = rng.below(bytes.len());
            match rng.below(4) {
                0 => bytes[at] ^= 1 << rng.below(8),   // flip a bit
                1 => bytes[at] = rng.next_u64() as u8, // replace a byte
                2 => {
                    bytes.remove(at); // drop a byte
                }
                _ => bytes.insert(at, rng.next_u64() as u8), // invent a byte
            }
        }
        let mut d = Decoder::new();
        let frames = frames_of(&mut d, &bytes, &mut Rng::new(round));
        let s = *d.stats();
        let what = format!("round {round}, {hits} hits");
        check_counts(&s, bytes.len(), &what);
        // I4: each hit costs at most the frame it touched plus the one after a lost delimiter,
        // so at most 2 frames per hit
        assert!(s.frames + 2 * hits as u64 >= total, "{what}: {} of {total} frames: {s:?}", s.frames);
        // every delivered sample is one the recording holds (a CRC collision is 1 in 65536)
        for f in &frames {
            if let Body::Sample(x) = f.body {
                assert_eq!(f.time_us, u32::from(f.seq) * 10_000, "{what}: sample {f:?}");
                assert_eq!(x.gyro_counts[2], f.seq as i16, "{what}");
            }
        }
    }
}
