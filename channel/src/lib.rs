//! `slammot-channel`: V2V channel model (propagation, PHY, MAC, budgets, faults).
