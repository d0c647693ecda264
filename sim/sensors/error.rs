//! Typed errors of the sensor models: invalid settings or scene geometry, named precisely.

use thiserror::Error;

/// Why a sensor or the scene index could not be built. All variants are fatal for the run
/// that asked (the settings or the scene must be fixed); none occurs while sensing.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensorError {
    /// A setting is out of its valid range.
    #[error("invalid sensor setting `{name}` = {value}: expected {expected}")]
    InvalidParam { name: &'static str, value: f64, expected: &'static str },
    /// A static object has geometry the index cannot use.
    #[error("static object {id}: {reason}")]
    InvalidObject { id: u32, reason: &'static str },
}

/// Checks `ok` or returns an [`SensorError::InvalidParam`] naming the setting.
pub(crate) fn check(
    ok: bool,
    name: &'static str,
    value: f64,
    expected: &'static str,
) -> Result<(), SensorError> {
    if ok {
        Ok(())
    } else {
        Err(SensorError::InvalidParam { name, value, expected })
    }
}

/// `value` must be a finite rate above zero [Hz].
pub(crate) fn check_rate(name: &'static str, value: f64) -> Result<(), SensorError> {
    check(value.is_finite() && value > 0.0, name, value, "a positive rate [Hz]")
}
