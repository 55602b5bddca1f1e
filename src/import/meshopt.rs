//! `EXT_meshopt_compression`'s decoders, in Rust: the attribute codec
//! (mode 0), the triangle codec (mode 1), the index sequence codec (mode 2)
//! and the octahedral, quaternion and exponential filters, as the
//! extension's Appendix A and B specify them (KhronosGroup/glTF,
//! `extensions/2.0/Vendor/EXT_meshopt_compression`). Every read is bounds
//! checked: a malformed stream is an error, never a panic (the browser
//! aborts on one) nor a read past the input.

/// What a compressed view holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Mode 0: vertex attributes (any bytes), delta-coded per byte.
    Attributes,
    /// Mode 1: triangle list indices.
    Triangles,
    /// Mode 2: an index sequence.
    Indices,
}

/// What is applied to decoded attributes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// As decoded.
    None,
    /// Filter 1: octahedral unit vectors, to 8- or 16-bit normalized xyz.
    Octahedral,
    /// Filter 2: quaternions, to 16-bit normalized xyzw.
    Quaternion,
    /// Filter 3: 2^e·m floats.
    Exponential,
}

/// A stream that can't be decoded, with what is wrong.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct DecodeError(pub String);

fn bad(why: impl Into<String>) -> DecodeError {
    DecodeError(why.into())
}

/// A cursor over the input that never reads past its end.
struct Input<'a> {
    data: &'a [u8],
    at: usize,
    /// Where reads must stop (the tail after it is read separately).
    end: usize,
}

impl Input<'_> {
    fn byte(&mut self) -> Result<u8, DecodeError> {
        let b = *self
            .data
            .get(self.at)
            .filter(|_| self.at < self.end)
            .ok_or_else(|| bad("the stream ends early"))?;
        self.at += 1;
        Ok(b)
    }

    fn take(&mut self, n: usize) -> Result<&[u8], DecodeError> {
        let stop = self.at.checked_add(n).filter(|&s| s <= self.end);
        let s = stop.ok_or_else(|| bad("the stream ends early"))?;
        let out = &self.data[self.at..s];
        self.at = s;
        Ok(out)
    }

    /// Unsigned LEB128 of at most 5 bytes (a 32-bit value).
    fn vbyte(&mut self) -> Result<u32, DecodeError> {
        let mut result = 0u32;
        for i in 0..5 {
            let group = self.byte()?;
            result |= u32::from(group & 127) << (7 * i);
            if group < 128 {
                return Ok(result);
            }
        }
        Ok(result)
    }
}

/// Zigzag of a byte: 0, −1, 1, −2 … (as a wrapping u8).
fn unzigzag8(v: u8) -> u8 {
    (v >> 1) ^ (v & 1).wrapping_neg()
}

/// Zigzag of a 32-bit value, as a wrapping u32 delta.
fn unzigzag32(v: u32) -> u32 {
    (v >> 1) ^ (v & 1).wrapping_neg()
}

/// Decodes `count` elements of `stride` bytes into `out` (`count × stride`
/// bytes), then applies `filter`.
pub fn decode(
    mode: Mode,
    filter: Filter,
    count: usize,
    stride: usize,
    src: &[u8],
    out: &mut [u8],
) -> Result<(), DecodeError> {
    let size = count
        .checked_mul(stride)
        .filter(|&s| s == out.len())
        .ok_or_else(|| {
            bad(format!(
                "{count} elements of {stride} bytes do not fill {} bytes",
                out.len()
            ))
        })?;
    match mode {
        Mode::Attributes => {
            if stride == 0 || stride > 256 || !stride.is_multiple_of(4) {
                return Err(bad(format!(
                    "attribute stride {stride} is not a multiple of 4 up to 256"
                )));
            }
            decode_vertices(out, count, stride, src)?;
        }
        Mode::Triangles | Mode::Indices => {
            if stride != 2 && stride != 4 {
                return Err(bad(format!("index stride {stride} is not 2 or 4")));
            }
            if filter != Filter::None {
                return Err(bad("index data takes no filter"));
            }
            let indices = match mode {
                Mode::Triangles => decode_triangles(count, src)?,
                _ => decode_index_sequence(count, src)?,
            };
            write_indices(out, &indices, stride);
        }
    }
    debug_assert_eq!(size, out.len());
    apply_filter(filter, out, stride)
}

fn write_indices(out: &mut [u8], indices: &[u32], stride: usize) {
    for (chunk, &i) in out.chunks_exact_mut(stride).zip(indices) {
        if stride == 2 {
            chunk.copy_from_slice(&(i as u16).to_le_bytes());
        } else {
            chunk.copy_from_slice(&i.to_le_bytes());
        }
    }
}

/// Elements per attribute block: as many as fit in 8 KiB, a multiple of
/// 16, at most 256.
fn block_elements(stride: usize) -> usize {
    ((8192 / stride) & !15).min(256)
}

/// Mode 0: header 0xa0, attribute blocks, then the tail (the first
/// baseline element, padded to 32 bytes).
fn decode_vertices(
    out: &mut [u8],
    count: usize,
    stride: usize,
    src: &[u8],
) -> Result<(), DecodeError> {
    let tail = stride.max(32);
    if src.len() < 1 + tail {
        return Err(bad(format!(
            "{} bytes cannot hold an attribute stream's header and tail",
            src.len()
        )));
    }
    if src[0] != 0xa0 {
        return Err(bad(format!(
            "attribute header 0x{:02x}, expected 0xa0 (version 0)",
            src[0]
        )));
    }
    let mut last = src[src.len() - stride..].to_vec();
    let mut input = Input {
        data: src,
        at: 1,
        end: src.len() - tail,
    };
    let per_block = block_elements(stride);
    let mut done = 0;
    while done < count {
        let n = per_block.min(count - done);
        decode_block(
            &mut input,
            &mut out[done * stride..(done + n) * stride],
            n,
            stride,
            &mut last,
        )?;
        done += n;
    }
    if input.at != input.end {
        return Err(bad(format!(
            "{} bytes left between the attribute blocks and the tail",
            input.end - input.at
        )));
    }
    Ok(())
}

/// One attribute block of `n` elements: a byte stream per byte position,
/// each of ⌈n/16⌉ groups, deltas from the previous element.
fn decode_block(
    input: &mut Input,
    out: &mut [u8],
    n: usize,
    stride: usize,
    last: &mut [u8],
) -> Result<(), DecodeError> {
    let groups = n.div_ceil(16);
    let mut deltas = vec![0u8; groups * 16];
    for k in 0..stride {
        decode_bytes(input, &mut deltas, groups)?;
        let mut p = last[k];
        for i in 0..n {
            p = p.wrapping_add(unzigzag8(deltas[i]));
            out[i * stride + k] = p;
        }
        last[k] = p;
    }
    Ok(())
}

/// One byte position's groups: 2 header bits per group, then each group's deltas.
fn decode_bytes(input: &mut Input, deltas: &mut [u8], groups: usize) -> Result<(), DecodeError> {
    let header = input.take(groups.div_ceil(4))?.to_vec();
    for g in 0..groups {
        let bits = (header[g / 4] >> ((g % 4) * 2)) & 3;
        decode_group(input, &mut deltas[g * 16..g * 16 + 16], bits)?;
    }
    Ok(())
}

/// 16 deltas: all zero (0), 2-bit (1) or 4-bit (2) with sentinel escapes
/// to whole bytes after the packed ones, or 16 bytes as they are (3).
fn decode_group(input: &mut Input, out: &mut [u8], bits: u8) -> Result<(), DecodeError> {
    match bits {
        0 => out.fill(0),
        3 => out.copy_from_slice(input.take(16)?),
        _ => {
            let width = if bits == 1 { 2 } else { 4 };
            let packed = input.take(16 * width / 8)?.to_vec();
            let sentinel = (1u8 << width) - 1;
            for (i, o) in out.iter_mut().enumerate() {
                let bit = i * width;
                let v = (packed[bit / 8] >> (8 - width - bit % 8)) & sentinel;
                *o = if v == sentinel { input.byte()? } else { v };
            }
        }
    }
    Ok(())
}

/// The edge and vertex FIFOs of the triangle codec (16 entries each).
struct Fifos {
    edges: [(u32, u32); 16],
    edge_at: usize,
    vertices: [u32; 16],
    vertex_at: usize,
}

impl Fifos {
    /// The edge `back` entries before the most recent (0: the most recent).
    fn edge(&self, back: usize) -> (u32, u32) {
        self.edges[(self.edge_at + 15 - back) & 15]
    }

    /// The vertex `back` entries before the most recent.
    fn vertex(&self, back: usize) -> u32 {
        self.vertices[(self.vertex_at + 15 - back) & 15]
    }

    fn push_edge(&mut self, a: u32, b: u32) {
        self.edges[self.edge_at] = (a, b);
        self.edge_at = (self.edge_at + 1) & 15;
    }

    fn push_vertex(&mut self, v: u32) {
        self.vertices[self.vertex_at] = v;
        self.vertex_at = (self.vertex_at + 1) & 15;
    }
}

/// The triangle codec's running state.
struct Triangles<'a> {
    fifo: Fifos,
    next: u32,
    last: u32,
    data: Input<'a>,
}

impl Triangles<'_> {
    /// A free index: a zigzag delta from `last`, which it updates.
    fn free(&mut self) -> Result<u32, DecodeError> {
        let v = self.data.vbyte()?;
        self.last = self.last.wrapping_add(unzigzag32(v));
        Ok(self.last)
    }

    fn take_next(&mut self) -> u32 {
        let v = self.next;
        self.next = self.next.wrapping_add(1);
        v
    }

    /// Codes 0xXY with X < 15: a recent edge and a third vertex.
    fn edge_code(&mut self, code: u8) -> Result<[u32; 3], DecodeError> {
        let (a, b) = self.fifo.edge(usize::from(code >> 4));
        let y = code & 15;
        let c = match y {
            0 => self.take_next(),
            1..=12 => self.fifo.vertex(usize::from(y)),
            13 | 14 => {
                self.last = if y == 13 {
                    self.last.wrapping_sub(1)
                } else {
                    self.last.wrapping_add(1)
                };
                self.last
            }
            _ => self.free()?,
        };
        if !(1..=12).contains(&y) {
            self.fifo.push_vertex(c);
        }
        self.fifo.push_edge(c, b);
        self.fifo.push_edge(a, c);
        Ok([a, b, c])
    }

    /// One of the second and third vertices of a 0xfY code: new (0), from
    /// the FIFO (1..14), or free (15, explicit codes only); and whether it is pushed.
    fn corner(&mut self, z: u8) -> Result<(u32, bool), DecodeError> {
        Ok(match z {
            0 => (self.take_next(), true),
            15 => (self.free()?, true),
            _ => (self.fifo.vertex(usize::from(z - 1)), false),
        })
    }

    /// Codes 0xf0..0xff: three vertices, by the table (0xf0..0xfd) or
    /// explicitly (0xfe: a new first vertex; 0xff: a free one).
    fn face_code(&mut self, code: u8, table: &[u8]) -> Result<[u32; 3], DecodeError> {
        let aux = if code < 0xfe {
            table[usize::from(code & 15)]
        } else {
            let aux = self.data.byte()?;
            if aux == 0 {
                self.next = 0;
            }
            aux
        };
        let (z, w) = (aux >> 4, aux & 15);
        if code < 0xfe && (z == 15 || w == 15) {
            return Err(bad("the triangle codec's table holds a nibble of 15"));
        }
        let a = if code == 0xff {
            self.free()?
        } else {
            self.take_next()
        };
        let (b, push_b) = self.corner(z)?;
        let (c, push_c) = self.corner(w)?;
        self.fifo.push_vertex(a);
        if push_b {
            self.fifo.push_vertex(b);
        }
        if push_c {
            self.fifo.push_vertex(c);
        }
        self.fifo.push_edge(b, a);
        self.fifo.push_edge(c, b);
        self.fifo.push_edge(a, c);
        Ok([a, b, c])
    }
}

/// Mode 1: header 0xe1, a code byte per triangle, their extra data, and a
/// 16-byte table at the end.
fn decode_triangles(count: usize, src: &[u8]) -> Result<Vec<u32>, DecodeError> {
    if !count.is_multiple_of(3) {
        return Err(bad(format!("{count} indices are not whole triangles")));
    }
    let triangles = count / 3;
    if src.len() < 1 + triangles + 16 {
        return Err(bad(format!(
            "{} bytes cannot hold {triangles} triangle codes and the table",
            src.len()
        )));
    }
    if src[0] != 0xe1 {
        return Err(bad(format!(
            "triangle header 0x{:02x}, expected 0xe1 (version 1)",
            src[0]
        )));
    }
    let table = &src[src.len() - 16..];
    let codes = &src[1..1 + triangles];
    let mut t = Triangles {
        fifo: Fifos {
            edges: [(0, 0); 16],
            edge_at: 0,
            vertices: [0; 16],
            vertex_at: 0,
        },
        next: 0,
        last: 0,
        data: Input {
            data: src,
            at: 1 + triangles,
            end: src.len() - 16,
        },
    };
    let mut out = Vec::with_capacity(count);
    for &code in codes {
        let tri = if code < 0xf0 {
            t.edge_code(code)?
        } else {
            t.face_code(code, table)?
        };
        out.extend_from_slice(&tri);
    }
    if t.data.at != t.data.end {
        return Err(bad(format!(
            "{} bytes of triangle data left over",
            t.data.end - t.data.at
        )));
    }
    Ok(out)
}

/// Mode 2: header 0xd1, a varint per index (bit 0: which of two baselines,
/// then a zigzag delta from it), and a 4-byte tail.
fn decode_index_sequence(count: usize, src: &[u8]) -> Result<Vec<u32>, DecodeError> {
    if src.len() < 1 + count + 4 {
        return Err(bad(format!(
            "{} bytes cannot hold {count} indices and the tail",
            src.len()
        )));
    }
    if src[0] != 0xd1 {
        return Err(bad(format!(
            "index header 0x{:02x}, expected 0xd1 (version 1)",
            src[0]
        )));
    }
    let mut input = Input {
        data: src,
        at: 1,
        end: src.len() - 4,
    };
    let mut last = [0u32; 2];
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let v = input.vbyte()?;
        let base = (v & 1) as usize;
        last[base] = last[base].wrapping_add(unzigzag32(v >> 1));
        out.push(last[base]);
    }
    if input.at != input.end {
        return Err(bad(format!(
            "{} bytes of index data left over",
            input.end - input.at
        )));
    }
    Ok(out)
}

fn apply_filter(filter: Filter, data: &mut [u8], stride: usize) -> Result<(), DecodeError> {
    match filter {
        Filter::None => Ok(()),
        Filter::Octahedral => match stride {
            4 => {
                data.chunks_exact_mut(4).for_each(octahedral8);
                Ok(())
            }
            8 => {
                data.chunks_exact_mut(8).for_each(octahedral16);
                Ok(())
            }
            _ => Err(bad(format!(
                "the octahedral filter takes a stride of 4 or 8, not {stride}"
            ))),
        },
        Filter::Quaternion if stride == 8 => {
            data.chunks_exact_mut(8).for_each(quaternion);
            Ok(())
        }
        Filter::Quaternion => Err(bad(format!(
            "the quaternion filter takes a stride of 8, not {stride}"
        ))),
        Filter::Exponential if stride.is_multiple_of(4) => {
            data.chunks_exact_mut(4).for_each(exponential);
            Ok(())
        }
        Filter::Exponential => Err(bad(format!(
            "the exponential filter takes a stride of 4s, not {stride}"
        ))),
    }
}

/// The octahedral decode of (x, y, one) to a unit vector scaled to `max`.
/// A `one` of 0 (invalid per the spec, "unspecified") gives the zero vector.
fn octahedral(x: f32, y: f32, one: f32, max: f32) -> [f32; 3] {
    if one == 0.0 {
        return [0.0; 3];
    }
    let (mut x, mut y) = (x / one, y / one);
    let z = 1.0 - x.abs() - y.abs();
    let t = z.min(0.0);
    x -= t.copysign(x);
    y -= t.copysign(y);
    let len = (x * x + y * y + z * z).sqrt();
    let s = if len > 0.0 { max / len } else { 0.0 };
    [(x * s).round(), (y * s).round(), (z * s).round()]
}

fn octahedral8(e: &mut [u8]) {
    let v = |i: usize| f32::from(e[i] as i8);
    let [x, y, z] = octahedral(v(0), v(1), v(2), 127.0);
    e[0] = (x as i8) as u8;
    e[1] = (y as i8) as u8;
    e[2] = (z as i8) as u8;
}

fn octahedral16(e: &mut [u8]) {
    let v = |i: usize| f32::from(i16::from_le_bytes([e[2 * i], e[2 * i + 1]]));
    let [x, y, z] = octahedral(v(0), v(1), v(2), 32767.0);
    for (i, c) in [x, y, z].into_iter().enumerate() {
        e[2 * i..2 * i + 2].copy_from_slice(&(c as i16).to_le_bytes());
    }
}

fn quaternion(e: &mut [u8]) {
    let v = |i: usize| i16::from_le_bytes([e[2 * i], e[2 * i + 1]]);
    let one = f32::from(v(3) | 3);
    let range = std::f32::consts::FRAC_1_SQRT_2;
    let [x, y, z] = [0, 1, 2].map(|i| f32::from(v(i)) / one * range);
    let w = (1.0 - x * x - y * y - z * z).max(0.0).sqrt();
    let max = (v(3) & 3) as usize;
    let mut out = [0i16; 4];
    out[(max + 1) % 4] = (x * 32767.0).round() as i16;
    out[(max + 2) % 4] = (y * 32767.0).round() as i16;
    out[(max + 3) % 4] = (z * 32767.0).round() as i16;
    out[max] = (w * 32767.0).round() as i16;
    for (i, c) in out.into_iter().enumerate() {
        e[2 * i..2 * i + 2].copy_from_slice(&c.to_le_bytes());
    }
}

/// 2^e·m: the top 8 bits the exponent, the low 24 the mantissa, both signed.
/// An exponent outside the spec's [−100, 100] is clamped to it.
fn exponential(e: &mut [u8]) {
    let v = i32::from_le_bytes([e[0], e[1], e[2], e[3]]);
    let exp = (v >> 24).clamp(-100, 100);
    let m = (v << 8) >> 8;
    let f = 2f32.powi(exp) * m as f32;
    e.copy_from_slice(&f.to_le_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spec_s_4_bit_group_decodes_to_its_deltas() {
        // Appendix A's example: 8 bytes of 4-bit deltas, then the two
        // escaped bytes for elements 3 and 4.
        let bytes = [0x17, 0x5f, 0xf0, 0xbc, 0x77, 0xa9, 0x21, 0x00, 0x34, 0xb5];
        let mut input = Input {
            data: &bytes,
            at: 0,
            end: bytes.len(),
        };
        let mut out = [0u8; 16];
        decode_group(&mut input, &mut out, 2).unwrap();
        let deltas: Vec<i8> = out.iter().map(|&v| unzigzag8(v) as i8).collect();
        assert_eq!(
            deltas,
            [-1, -4, -3, 26, -91, 0, -6, 6, -4, -4, 5, -5, 1, -1, 0, 0]
        );
        assert_eq!(input.at, bytes.len());
    }

    #[test]
    fn varints_decode_as_the_spec_s_examples() {
        // The spec's third example says 0x1fd005, which reads the bytes most
        // significant first; that contradicts its second example and
        // LEB128, which it names (and meshoptimizer decodes): 0x1507f.
        for (bytes, want) in [
            (&[0x7f][..], 0x7f),
            (&[0x81, 0x04][..], 0x201),
            (&[0xff, 0xa0, 0x05][..], 0x1507f),
        ] {
            let mut input = Input {
                data: bytes,
                at: 0,
                end: bytes.len(),
            };
            assert_eq!(input.vbyte().unwrap(), want);
        }
    }

    #[test]
    fn an_index_sequence_decodes_on_two_baselines() {
        // Deltas +5 and +2 on baseline 0, +100 on baseline 1, −1 on baseline 0.
        let enc = |delta: i32, base: u32| ((((delta << 1) ^ (delta >> 31)) as u32) << 1) | base;
        let mut src = vec![0xd1];
        for (d, b) in [(5, 0), (2, 0), (100, 1), (-1, 0)] {
            let mut v = enc(d, b);
            loop {
                let byte = (v & 127) as u8;
                v >>= 7;
                if v == 0 {
                    src.push(byte);
                    break;
                }
                src.push(byte | 128);
            }
        }
        src.extend_from_slice(&[0; 4]);
        assert_eq!(decode_index_sequence(4, &src).unwrap(), [5, 7, 100, 6]);
    }

    #[test]
    fn filters_decode_known_values() {
        // Octahedral (0, 0, one): +z.
        let mut e = [0u8, 0, 127, 9];
        octahedral8(&mut e);
        assert_eq!(e, [0, 0, 127, 9]);
        // Exponential: 2^-2 · 3 = 0.75.
        let mut e = (((-2i32) << 24) | 3).to_le_bytes();
        exponential(&mut e);
        assert_eq!(f32::from_le_bytes(e), 0.75);
        // Quaternion with every stored component 0: the largest (w, index 3) is 1.
        let mut q = [0u8; 8];
        q[6..8].copy_from_slice(&(0x7ffc_u16 as i16 | 3).to_le_bytes());
        quaternion(&mut q);
        let w = i16::from_le_bytes([q[6], q[7]]);
        assert_eq!(w, 32767);
    }

    #[test]
    fn the_quaternion_filter_puts_each_component_where_the_spec_says() {
        // Stored (2048, −1024, 512, 4093): 4093 | 3 = 4095 is the scale and
        // 4093 & 3 = 1 the index of the largest component (y), so the three
        // stored values are z, w, x in that order (the spec's "(i + 1) % 4"
        // onward, as meshoptimizer's decodeFilterQuat writes them). By hand:
        // each is v / 4095 · √½, e.g. 2048 / 4095 · 0.7071068 = 0.353640,
        // · 32767 = 11587.7 → 11588; −1024 → −5794; 512 → 2897; and the
        // largest is √(1 − x² − y² − z²) = 0.914252 · 32767 = 29957.3 →
        // 29957. None lies near a .5, so f32 rounding cannot move one.
        let filtered = |stored: [i16; 4]| -> Vec<i16> {
            let mut q = [0u8; 8];
            for (i, v) in stored.into_iter().enumerate() {
                q[2 * i..2 * i + 2].copy_from_slice(&v.to_le_bytes());
            }
            quaternion(&mut q);
            q.chunks_exact(2)
                .map(|c| i16::from_le_bytes([c[0], c[1]]))
                .collect()
        };
        assert_eq!(
            filtered([2048, -1024, 512, 4093]),
            [2897, 29957, 11588, -5794]
        );
        // Largest component last (index 3): the stored three are x, y, z.
        assert_eq!(
            filtered([2048, -1024, 512, 4095]),
            [11588, -5794, 2897, 29957]
        );
    }

    #[test]
    fn malformed_streams_are_errors_not_panics() {
        let mut out = vec![0u8; 64 * 4];
        for src in [
            &[][..],
            &[0xa0][..],
            &[0xa1; 40][..],
            &[0xa0, 0xff, 0xff, 0xff][..],
        ] {
            assert!(decode(Mode::Attributes, Filter::None, 64, 4, src, &mut out).is_err());
        }
        let mut idx = vec![0u8; 6 * 2];
        assert!(decode(Mode::Triangles, Filter::None, 6, 2, &[0xe1; 10], &mut idx).is_err());
        assert!(
            decode(
                Mode::Indices,
                Filter::None,
                6,
                2,
                &[0xd1, 0xff, 0xff],
                &mut idx
            )
            .is_err()
        );
        // Every truncation and byte of a small valid-looking stream: no panic.
        let mut src = vec![0xa0];
        src.extend(std::iter::repeat_n(0x55, 60));
        for cut in 0..src.len() {
            for flip in [0x00, 0xff, 0x0f] {
                let mut s = src[..cut].to_vec();
                if let Some(b) = s.get_mut(cut / 2) {
                    *b ^= flip;
                }
                let _ = decode(
                    Mode::Attributes,
                    Filter::Octahedral,
                    16,
                    4,
                    &s,
                    &mut out[..64],
                );
                let _ = decode(Mode::Triangles, Filter::None, 9, 4, &s, &mut [0u8; 36]);
            }
        }
    }
}
