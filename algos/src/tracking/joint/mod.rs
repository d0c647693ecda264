//! `joint-graph`: the CE C-SLAMMOT joint back end (paper section III-D). One factor graph per
//! ego over a sliding window estimates its keyframe poses and the moving objects' states
//! together; data association is a max-mixture inside the graph; track management is outside.
//!
//! ```text
//!  keyframes k*:   X_0 ---odometry (3)--- X_1 ---odometry (3)--- X_2        ego poses, SE(2)
//!                   | prior   | inter-vehicle (4, Huber, from X_EN)  |
//!                   |         |                                     |
//!  frames k:      k=0   k=1  k=2   k=3   k=4 ...   (each frame belongs to its latest keyframe)
//!                   \    |    |     |     |
//!                 perception (5): X_k* -- O_i,k, Z as the virtual measurement T_k*^-1 T_k Z,
//!                 one max-mixture per frame over its detections + a null component
//!                   |    |    |     |     |
//!  object i:      O_i,0 --CTRV (6)-- O_i,1 --CTRV (6)-- O_i,2 ...    (x, y, yaw, v, omega)
//!                      --velocity (7)--    --velocity (7)--
//!                   | prior (birth, or the anchor of the oldest kept state)
//! ```
//!
//! - **Variables.** The ego's keyframe poses of the window, and per track a state at *every
//!   frame* of the window from its birth (keyframes and non-keyframes alike), as in the
//!   asynchronous estimation of Lin et al. (2023): a non-keyframe's detection is a virtual
//!   measurement at the latest keyframe pose through the odometry's relative pose
//!   `T_k*^-1 T_k`, and ties that keyframe pose to the object state at the detection's own stamp.
//!   A state whose frame has no detection for it (the null component) is held by its motion
//!   factors alone.
//! - **Window.** The last `window_keyframes` keyframes (default 10) and at most
//!   `window_frames` frames (default 60). Older object states are *dropped*: each track's
//!   oldest kept state gets a prior at its last estimate (`state_anchor_*`). The oldest kept
//!   keyframe gets, by `window_anchor`, a prior at its last estimate with fixed sigmas
//!   (`estimate`, `anchor_*`) or the marginal of the ego chain (`marginal`: the dropped
//!   keyframe's prior, inter-vehicle and odometry factors folded in by a Schur complement; its
//!   perception factors are dropped, see `marginal`).
//! - **Solver.** Levenberg-Marquardt (`solver`) over the whole window after every frame,
//!   warm-started from the previous solution (new variables from odometry and CTRV
//!   predictions) and the previous damping: a windowed batch solver, not iSAM2.
//! - **Max-mixture** (`mixture`): at each linearisation every object state takes the best of
//!   its frame's detections or the null component, one detection per state of a frame.
//!
//! Files: [`state`] (the object state, CTRV), [`factors`] (eqs. 5-7 and the object prior),
//! `mixture`, `graph` (variables and linearisation), `marginal` (the window's ego anchor),
//! `solver`, `normal` (the normal equations' block pattern), [`params`],
//! `tracker` (the per-frame recipe and the track management), `g2o` (the window as a g2o file:
//! ego keyframes oldest first, then object states by track id then time; see
//! [`Tracker::write_g2o`](crate::tracking::Tracker::write_g2o)).

pub mod factors;
mod g2o;
mod graph;
mod marginal;
mod mixture;
mod normal;
pub mod params;
mod solver;
pub mod state;
mod tracker;

pub use params::{JointGraphParams, WindowAnchor};
pub use state::ObjectState;
pub use tracker::JointGraphTracker;
