//! The constructed scene every conformance check runs on: an ego and five neighbours around a
//! building with cars, swept by a synthetic LiDAR and run through the classical front end on
//! the square 51.2 m grid. Built once per test binary, seeded, so every run sees the same maps.
//!
//! ```text
//!   neighbour 7  (20, 12, -pi/2)   looks down on the street behind the building
//!   neighbour 3  (-8, -2, 0)       behind the ego, sees much the same
//!   neighbour 12 (6, -16, 0.8)     to the side
//!   neighbour 5  (34, 30, pi)      far, at the corner of the grid
//!   neighbour 9  (-30, 25, 2.0)    an empty sweep: sees nothing at all
//! ```
//!
//! Ids are deliberately not in ascending order, so that "in the candidates' order" and "by
//! id" differ. The ego has id [`EGO_ID`], which is never a candidate.

use crate::bev::{BevGrid, BinaryMask, FeatureMap};
use crate::geometry::{OrientedBox, PointCloud, Pose2};
use crate::perception::fusion::{warp_features, warp_mask, warp_values};
use crate::perception::selection::{AgentId, Candidate, EgoView, NeighbourView, Reply};
use crate::perception::synthetic::{car, wall, SceneBox, SyntheticLidar};
use crate::perception::{
    BevDetector, ClassicalBevDetector, DetectorParams, FrontEnd, PillarParams,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

/// The ego's id; never among the candidates.
pub const EGO_ID: AgentId = 0;

/// An agent of the scene: its id, its sensor pose in the ego frame and its front end (maps in
/// its own frame).
#[derive(Debug, Clone)]
pub struct Agent {
    pub id: AgentId,
    pub pose: Pose2,
    pub cloud: PointCloud,
    pub front: FrontEnd,
}

/// The ego (at the origin of its own frame) and its neighbours.
#[derive(Debug, Clone)]
pub struct Scene {
    pub grid: BevGrid,
    pub ego: Agent,
    pub neighbours: Vec<Agent>,
}

/// Building, a car it hides from the ego, cars in the open, a long wall.
/// `n` points scattered far beyond any grid (±300 m, -3..5 m high), drawn from `rng`: what a
/// stage must survive without a structure to hold on to.
pub fn scattered_points(rng: &mut ChaCha8Rng, n: usize) -> Vec<crate::geometry::LidarPoint> {
    (0..n)
        .map(|_| crate::geometry::LidarPoint {
            x_m: rng.gen_range(-300.0..300.0),
            y_m: rng.gen_range(-300.0..300.0),
            z_m: rng.gen_range(-3.0..5.0),
            intensity: rng.gen_range(0.0..1.0),
            time_offset_s: rng.gen_range(0.0..0.1),
        })
        .collect()
}

pub fn scene_boxes() -> Vec<SceneBox> {
    vec![
        wall(OrientedBox::new(10.0, 0.0, 0.0, 6.0, 4.0), 8.0),
        wall(OrientedBox::new(0.0, -24.0, 0.0, 30.0, 0.4), 2.0),
        car(20.0, 0.5, 0.0),
        car(5.0, 8.0, 0.0),
        car(-14.0, 6.0, FRAC_PI_2),
        car(24.0, 18.0, 0.4),
        car(-6.0, -12.0, -0.3),
    ]
}

/// The default 64 x 1024 ray LiDAR with 2 cm range noise: dense enough that neighbours observe
/// the same cells (not only crossings of their ground rings).
pub fn lidar() -> SyntheticLidar {
    SyntheticLidar { range_noise_m: 0.02, ..Default::default() }
}

/// The classical detector on the square grid, the front end of every agent of the scene.
pub fn scene_detector() -> ClassicalBevDetector {
    let grid = BevGrid::square_51_2m();
    ClassicalBevDetector {
        params: DetectorParams {
            pillars: PillarParams { grid, ..Default::default() },
            ..Default::default()
        },
    }
}

fn agent(id: AgentId, pose: Pose2, empty: bool, seed: u64) -> Agent {
    let cloud = if empty {
        PointCloud::default()
    } else {
        lidar().scan(&pose, &scene_boxes(), &mut ChaCha8Rng::seed_from_u64(seed))
    };
    let front = scene_detector().front_end(&cloud);
    Agent { id, pose, cloud, front }
}

/// The scene, built on first use.
pub fn scene() -> &'static Scene {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    SCENE.get_or_init(|| {
        let nb = [
            (7, Pose2::new(20.0, 12.0, -FRAC_PI_2), false),
            (3, Pose2::new(-8.0, -2.0, 0.0), false),
            (12, Pose2::new(6.0, -16.0, 0.8), false),
            (5, Pose2::new(34.0, 30.0, PI), false),
            (9, Pose2::new(-30.0, 25.0, 2.0), true),
        ];
        Scene {
            grid: BevGrid::square_51_2m(),
            ego: agent(EGO_ID, Pose2::IDENTITY, false, 1),
            neighbours: nb
                .iter()
                .map(|&(id, pose, empty)| agent(id, pose, empty, 100 + u64::from(id)))
                .collect(),
        }
    })
}

impl Scene {
    pub fn ego_view(&self) -> EgoView<'_> {
        let f = &self.ego.front;
        EgoView {
            grid: &self.grid,
            confidence: &f.confidence,
            dynamic: &f.dynamic,
            request: &f.request,
        }
    }

    /// The ego's request map N_e warped into each neighbour's grid (0 outside the ego grid),
    /// in neighbour order.
    pub fn warped_requests(&self) -> Vec<Vec<f32>> {
        self.neighbours
            .iter()
            .map(|n| {
                warp_values(&self.grid, &self.ego.front.request, &self.grid, &n.pose.inverse(), 0.0)
            })
            .collect()
    }

    /// What each neighbour knows, with the warped request map when `with_request`.
    pub fn neighbour_views<'a>(
        &'a self,
        requests: &'a [Vec<f32>],
        with_request: bool,
    ) -> Vec<NeighbourView<'a>> {
        self.neighbours
            .iter()
            .zip(requests)
            .map(|(n, r)| NeighbourView {
                features: &n.front.features,
                confidence: &n.front.confidence,
                dynamic: &n.front.dynamic,
                ego_request: with_request.then_some(r.as_slice()),
            })
            .collect()
    }

    /// A reply as the ego receives it: dynamic masks warped into the ego grid.
    pub fn received_reply(&self, neighbour: usize, reply: Reply) -> Reply {
        match reply {
            Reply::DynamicMask(m) => Reply::DynamicMask(warp_mask(
                &self.grid,
                &m,
                &self.grid,
                &self.neighbours[neighbour].pose,
            )),
            r => r,
        }
    }

    /// Each neighbour's feature map warped into the ego grid, in neighbour order.
    pub fn warped_features(&self) -> Vec<FeatureMap> {
        self.neighbours
            .iter()
            .map(|n| warp_features(&n.front.features, &self.grid, &n.pose))
            .collect()
    }
}

/// Candidate lists of every kind a policy may meet, all with unique ids and none with
/// [`EGO_ID`]: empty, one without a reply, replies of both kinds (scores 0, 0.35, 1, the ego's
/// own mask, an empty mask, random masks) and no reply, shuffled ids.
pub fn synthetic_candidates(scene: &Scene) -> Vec<Vec<Candidate>> {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let (rows, cols) = (scene.grid.rows(), scene.grid.cols());
    let mut random_mask = |p: f64| {
        let mut m = BinaryMask::new(rows, cols);
        m.cells.iter_mut().for_each(|c| *c = rng.gen_bool(p));
        m
    };
    let replies = vec![
        None,
        Some(Reply::MatchScore(0.0)),
        Some(Reply::MatchScore(0.35)),
        Some(Reply::MatchScore(1.0)),
        Some(Reply::DynamicMask(scene.ego.front.dynamic.clone())),
        Some(Reply::DynamicMask(BinaryMask::new(rows, cols))),
        Some(Reply::DynamicMask(random_mask(0.01))),
        Some(Reply::DynamicMask(random_mask(0.2))),
        None,
    ];
    let ids: [AgentId; 9] = [41, 2, 17, 8, 33, 1, 29, 14, 6];
    let all: Vec<Candidate> =
        ids.iter().zip(replies).map(|(&id, reply)| Candidate { id, reply }).collect();
    vec![
        Vec::new(),
        vec![Candidate { id: 4, reply: None }],
        all.clone(),
        all.into_iter().rev().collect(),
    ]
}
