//! The crate's one error type.

/// What can be wrong with a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LinkError {
    /// The frame is longer than [`crate::MAX_FRAME`] bytes before its delimiter.
    #[error("frame longer than {max} bytes")]
    TooLong {
        /// The limit.
        max: usize,
    },
    /// The bytes are not valid COBS.
    #[error("frame is not valid COBS")]
    Cobs,
    /// Shorter than a header and a CRC.
    #[error("frame of {len} bytes is shorter than its header and CRC")]
    Truncated {
        /// Its length after COBS decoding.
        len: usize,
    },
    /// The CRC does not match the contents.
    #[error("CRC mismatch: frame says {stated:#010x}, contents give {computed:#010x}")]
    Crc {
        /// The CRC the frame carries.
        stated: u32,
        /// The CRC of what arrived.
        computed: u32,
    },
    /// The header's length is not the message's.
    #[error("frame header says {stated} message bytes, {actual} arrived")]
    Length {
        /// The header's length.
        stated: usize,
        /// The bytes between header and CRC.
        actual: usize,
    },
    /// The message does not decode as the expected type, or has bytes left over.
    #[error("message does not decode")]
    Message,
    /// The message does not fit in [`crate::MAX_FRAME`] bytes.
    #[error("message does not fit in a frame")]
    Encode,
}
