//! The live view: the recorder's topics served over the Foxglove WebSocket protocol by the
//! Foxglove SDK's server (`foxglove.sdk.v1` subprotocol), so the Foxglove app can watch a run as
//! it happens.
//!
//! ```text
//!  Recorder::write(t_ns) --pace: sleep until start + t_ns (realtime) | no wait (fast)-->
//!  foxglove::Context --> WebSocket server on host:port --> clients that subscribed
//! ```
//!
//! The wall clock (`Instant`) only paces the server in `realtime`: it decides when a message is
//! sent, never what is computed, recorded or reported, so results stay those of the seed.
//!
//! A viewer only gets messages logged after it subscribed. The static scene, written once at
//! the start, is therefore repeated to live viewers every [`LiveOptions::static_repeat_ns`] of
//! simulated time on a channel of the same topic that only the server carries (the MCAP file
//! keeps its single copy).

use super::{RecordError, SINK_KEY, STATIC_TOPIC};
use foxglove::schemas::SceneUpdate;
use foxglove::{Context, Encode, PartialMetadata, RawChannel};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Default port of the live view (the Foxglove app's default).
pub const DEFAULT_PORT: u16 = 8765;

/// How a live run is paced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LivePace {
    /// Simulated time runs no faster than the wall clock (slower if the simulation is).
    #[default]
    Realtime,
    /// As fast as the simulation goes.
    Fast,
}

impl std::str::FromStr for LivePace {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "realtime" => Ok(LivePace::Realtime),
            "fast" => Ok(LivePace::Fast),
            _ => Err(format!("unknown pace {s:?}: expected realtime or fast")),
        }
    }
}

impl std::fmt::Display for LivePace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LivePace::Realtime => "realtime",
            LivePace::Fast => "fast",
        })
    }
}

/// Where and how the live view is served.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LiveOptions {
    /// Address to listen on (loopback by default).
    pub host: String,
    /// Port to listen on; 0 picks a free one.
    pub port: u16,
    pub pace: LivePace,
    /// Simulated time between repeats of the static scene to live viewers [ns].
    pub static_repeat_ns: u64,
}

impl Default for LiveOptions {
    fn default() -> Self {
        LiveOptions {
            host: "127.0.0.1".to_string(),
            port: DEFAULT_PORT,
            pace: LivePace::Realtime,
            static_repeat_ns: 1_000_000_000,
        }
    }
}

/// A running live view.
pub(super) struct LiveState {
    server: foxglove::WebSocketServerHandle,
    pace: LivePace,
    /// Wall-clock instant of simulated time zero.
    started: Instant,
    /// The static scene's live-only channel and encoded message, once there is one.
    static_scene: Option<(Arc<RawChannel>, Vec<u8>)>,
    next_static_ns: u64,
    static_repeat_ns: u64,
}

impl LiveState {
    /// Starts the SDK's WebSocket server on the channels of `context` (all but MCAP-only ones).
    pub(super) fn start(context: &Arc<Context>, opts: &LiveOptions) -> Result<Self, RecordError> {
        let server = (context.websocket_server())
            .name("slammot")
            .bind(opts.host.clone(), opts.port)
            .channel_filter_fn(|c| c.metadata().get(SINK_KEY).is_none_or(|s| s != "mcap"))
            .start_blocking()
            .map_err(|e| RecordError::Live {
                host: opts.host.clone(),
                port: opts.port,
                why: e.to_string(),
            })?;
        Ok(LiveState {
            server,
            pace: opts.pace,
            started: Instant::now(),
            static_scene: None,
            next_static_ns: 0,
            static_repeat_ns: opts.static_repeat_ns.max(1),
        })
    }

    /// The port the server listens on.
    pub(super) fn port(&self) -> u16 {
        self.server.port()
    }

    /// Keeps the static scene to repeat it to live viewers, from the next message on.
    pub(super) fn keep_static(
        &mut self,
        context: &Arc<Context>,
        update: &SceneUpdate,
    ) -> Result<(), RecordError> {
        let mut buf = Vec::new();
        update.encode(&mut buf).map_err(|e| RecordError::Encode {
            schema: super::SCENE_UPDATE_SCHEMA,
            why: e.to_string(),
        })?;
        let channel = (context.channel_builder(STATIC_TOPIC))
            .add_metadata(SINK_KEY, "live")
            .build::<SceneUpdate>()
            .into_inner();
        self.static_scene = Some((channel, buf));
        self.next_static_ns = 0;
        Ok(())
    }

    /// Sends the static scene again if `static_repeat_ns` passed since the last time.
    pub(super) fn repeat_static(&mut self, t_ns: u64) {
        let Some((channel, msg)) = &self.static_scene else { return };
        if t_ns >= self.next_static_ns {
            channel.log_with_meta(msg, PartialMetadata { log_time: Some(t_ns) });
            self.next_static_ns = t_ns.saturating_add(self.static_repeat_ns);
        }
    }

    /// Waits until the wall clock reaches simulated time `t_ns` (realtime pace).
    pub(super) fn pace(&self, t_ns: u64) {
        if self.pace == LivePace::Fast {
            return;
        }
        let due = self.started + Duration::from_nanos(t_ns);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
    }

    /// Stops the server and waits for its tasks to end.
    pub(super) fn stop(self) {
        self.server.stop().wait_blocking();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pace_names_round_trip() {
        for pace in [LivePace::Realtime, LivePace::Fast] {
            assert_eq!(pace.to_string().parse::<LivePace>(), Ok(pace));
        }
        assert!("slow".parse::<LivePace>().is_err());
    }
}
