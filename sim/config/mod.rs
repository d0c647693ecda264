//! The validated scenario sections that belong to the stages rather than to the world:
//! `[channel]`, `[messages]`, `[detector]`, `[perception]`, `[output]`, `[slam]`, `[cslam]` and
//! `[tracking]`, `[attacks]` and `[defences]`. The scenario loader validates them (so `slammot validate` reports their
//! problems with file, line and key); the run, the stack and the CLI read them.
//!
//! ```text
//!  scenario TOML table --from_section--> typed section (deny_unknown_fields, defaults)
//!                                          --validate--> SectionError { key, message }
//! ```

pub mod channel;
pub mod cslam;
pub mod detector;
pub mod messages;
pub mod output;
pub mod perception;
pub mod preset;
pub mod section;
pub mod stages;
pub mod trust;

pub use cslam::CslamConfig;
pub use detector::{DetectorConfig, DetectorDeskew};
pub use messages::MessagesConfig;
pub use output::{OutputConfig, PlotSpec};
pub use perception::PerceptionConfig;
pub use preset::Preset;
pub use section::{from_section, SectionError};
pub use stages::{MotionPriorSource, PlaceConfig, SlamConfig, TrackingConfig};
pub use trust::{AttackKind, AttackSpec, AttacksConfig, DefenceMode, DefencesConfig};
