//! The joint factor graph of one window: ego keyframe poses (3 degrees of freedom each), object
//! states (5 each), the fixed factors, and one perception mixture per frame. Linearised as a
//! list of dense blocks for [`super::solver`].

use super::factors::{CtrvMotionFactor, ObjectPriorFactor, VelocityFactor};
use super::mixture::PerceptionGroup;
use super::state::ObjectState;
use crate::geometry::lie::{LieGroup, Tangent};
use crate::geometry::Pose2;
use crate::slam::backend::{BetweenFactor, InterVehicleFactor, PriorFactor, RobustKernel};
use nalgebra::{DMatrix, DVector, Dim, Matrix, RawStorage, SMatrix, SVector};

/// A factor of the graph with the indices of its variables (ego poses and object states are
/// indexed separately).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum JointFactor {
    EgoPrior {
        ego: usize,
        f: PriorFactor,
    },
    /// Eq. 3.
    Odometry {
        from: usize,
        to: usize,
        f: BetweenFactor,
    },
    /// Eq. 4.
    InterVehicle {
        ego: usize,
        f: InterVehicleFactor,
    },
    ObjectPrior {
        object: usize,
        f: ObjectPriorFactor,
    },
    /// Eq. 6.
    Motion {
        from: usize,
        to: usize,
        f: CtrvMotionFactor,
    },
    /// Eq. 7.
    Velocity {
        from: usize,
        to: usize,
        f: VelocityFactor,
    },
}

impl JointFactor {
    /// The variables of the factor, in the order of its Jacobian blocks.
    pub fn variables(&self) -> Vec<Var> {
        match *self {
            JointFactor::EgoPrior { ego, .. } | JointFactor::InterVehicle { ego, .. } => {
                vec![Var::Ego(ego)]
            }
            JointFactor::Odometry { from, to, .. } => vec![Var::Ego(from), Var::Ego(to)],
            JointFactor::ObjectPrior { object, .. } => vec![Var::Object(object)],
            JointFactor::Motion { from, to, .. } | JointFactor::Velocity { from, to, .. } => {
                vec![Var::Object(from), Var::Object(to)]
            }
        }
    }
}

/// A variable of the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Var {
    Ego(usize),
    Object(usize),
}

/// One factor linearised: whitened by `weight = w(s) Omega`, one Jacobian block per variable.
#[derive(Debug, Clone)]
pub(crate) struct Linearized {
    pub residual: DVector<f64>,
    pub weight: DMatrix<f64>,
    pub blocks: Vec<(Var, DMatrix<f64>)>,
}

fn dyn_mat<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |r, c| m[(r, c)])
}

fn dyn_vec<R: Dim, S: RawStorage<f64, R>>(v: &Matrix<f64, R, nalgebra::U1, S>) -> DVector<f64> {
    DVector::from_fn(v.nrows(), |r, _| v[r])
}

/// `rho(s)` and `w(s)` of a residual with information `info` under `kernel`.
fn robust(e: &DVector<f64>, info: &DMatrix<f64>, kernel: RobustKernel) -> (f64, f64) {
    let s = (e.transpose() * info * e)[0].max(0.0).sqrt();
    (kernel.cost(s), kernel.weight(s))
}

#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct JointGraph {
    pub ego: Vec<Pose2>,
    pub objects: Vec<ObjectState>,
    pub factors: Vec<JointFactor>,
    pub groups: Vec<PerceptionGroup>,
}

impl JointGraph {
    /// The offset of a variable in the stacked tangent: ego poses first, then object states.
    pub fn offset(&self, var: Var) -> usize {
        match var {
            Var::Ego(i) => 3 * i,
            Var::Object(j) => 3 * self.ego.len() + 5 * j,
        }
    }

    pub fn dimension(&self) -> usize {
        3 * self.ego.len() + 5 * self.objects.len()
    }

    pub fn variables(&self) -> usize {
        self.ego.len() + self.objects.len()
    }

    /// A fixed factor linearised at `(ego, objects)`, with its robust cost.
    fn linearize_factor(
        factor: &JointFactor,
        ego: &[Pose2],
        objects: &[ObjectState],
    ) -> (Linearized, f64) {
        let (residual, info, kernel, blocks) = match factor {
            JointFactor::EgoPrior { ego: i, f } => {
                let x = &ego[*i];
                (
                    dyn_vec(&f.residual(x)),
                    dyn_mat(&f.information),
                    f.kernel,
                    vec![(Var::Ego(*i), dyn_mat(&f.jacobian(x)))],
                )
            }
            JointFactor::Odometry { from, to, f } => {
                let (xi, xj) = (&ego[*from], &ego[*to]);
                let (ji, jj) = f.jacobians(xi, xj);
                let blocks = vec![(Var::Ego(*from), dyn_mat(&ji)), (Var::Ego(*to), dyn_mat(&jj))];
                (dyn_vec(&f.residual(xi, xj)), dyn_mat(&f.information), f.kernel, blocks)
            }
            JointFactor::InterVehicle { ego: i, f } => {
                let x = &ego[*i];
                (
                    dyn_vec(&f.residual(x)),
                    dyn_mat(&f.information),
                    f.kernel,
                    vec![(Var::Ego(*i), dyn_mat(&f.jacobian(x)))],
                )
            }
            JointFactor::ObjectPrior { object, f } => {
                let o = &objects[*object];
                let blocks = vec![(Var::Object(*object), dyn_mat(&f.jacobian(o)))];
                (dyn_vec(&f.residual(o)), dyn_mat(&f.information), RobustKernel::None, blocks)
            }
            JointFactor::Motion { from, to, f } => {
                let (o0, o1) = (&objects[*from], &objects[*to]);
                let (j0, j1) = f.jacobians(o0, o1);
                let blocks =
                    vec![(Var::Object(*from), dyn_mat(&j0)), (Var::Object(*to), dyn_mat(&j1))];
                (dyn_vec(&f.residual(o0, o1)), dyn_mat(&f.information), RobustKernel::None, blocks)
            }
            JointFactor::Velocity { from, to, f } => {
                let (o0, o1) = (&objects[*from], &objects[*to]);
                let (j0, j1) = f.jacobians();
                let blocks =
                    vec![(Var::Object(*from), dyn_mat(&j0)), (Var::Object(*to), dyn_mat(&j1))];
                (dyn_vec(&f.residual(o0, o1)), dyn_mat(&f.information), RobustKernel::None, blocks)
            }
        };
        let (cost, w) = robust(&residual, &info, kernel);
        (Linearized { residual, weight: info * w, blocks }, cost)
    }

    /// `rho(|e|_Omega)` of a fixed factor at `(ego, objects)`, without its Jacobians.
    fn factor_cost(factor: &JointFactor, ego: &[Pose2], objects: &[ObjectState]) -> f64 {
        fn rho<const R: usize>(
            e: &SVector<f64, R>,
            info: &SMatrix<f64, R, R>,
            kernel: RobustKernel,
        ) -> f64 {
            kernel.cost((e.transpose() * info * e)[0].max(0.0).sqrt())
        }
        match factor {
            JointFactor::EgoPrior { ego: i, f } => {
                rho(&f.residual(&ego[*i]), &f.information, f.kernel)
            }
            JointFactor::Odometry { from, to, f } => {
                rho(&f.residual(&ego[*from], &ego[*to]), &f.information, f.kernel)
            }
            JointFactor::InterVehicle { ego: i, f } => {
                rho(&f.residual(&ego[*i]), &f.information, f.kernel)
            }
            JointFactor::ObjectPrior { object, f } => {
                rho(&f.residual(&objects[*object]), &f.information, RobustKernel::None)
            }
            JointFactor::Motion { from, to, f } => {
                rho(&f.residual(&objects[*from], &objects[*to]), &f.information, RobustKernel::None)
            }
            JointFactor::Velocity { from, to, f } => {
                rho(&f.residual(&objects[*from], &objects[*to]), &f.information, RobustKernel::None)
            }
        }
    }

    /// Every factor linearised at the current estimate, the perception factors the mixtures
    /// choose there included; with the total cost.
    pub fn linearize(&self) -> (Vec<Linearized>, f64) {
        let mut out = Vec::with_capacity(self.factors.len() + self.objects.len());
        let mut cost = 0.0;
        for factor in &self.factors {
            let (lin, c) = Self::linearize_factor(factor, &self.ego, &self.objects);
            out.push(lin);
            cost += c;
        }
        for group in &self.groups {
            let (choice, c) = group.select(&self.ego, &self.objects);
            cost += c;
            let x = &self.ego[group.ego];
            for (&object, det) in group.objects.iter().zip(choice) {
                let Some(det) = det else { continue };
                let f = group.factor(det);
                let o = &self.objects[object];
                let (jx, jo) = f.jacobians(x, o);
                out.push(Linearized {
                    residual: dyn_vec(&f.residual(x, o)),
                    weight: dyn_mat(&f.information),
                    blocks: vec![
                        (Var::Ego(group.ego), dyn_mat(&jx)),
                        (Var::Object(object), dyn_mat(&jo)),
                    ],
                });
            }
        }
        (out, cost)
    }

    /// The total cost at `(ego, objects)` (mixtures re-chosen there).
    pub fn cost_at(&self, ego: &[Pose2], objects: &[ObjectState]) -> f64 {
        let fixed: f64 = self.factors.iter().map(|f| Self::factor_cost(f, ego, objects)).sum();
        fixed + self.groups.iter().map(|g| g.select(ego, objects).1).sum::<f64>()
    }

    /// The estimate moved by the stacked step `d`.
    pub fn retract(&self, d: &[f64]) -> (Vec<Pose2>, Vec<ObjectState>) {
        let ego = self
            .ego
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let o = self.offset(Var::Ego(i));
                x.plus(&Tangent::<3>::new(d[o], d[o + 1], d[o + 2]))
            })
            .collect();
        let objects = self
            .objects
            .iter()
            .enumerate()
            .map(|(j, s)| {
                let o = self.offset(Var::Object(j));
                s.plus(&super::state::StateTangent::from_column_slice(&d[o..o + 5]))
            })
            .collect();
        (ego, objects)
    }

    /// The number of factors at the current estimate, chosen perception factors included.
    pub fn factor_count(&self) -> usize {
        let chosen: usize = self
            .groups
            .iter()
            .map(|g| g.select(&self.ego, &self.objects).0.iter().flatten().count())
            .sum();
        self.factors.len() + chosen
    }
}
