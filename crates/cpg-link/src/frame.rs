//! One message on the wire:
//!
//! ```text
//! COBS( seq: u32 LE | len: u16 LE | message: len bytes of postcard | CRC-32 LE of all before ) 0x00
//! ```
//!
//! COBS leaves no zero byte inside a frame, so a receiver that lost bytes finds the next frame
//! at the next zero; the length and the CRC (CRC-32/ISO-HDLC, as Ethernet and zlib) reject
//! what COBS alone would let through.

use serde::{Deserialize, Serialize};

use crate::LinkError;

/// The longest frame on the wire, delimiter excluded, bytes.
pub const MAX_FRAME: usize = 512;
/// The longest frame's contents before COBS (which adds a byte per 254).
const MAX_RAW: usize = MAX_FRAME - MAX_FRAME / 254 - 1;
const HEADER: usize = 6;
const CRC_LEN: usize = 4;
const CRC32: crc::Crc<u32, crc::NoTable> =
    crc::Crc::<u32, crc::NoTable>::new(&crc::CRC_32_ISO_HDLC);

/// Writes `message` with sequence number `seq` as one frame into `out`, delimiter included;
/// returns the frame's length.
pub fn encode<T: Serialize>(seq: u32, message: &T, out: &mut [u8]) -> Result<usize, LinkError> {
    let mut raw = [0u8; MAX_RAW];
    let body_room = MAX_RAW - HEADER - CRC_LEN;
    let len = postcard::to_slice(message, &mut raw[HEADER..HEADER + body_room])
        .map_err(|_| LinkError::Encode)?
        .len();
    raw[..4].copy_from_slice(&seq.to_le_bytes());
    raw[4..HEADER].copy_from_slice(&(len as u16).to_le_bytes());
    let end = HEADER + len;
    let crc = CRC32.checksum(&raw[..end]);
    raw[end..end + CRC_LEN].copy_from_slice(&crc.to_le_bytes());
    let raw = &raw[..end + CRC_LEN];
    if out.len() < cobs::max_encoding_length(raw.len()) + 1 {
        return Err(LinkError::Encode);
    }
    let n = cobs::encode(raw, out);
    out[n] = 0;
    Ok(n + 1)
}

/// Reads one frame (its bytes before the delimiter, decoded in place): its sequence number
/// and its message.
pub fn decode<'a, T: Deserialize<'a>>(frame: &'a mut [u8]) -> Result<(u32, T), LinkError> {
    if frame.len() > MAX_FRAME {
        return Err(LinkError::TooLong { max: MAX_FRAME });
    }
    let n = cobs::decode_in_place(frame).map_err(|_| LinkError::Cobs)?;
    let raw = &frame[..n];
    if n < HEADER + CRC_LEN {
        return Err(LinkError::Truncated { len: n });
    }
    let (contents, crc) = raw.split_at(n - CRC_LEN);
    let stated = u32::from_le_bytes([crc[0], crc[1], crc[2], crc[3]]);
    let computed = CRC32.checksum(contents);
    if stated != computed {
        return Err(LinkError::Crc { stated, computed });
    }
    let seq = u32::from_le_bytes([contents[0], contents[1], contents[2], contents[3]]);
    let stated_len = usize::from(u16::from_le_bytes([contents[4], contents[5]]));
    let body = &contents[HEADER..];
    if stated_len != body.len() {
        return Err(LinkError::Length {
            stated: stated_len,
            actual: body.len(),
        });
    }
    let (message, rest) = postcard::take_from_bytes(body).map_err(|_| LinkError::Message)?;
    if !rest.is_empty() {
        return Err(LinkError::Message);
    }
    Ok((seq, message))
}

/// Collects bytes from a serial line into frames.
#[derive(Debug)]
pub struct Accumulator {
    buf: [u8; MAX_FRAME],
    len: usize,
    overflowed: bool,
}

impl Default for Accumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl Accumulator {
    /// Empty.
    pub const fn new() -> Self {
        Self {
            buf: [0; MAX_FRAME],
            len: 0,
            overflowed: false,
        }
    }

    /// Takes one byte; at a delimiter, gives the frame it ends (its bytes, for [`decode`]),
    /// or [`LinkError::TooLong`] if it overflowed. Empty frames (two zeros) are skipped.
    pub fn push(&mut self, byte: u8) -> Option<Result<&mut [u8], LinkError>> {
        if byte != 0 {
            if self.len < MAX_FRAME {
                self.buf[self.len] = byte;
                self.len += 1;
            } else {
                self.overflowed = true;
            }
            return None;
        }
        let len = core::mem::take(&mut self.len);
        if core::mem::take(&mut self.overflowed) {
            return Some(Err(LinkError::TooLong { max: MAX_FRAME }));
        }
        (len > 0).then(|| Ok(&mut self.buf[..len]))
    }
}
