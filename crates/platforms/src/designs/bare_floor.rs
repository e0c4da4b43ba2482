//! `bare-floor`: the instrument bolted to the ground — the ground stage alone.

use serde::{Deserialize, Serialize};

use crate::PlatformError;
use crate::stage::{DesignDef, Motion, PlatformBuild};

/// The registry name (the reference every other design is compared with).
pub const NAME: &str = "bare-floor";

/// Parameters of `bare-floor`: none (the instrument is bolted to the ground).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BareFloorParams {}

impl DesignDef for BareFloorParams {
    fn validate(&self) -> Result<(), PlatformError> {
        Ok(())
    }
    /// No stage: the top is the ground.
    fn build(&self, _pb: &mut PlatformBuild, base: Motion) -> Result<Motion, PlatformError> {
        Ok(base)
    }
}
