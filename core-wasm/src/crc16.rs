//! CRC-16/CCITT-FALSE, the frame check of protocol v1.

/// Polynomial `x^16 + x^12 + x^5 + 1`, MSB first.
const POLY: u16 = 0x1021;
/// Initial register value; there is no final XOR and no reflection.
const INIT: u16 = 0xFFFF;

/// One entry per value of the register's top byte, built at compile time.
const TABLE: [u16; 256] = {
    let mut table = [0u16; 256];
    let mut i = 0;
    while i < 256 {
        let mut crc = (i as u16) << 8;
        let mut bit = 0;
        while bit < 8 {
            crc = if crc & 0x8000 != 0 { (crc << 1) ^ POLY } else { crc << 1 };
            bit += 1;
        }
        table[i] = crc;
        i += 1;
    }
    table
};

/// CRC-16/CCITT-FALSE of `data` (poly 0x1021, init 0xFFFF, no reflection, no final XOR).
///
/// The check value, the CRC of ASCII `123456789`, is `0x29B1`; the CRC of no bytes is `0xFFFF`.
pub fn crc16_ccitt(data: &[u8]) -> u16 {
    data.iter().fold(INIT, |crc, &b| (crc << 8) ^ TABLE[usize::from((crc >> 8) as u8 ^ b)])
}
