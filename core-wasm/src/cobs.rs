//! Consistent Overhead Byte Stuffing (Cheshire & Baker): the framing of protocol v1.
//!
//! Encoded data never contains `0x00`, so `0x00` can delimit frames. Both functions write
//! into a caller-provided buffer and never allocate.

/// Why [`encode`] or [`decode`] refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CobsError {
    /// A code byte points past the end of the input (a truncated or corrupted block).
    PastEnd,
    /// The input to [`decode`] contains a `0x00`, which valid COBS never does.
    ZeroByte,
    /// The output buffer is too small for the result.
    OutputFull,
}

/// Worst-case encoded length of `raw_len` bytes: one code byte per started block of 254,
/// plus one. The `0x00` delimiter is not included.
pub const fn encoded_len_max(raw_len: usize) -> usize {
    raw_len + raw_len / 254 + 1
}

/// Encodes `raw` into `out`; returns the encoded length (without a delimiter).
///
/// A full block of 254 non-zero bytes is followed by a new block, so 254 non-zero bytes
/// encode as `ff …254 bytes… 01`. Fails with [`CobsError::OutputFull`] when `out` is shorter
/// than needed; [`encoded_len_max`] always suffices.
pub fn encode(out: &mut [u8], raw: &[u8]) -> Result<usize, CobsError> {
    let mut code_at = 0; // where the current block's code byte goes
    let mut len = 1; // bytes written, counting the pending code byte
    let mut code: u8 = 1;
    if out.is_empty() {
        return Err(CobsError::OutputFull);
    }
    for &b in raw {
        if b != 0 {
            *out.get_mut(len).ok_or(CobsError::OutputFull)? = b;
            len += 1;
            code += 1;
        }
        if b == 0 || code == 0xFF {
            out[code_at] = code;
            code_at = len;
            *out.get_mut(len).ok_or(CobsError::OutputFull)? = 0; // placeholder for the next code
            len += 1;
            code = 1;
        }
    }
    out[code_at] = code;
    Ok(len)
}

/// Decodes one COBS segment `enc` (no delimiter) into `out`; returns the decoded length.
///
/// Untrusted input: every code byte is checked against the end of `enc` and every write
/// against the end of `out`, so any input returns a result and none panics.
pub fn decode(out: &mut [u8], enc: &[u8]) -> Result<usize, CobsError> {
    let mut i = 0;
    let mut len = 0;
    while i < enc.len() {
        let code = enc[i];
        if code == 0 {
            return Err(CobsError::ZeroByte);
        }
        i += 1;
        let data = usize::from(code) - 1;
        let block = enc.get(i..i + data).ok_or(CobsError::PastEnd)?;
        if block.contains(&0) {
            return Err(CobsError::ZeroByte);
        }
        out.get_mut(len..len + data).ok_or(CobsError::OutputFull)?.copy_from_slice(block);
        len += data;
        i += data;
        // a block shorter than 254 bytes ends in a zero, except the last one
        if code != 0xFF && i < enc.len() {
            *out.get_mut(len).ok_or(CobsError::OutputFull)? = 0;
            len += 1;
        }
    }
    Ok(len)
}
