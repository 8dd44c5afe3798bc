//! The live output: a Foxglove WebSocket server with the recording's topics as channels.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{
    Context, PartialMetadata, RawChannel, Schema, WebSocketServer, WebSocketServerHandle,
};

use crate::RecordError;
use crate::topics::Topic;

/// A Foxglove WebSocket server (subprotocol `foxglove.sdk.v1`, the protocol's current name)
/// that streams walks as they are simulated, on the topics and with the schemas of a recording.
///
/// Clones share the server. Messages go only to the channels a client has subscribed to; with
/// no client, logging a message costs a check and nothing more. A slow client loses its oldest
/// messages rather than slowing the walk down.
#[derive(Clone)]
pub struct LiveServer {
    inner: Arc<Inner>,
}

struct Inner {
    context: Arc<Context>,
    handle: Mutex<Option<WebSocketServerHandle>>,
    addr: SocketAddr,
    /// In [`Topic::ALL`] order.
    channels: Vec<Arc<RawChannel>>,
    /// Set when a client subscribes to `/scene`: it was sent once, before that client came.
    scene_wanted: Arc<AtomicBool>,
}

impl std::fmt::Debug for LiveServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveServer")
            .field("addr", &self.inner.addr)
            .finish_non_exhaustive()
    }
}

/// Flags `/scene` for sending again when a client subscribes to it.
struct SceneListener(Arc<AtomicBool>);

impl ServerListener for SceneListener {
    fn on_subscribe(&self, _client: Client, channel: ChannelView) {
        if channel.topic() == Topic::Scene.name() {
            self.0.store(true, Ordering::Release);
        }
    }
}

fn raw_channel(
    context: &Arc<Context>,
    topic: &str,
    schema_name: &str,
    schema_encoding: &str,
    schema: Vec<u8>,
    message_encoding: &str,
) -> Result<Arc<RawChannel>, RecordError> {
    context
        .channel_builder(topic)
        .message_encoding(message_encoding)
        .schema(Schema::new(schema_name, schema_encoding, schema))
        .build_raw()
        .map_err(|e| RecordError::Channel {
            topic: topic.to_owned(),
            detail: e.to_string(),
        })
}

impl LiveServer {
    /// Starts serving on `addr` (port 0: any free port, see [`Self::local_addr`]), with one
    /// channel per topic of [`TOPICS`](crate::TOPICS).
    pub fn start(addr: SocketAddr) -> Result<LiveServer, RecordError> {
        let context = Context::new();
        let channels = Topic::ALL
            .into_iter()
            .map(|t| {
                let (encoding, schema) = t.schema();
                raw_channel(
                    &context,
                    t.name(),
                    t.schema_name(),
                    encoding,
                    schema,
                    t.message_encoding(),
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let scene_wanted = Arc::new(AtomicBool::new(false));
        let handle = WebSocketServer::new()
            .name("nao-cpg")
            .context(&context)
            .bind(addr.ip().to_string(), addr.port())
            .listener(Arc::new(SceneListener(scene_wanted.clone())))
            .start_blocking()
            .map_err(|e| RecordError::Serve {
                addr,
                detail: match e {
                    foxglove::FoxgloveError::Bind(io) => io.to_string(),
                    other => other.to_string(),
                },
            })?;
        let addr = SocketAddr::new(addr.ip(), handle.port());
        Ok(LiveServer {
            inner: Arc::new(Inner {
                context,
                handle: Mutex::new(Some(handle)),
                addr,
                channels,
                scene_wanted,
            }),
        })
    }

    /// The address served, with the port bound.
    pub fn local_addr(&self) -> SocketAddr {
        self.inner.addr
    }

    /// How many clients are connected now.
    pub fn client_count(&self) -> usize {
        self.lock_handle().as_ref().map_or(0, |h| h.client_count())
    }

    /// Whether some client subscribes to some topic of a walk.
    pub fn has_subscribers(&self) -> bool {
        self.inner.channels.iter().any(|c| c.has_sinks())
    }

    /// Adds a topic of JSON messages, described by the JSON schema `schema` named
    /// `schema_name`, for what is not a walk (e.g. a search's progress).
    pub fn json_channel(
        &self,
        topic: &str,
        schema_name: &str,
        schema: &str,
    ) -> Result<LiveChannel, RecordError> {
        let channel = raw_channel(
            &self.inner.context,
            topic,
            schema_name,
            "jsonschema",
            schema.as_bytes().to_vec(),
            "json",
        )?;
        Ok(LiveChannel {
            channel,
            schema_name: schema_name.to_owned(),
        })
    }

    /// Stops serving: closes the connections and waits for the server's tasks to end. Clones
    /// still held log nowhere after this.
    pub fn stop(&self) {
        if let Some(handle) = self.lock_handle().take() {
            handle.stop().wait_blocking();
        }
    }

    fn lock_handle(&self) -> std::sync::MutexGuard<'_, Option<WebSocketServerHandle>> {
        // The guarded value is a handle only: a panic elsewhere leaves it usable.
        self.inner
            .handle
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    pub(crate) fn wants(&self, topic: Topic) -> bool {
        self.inner.channels[topic.index()].has_sinks()
    }

    pub(crate) fn put(&self, topic: Topic, ns: u64, data: &[u8]) {
        self.inner.channels[topic.index()]
            .log_with_meta(data, PartialMetadata { log_time: Some(ns) });
    }

    /// Whether `/scene` is to be sent again (a client subscribed to it); clears the request.
    pub(crate) fn take_scene_request(&self) -> bool {
        self.inner.scene_wanted.swap(false, Ordering::AcqRel)
    }
}

/// A JSON topic of a [`LiveServer`] beside the walk's.
#[derive(Debug, Clone)]
pub struct LiveChannel {
    channel: Arc<RawChannel>,
    schema_name: String,
}

impl LiveChannel {
    /// Sends `value` as JSON, logged at `ns`, to the clients subscribed to the topic.
    pub fn publish(&self, ns: u64, value: &impl serde::Serialize) -> Result<(), RecordError> {
        if !self.channel.has_sinks() {
            return Ok(());
        }
        let bytes = serde_json::to_vec(value).map_err(|e| RecordError::Encode {
            schema: self.schema_name.clone(),
            detail: e.to_string(),
        })?;
        self.channel
            .log_with_meta(&bytes, PartialMetadata { log_time: Some(ns) });
        Ok(())
    }
}
