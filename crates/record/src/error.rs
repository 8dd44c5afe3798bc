//! The one error type of the crate.

use std::net::SocketAddr;
use std::path::PathBuf;

/// What can go wrong while recording or streaming.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The output file could not be created or its size read.
    #[error("recording file `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The MCAP writer failed (an I/O error while writing, most likely).
    #[error("writing MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message could not be encoded.
    #[error("encoding a `{schema}` message: {detail}")]
    Encode {
        /// The message's schema.
        schema: String,
        /// What the encoder said.
        detail: String,
    },
    /// A step was older than the one recorded before it (MCAP players want time order).
    #[error("step at {time_s} s recorded after one at {previous_s} s")]
    TimeWentBack {
        /// The step's time, s.
        time_s: f64,
        /// The previous recorded step's time, s.
        previous_s: f64,
    },
    /// The step's simulation does not match the model the recorder was created for.
    #[error("the step's simulation does not match the recorded model: {detail}")]
    ModelMismatch {
        /// What differs.
        detail: String,
    },
    /// The live server could not listen on its address (in use, or not this machine's).
    #[error("cannot serve Foxglove WebSocket on {addr}: {detail}")]
    Serve {
        /// The address asked for.
        addr: SocketAddr,
        /// Why.
        detail: String,
    },
    /// A live topic could not be set up.
    #[error("live topic `{topic}`: {detail}")]
    Channel {
        /// The topic.
        topic: String,
        /// What the Foxglove SDK said.
        detail: String,
    },
    /// Neither a file nor a live server to write to.
    #[error("a recorder needs an output: a file, a live server or both")]
    NoOutput,
}
