//! `[transient]`: the supply-frequency profile of `motordyn runup` and the settings of
//! `motordyn warmup` (docs/model.md §11). Every key is optional; the command line overrides it.

use serde::{Deserialize, Serialize};

/// `[transient]` as given.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransientConfig {
    /// The ramp's first supply frequency, Hz (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from_hz: Option<f64>,
    /// The ramp's last supply frequency, Hz (default 45).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to_hz: Option<f64>,
    /// The ramp's duration, or the warm-up's, s (defaults 60 and 3600).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// A piecewise-linear profile instead of the ramp: its times from 0, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub times_s: Option<Vec<f64>>,
    /// The supply frequency at each of `times_s`, Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub supply_hz: Option<Vec<f64>>,
    /// The warm-up's thermal step, s (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_step_s: Option<f64>,
    /// Whole revolutions per order-tracking block (default: 8 for a changing speed, enough to
    /// resolve 2 f_s from 2× at a constant one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub revolutions_per_block: Option<usize>,
}

/// The keys of `[transient]`, for error messages.
pub const KEYS: [&str; 7] = [
    "from_hz",
    "to_hz",
    "duration_s",
    "times_s",
    "supply_hz",
    "thermal_step_s",
    "revolutions_per_block",
];
