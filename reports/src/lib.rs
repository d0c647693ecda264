//! `slammot-reports`: metrics, exports and plots.
