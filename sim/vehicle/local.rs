//! The local stages of one CAV: what it computes from its own sensors alone. Their products
//! are memoized through [`crate::local::FrontEndMemo`], shared by the runs of a sweep that
//! have the same local key.

use crate::local::FrontEndMemo;
use slammot_algos::perception::{BevDetector, ClassicalBevDetector, FrontEnd};
use slammot_algos::PointCloud;
use std::sync::Arc;

pub struct LocalStages {
    pub cav: u32,
    pub detector: Arc<ClassicalBevDetector>,
    pub memo: Arc<FrontEndMemo>,
}

impl LocalStages {
    /// The single-vehicle BEV front end of the sweep `stamp_ns`.
    pub fn front_end(&self, stamp_ns: u64, cloud: &PointCloud) -> Arc<FrontEnd> {
        self.memo.get(self.cav, stamp_ns, || self.detector.front_end(cloud))
    }
}
