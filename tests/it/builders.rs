//! Byte-level builders of hostile inputs, shared by the integration tests
//! and the fuzz targets (`fuzz/fuzz_targets/gltf_structured.rs` includes
//! this file by path): plain std, no test-only crates.
#![allow(dead_code)]

/// An EXT_meshopt_compression attribute stream (mode 0, stride 4) of
/// `count` zero elements: the header, per 256-element block four byte
/// streams of four zero header bytes (every group all-zero deltas), and
/// the 32-byte tail (Appendix A).
pub fn zero_attribute_stream(count: usize) -> Vec<u8> {
    let mut s = vec![0xa0];
    let blocks = count.div_ceil(256);
    s.extend(std::iter::repeat_n(0u8, blocks * 4 * 4));
    s.extend([0u8; 32]);
    s
}

/// Deflate bits, least significant first as RFC 1951 packs them.
#[derive(Default)]
struct Bits {
    out: Vec<u8>,
    acc: u32,
    n: u32,
}

impl Bits {
    /// `count` bits of `value`, least significant first (header fields).
    fn put(&mut self, value: u32, count: u32) {
        for i in 0..count {
            self.acc |= ((value >> i) & 1) << self.n;
            self.n += 1;
            if self.n == 8 {
                self.out.push(self.acc as u8);
                (self.acc, self.n) = (0, 0);
            }
        }
    }

    /// A Huffman code of `len` bits, most significant first.
    fn code(&mut self, code: u32, len: u32) {
        for i in (0..len).rev() {
            self.put((code >> i) & 1, 1);
        }
    }

    fn finish(mut self) -> Vec<u8> {
        if self.n > 0 {
            self.out.push(self.acc as u8);
        }
        self.out
    }
}

/// A zlib stream of `1 + 258·k` zero bytes: one fixed-Huffman block of a
/// literal 0 (code 00110000) then k copies of length 258 (symbol 285, code
/// 11000101) at distance 1 (code 00000), RFC 1951 §3.2.6; 13 bits per 258
/// bytes. The Adler-32 of n zeros is (n mod 65521) << 16 | 1.
pub fn zlib_zeros(k: usize) -> Vec<u8> {
    let mut bits = Bits::default();
    bits.put(1, 1); // BFINAL
    bits.put(1, 2); // BTYPE 01: fixed codes
    bits.code(0b0011_0000, 8);
    for _ in 0..k {
        bits.code(0b1100_0101, 8);
        bits.code(0, 5);
    }
    bits.code(0, 7); // End of block (256).
    let n = 1 + 258 * k as u64;
    let mut out = vec![0x78, 0x01];
    out.extend(bits.finish());
    out.extend((((n % 65521) << 16 | 1) as u32).to_be_bytes());
    out
}

/// The CRC-32 of a PNG chunk (PNG §5.5).
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A 1×1 RGBA PNG with an `iCCP` profile of `1 + 258·k` zero bytes.
pub fn png_with_profile(k: usize) -> Vec<u8> {
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(1u32.to_be_bytes());
    ihdr.extend(1u32.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    let mut iccp = b"iCCPicc\0\0".to_vec();
    iccp.extend(zlib_zeros(k));
    // One scanline (filter 0, one RGBA texel) in a stored deflate block.
    let line = [0u8, 200, 100, 50, 255];
    let mut idat = b"IDAT\x78\x01\x01\x05\x00\xfa\xff".to_vec();
    idat.extend(line);
    let (mut a, mut b) = (1u32, 0u32);
    for &c in &line {
        a = (a + c as u32) % 65521;
        b = (b + a) % 65521;
    }
    idat.extend((b << 16 | a).to_be_bytes());
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    for chunk in [ihdr, iccp, idat, b"IEND".to_vec()] {
        out.extend((chunk.len() as u32 - 4).to_be_bytes());
        out.extend(&chunk);
        out.extend(crc32(&chunk).to_be_bytes());
    }
    out
}
