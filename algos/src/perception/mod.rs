//! Cooperative perception: single-vehicle BEV front end, fusion, selection policies.
