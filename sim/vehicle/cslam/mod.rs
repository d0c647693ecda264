//! The cooperative SLAM stage of one CAV (paper section III-B): as a neighbour it answers
//! descriptor queries and serves its keyframes; as an ego it asks, estimates inter-vehicle
//! relative poses and keeps a pose graph over its keyframes.
//!
//! ```text
//!  odometry estimate of a sweep (at its sweep's end)
//!     | keyframe: its place product (descriptor, local features) is released; the pose graph
//!     |           gains the keyframe and an odometry factor (eq. 3)
//!     | ego, query period elapsed: open an exchange by the policy's SlamExchange
//!     |     Descriptor: broadcast the query descriptor; select timer after reply_wait_ms
//!     |         neighbours: most similar own keyframe (sequence window) -> similarity reply
//!     |         select: policy.choose(replies) -> feature request to the chosen
//!     |     Direct: feature request to the vehicles perception fused last
//!     |     RawClouds: broadcast a cloud request; every neighbour sends its keyframe cloud
//!     |         neighbours: local features (or cloud) of the frame, with its map pose X_N
//!     | ego, on features / cloud: refused if the defences distrust the sender; else match
//!     |     against the query keyframe, RANSAC -> delta;
//!     |     accepted: inter-vehicle factor between the neighbour's map anchor T_EN (eq. 1)
//!     |     and the keyframe (eq. 2 and 4), graph update
//!     v
//!  estimates: CooperativePose of every sweep (graph pose of the last keyframe and the odometry
//!             since), InterVehicle outcome of every attempt (for evaluation)
//! ```

mod answer;
mod attempt;
mod graph;
mod query;

pub use graph::EgoGraph;

use crate::config::CslamConfig;
use crate::local::{KeyframeProduct, PlaceMemo};
use crate::protocol::slam;
use crate::protocol::{Envelope, MessageKind};
use crate::vehicle::io::{Estimate, StackOutput};
use rand_chacha::ChaCha8Rng;
use slammot_algos::geometry::lie::Covariance;
use slammot_algos::slam::collaboration::SimilarityReply;
use slammot_algos::slam::descriptors::Descriptor;
use slammot_algos::slam::features::FeatureMatcher;
use slammot_algos::slam::odometry::OdometryEstimate;
use slammot_algos::slam::relative_pose::RelativePoseEstimator;
use slammot_algos::{Pose2, Se3};
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::sync::Arc;

/// Open queries older than this are forgotten [ns].
const QUERY_HORIZON_NS: u64 = 10_000_000_000;

/// An exchange the ego opened at one of its keyframes.
#[derive(Debug, Clone)]
struct OpenQuery {
    keyframe: Arc<KeyframeProduct>,
    replies: Vec<SimilarityReply>,
}

/// One own keyframe as the stage keeps it: the product and the query descriptor of the
/// sequence ending at it (`None` while fewer keyframes than a sequence needs exist).
#[derive(Debug, Clone)]
struct OwnKeyframe {
    product: Arc<KeyframeProduct>,
    sequence: Option<Descriptor>,
}

/// The deskewed sweep of the latest own keyframe, `[x, y, z, intensity]` in its sensor frame.
#[derive(Debug, Clone)]
struct LatestCloud {
    stamp_ns: u64,
    pose: Se3,
    points: Arc<Vec<[f32; 4]>>,
}

/// Cooperative SLAM of one CAV.
pub struct CooperativeSlam {
    pub id: u32,
    /// Whether this CAV runs the back end and asks (as ego).
    pub is_ego: bool,
    pub cfg: CslamConfig,
    /// The place front end, when the policy needs keyframe products.
    place: Option<Arc<PlaceMemo>>,
    matcher: Box<dyn FeatureMatcher>,
    relative_pose: Box<dyn RelativePoseEstimator>,
    rng: ChaCha8Rng,
    keyframes: Vec<OwnKeyframe>,
    /// Keyframe data computed at its sweep's start, released at the odometry timer.
    pending: VecDeque<crate::local::KeyframeData>,
    /// The latest keyframe's deskewed cloud and pose (to serve `all-raw`).
    latest_cloud: Option<LatestCloud>,
    graph: EgoGraph,
    queries: BTreeMap<u64, OpenQuery>,
    last_query_ns: Option<u64>,
    /// The neighbour of the last accepted relative pose, asked directly at every later
    /// exchange while its attempts are accepted (`[cslam] follow_partner`).
    partner: Option<u32>,
    /// The neighbours chosen at the latest similarity selection.
    chosen: Vec<u32>,
    /// Neighbours the perception defences leave out (`exclude` mode): their keyframes give no
    /// inter-vehicle factor.
    distrusted: BTreeSet<u32>,
}

impl CooperativeSlam {
    pub fn new(
        id: u32,
        is_ego: bool,
        cfg: &CslamConfig,
        place: Option<Arc<PlaceMemo>>,
        rng: ChaCha8Rng,
    ) -> Self {
        Self {
            id,
            is_ego,
            cfg: cfg.clone(),
            place,
            matcher: cfg.matcher.build(),
            relative_pose: Box::new(slammot_algos::slam::relative_pose::Ransac2pt::new(cfg.ransac)),
            rng,
            keyframes: Vec::new(),
            pending: VecDeque::new(),
            latest_cloud: None,
            graph: EgoGraph::new(cfg),
            queries: BTreeMap::new(),
            last_query_ns: None,
            partner: None,
            chosen: Vec::new(),
            distrusted: BTreeSet::new(),
        }
    }

    /// The neighbours the perception defences leave out now: from here on, a keyframe of one of
    /// them is refused before matching (counted as `cslam_refused_distrusted`), and a followed
    /// partner among them is dropped.
    pub fn set_distrusted(&mut self, distrusted: BTreeSet<u32>) {
        if self.partner.is_some_and(|p| distrusted.contains(&p)) {
            self.partner = None;
        }
        self.distrusted = distrusted;
    }

    /// The sweep's odometry estimate, at the sweep's start: its keyframe product is computed
    /// (or read from the memo) now and released at [`on_odometry`](Self::on_odometry).
    pub fn on_sweep(&mut self, est: &OdometryEstimate, cloud: &slammot_algos::PointCloud) {
        if let Some(place) = &self.place {
            if let Some(d) = place.get(self.id, est, cloud) {
                self.pending.push_back(d);
            }
        }
    }

    /// The neighbours this ego collaborates with now: its partner (while followed) and those
    /// its latest selection chose, in id order.
    pub fn collaborators(&self) -> Vec<u32> {
        let partner = self.partner.filter(|_| self.cfg.follow_partner);
        let mut ids: Vec<u32> = partner.into_iter().chain(self.chosen.iter().copied()).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// As ego, once the graph holds an inter-vehicle factor: its estimate of keyframe
    /// `stamp_ns` with the inter-vehicle factor's floors as standard deviations, the indirect
    /// ego pose the tracker's eq. 4 factor takes (see `vehicle::tracking` for what this
    /// simplifies).
    pub fn indirect_pose(&self, stamp_ns: u64) -> Option<(Pose2, Covariance<3>)> {
        if !self.is_ego || self.graph.inter_vehicle_factors() == 0 {
            return None;
        }
        let pose = self.graph.keyframe_pose(stamp_ns)?;
        let s = self.cfg.inter_vehicle_sigma_floor_m;
        let y = self.cfg.inter_vehicle_sigma_yaw_floor_deg.to_radians();
        let cov = Covariance::<3>::from_diagonal(&nalgebra::Vector3::new(s * s, s * s, y * y));
        Some((pose, cov))
    }

    /// Releases the keyframe data of `stamp_ns` (and drops any older that never came due).
    fn release(&mut self, stamp_ns: u64) {
        while self.pending.front().is_some_and(|d| d.product.stamp_ns < stamp_ns) {
            self.pending.pop_front();
        }
        if self.pending.front().is_some_and(|d| d.product.stamp_ns == stamp_ns) {
            let Some(d) = self.pending.pop_front() else { return };
            self.latest_cloud =
                Some(LatestCloud { stamp_ns, pose: d.product.pose, points: d.cloud.clone() });
            let sequence = self.sequence_ending_with(&d.product);
            self.keyframes.push(OwnKeyframe { product: d.product, sequence });
        }
    }

    /// The query descriptor of the keyframes so far and `last`: the last `frames_per_query`
    /// single-frame descriptors stacked in order; `None` while there are fewer.
    fn sequence_ending_with(&self, last: &KeyframeProduct) -> Option<Descriptor> {
        let place = self.place.as_ref()?;
        let n = place.stages.frames_per_query();
        if self.keyframes.len() + 1 < n {
            return None;
        }
        let mut frames: Vec<Descriptor> = self.keyframes[self.keyframes.len() + 1 - n..]
            .iter()
            .map(|k| k.product.descriptor.clone())
            .collect();
        frames.push(last.descriptor.clone());
        place.stages.query_descriptor(&frames)
    }

    /// The odometry estimate of a sweep, at its sweep's end: a keyframe is released into the
    /// stage (and the graph, as ego) and may open an exchange; every sweep gets its
    /// cooperative pose (as ego).
    pub fn on_odometry(
        &mut self,
        now_ns: u64,
        est: &OdometryEstimate,
        fused_from: &[u32],
    ) -> StackOutput {
        let mut out = StackOutput::default();
        if est.keyframe {
            self.release(est.stamp_ns);
            if self.is_ego {
                self.graph.add_keyframe(est);
            }
            out = self.open(now_ns, fused_from);
        }
        if self.is_ego && self.graph.keyframes() > 0 {
            let mut e = *est;
            e.pose = self.graph.pose_of(&est.pose);
            out.estimates.push(Estimate::CooperativePose(Box::new(e)));
        }
        out
    }

    /// A delivered SLAM message (checksum verified). Messages for another CAV are ignored; an
    /// undecodable body is an error for the run to count.
    pub fn on_message(&mut self, env: &Envelope) -> Result<StackOutput, String> {
        let (prefix, body) = slam::decode_prefix(&env.payload).map_err(|e| e.to_string())?;
        let mut out = StackOutput::default();
        if prefix.target != slam::BROADCAST && prefix.target != self.id {
            return Ok(out);
        }
        match env.kind {
            MessageKind::DescriptorQuery => out = self.on_query(env.sender, prefix, body)?,
            MessageKind::FeatureRequest => {
                out.messages = self.on_request(env.sender, prefix, body)?
            }
            MessageKind::DescriptorReply if self.is_ego => {
                self.on_reply(env.sender, prefix, body)?
            }
            MessageKind::LocalFeatures | MessageKind::KeyframeCloud if self.is_ego => {
                out = self.on_frame(env.sender, env.kind, prefix, body)?;
            }
            _ => {}
        }
        Ok(out)
    }

    /// Forgets open queries older than the horizon.
    fn prune(&mut self, now_ns: u64) {
        let keep_from = now_ns.saturating_sub(QUERY_HORIZON_NS);
        self.queries.retain(|&stamp, _| stamp >= keep_from);
    }
}
