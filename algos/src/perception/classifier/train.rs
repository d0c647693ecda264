//! Deterministic full-batch training of the [`Mlp`]: Adam on the mean log loss with an L2 term,
//! initial weights from a fixed ChaCha stream, every sum in sample order on one thread, so the
//! same samples give bit-identical weights on every machine and thread count.

use super::features::{FEATURE_NAMES, NUM_FEATURES};
use super::mlp::{sigmoid, Mlp, TrainingRecord};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One labelled cluster.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub features: [f64; NUM_FEATURES],
    pub positive: bool,
}

/// Training settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainParams {
    pub hidden: usize,
    pub iterations: usize,
    pub learning_rate: f64,
    /// L2 weight on the layer weights (not the biases).
    pub l2: f64,
    pub seed: u64,
}

impl Default for TrainParams {
    fn default() -> Self {
        Self { hidden: 16, iterations: 800, learning_rate: 0.02, l2: 1e-4, seed: 0x5eed }
    }
}

/// Mean and deviation per feature (a constant feature gets deviation 1).
fn moments(samples: &[Sample]) -> ([f64; NUM_FEATURES], [f64; NUM_FEATURES]) {
    let n = samples.len().max(1) as f64;
    let mut mean = [0.0; NUM_FEATURES];
    for s in samples {
        for (m, x) in mean.iter_mut().zip(&s.features) {
            *m += x / n;
        }
    }
    let mut var = [0.0; NUM_FEATURES];
    for s in samples {
        for ((v, x), m) in var.iter_mut().zip(&s.features).zip(&mean) {
            *v += (x - m).powi(2) / n;
        }
    }
    let std = var.map(|v| if v.sqrt() > 1e-9 { v.sqrt() } else { 1.0 });
    (mean, std)
}

/// Flat parameter vector: w1 (hidden x F), b1, w2, b2.
struct Layout {
    hidden: usize,
}

impl Layout {
    fn len(&self) -> usize {
        self.hidden * NUM_FEATURES + 2 * self.hidden + 1
    }
    fn b1(&self) -> usize {
        self.hidden * NUM_FEATURES
    }
    fn w2(&self) -> usize {
        self.b1() + self.hidden
    }
    fn b2(&self) -> usize {
        self.w2() + self.hidden
    }
}

/// Mean log loss and its gradient at `theta` over the standardised inputs `z`.
fn loss_and_gradient(
    theta: &[f64],
    z: &[[f64; NUM_FEATURES]],
    y: &[f64],
    l: &Layout,
) -> (f64, Vec<f64>) {
    let mut grad = vec![0.0; l.len()];
    let mut loss = 0.0;
    let mut h = vec![0.0; l.hidden];
    let n = z.len().max(1) as f64;
    for (x, &t) in z.iter().zip(y) {
        let mut a = theta[l.b2()];
        for j in 0..l.hidden {
            let row = &theta[j * NUM_FEATURES..(j + 1) * NUM_FEATURES];
            let pre = theta[l.b1() + j] + row.iter().zip(x).map(|(w, v)| w * v).sum::<f64>();
            h[j] = pre.tanh();
            a += theta[l.w2() + j] * h[j];
        }
        let p = sigmoid(a).clamp(1e-12, 1.0 - 1e-12);
        loss -= (t * p.ln() + (1.0 - t) * (1.0 - p).ln()) / n;
        let da = (p - t) / n;
        grad[l.b2()] += da;
        for j in 0..l.hidden {
            grad[l.w2() + j] += da * h[j];
            let dpre = da * theta[l.w2() + j] * (1.0 - h[j] * h[j]);
            grad[l.b1() + j] += dpre;
            let row = &mut grad[j * NUM_FEATURES..(j + 1) * NUM_FEATURES];
            for (g, v) in row.iter_mut().zip(x) {
                *g += dpre * v;
            }
        }
    }
    (loss, grad)
}

/// Trains the classifier on `samples`; `record` says where they came from (its sample counts,
/// iterations and final loss are filled in here).
pub fn train(samples: &[Sample], params: &TrainParams, mut record: TrainingRecord) -> Mlp {
    let (mean, std) = moments(samples);
    let z: Vec<[f64; NUM_FEATURES]> = samples
        .iter()
        .map(|s| std::array::from_fn(|k| (s.features[k] - mean[k]) / std[k]))
        .collect();
    let y: Vec<f64> = samples.iter().map(|s| f64::from(u8::from(s.positive))).collect();
    let l = Layout { hidden: params.hidden };
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let scale_1 = 1.0 / (NUM_FEATURES as f64).sqrt();
    let scale_2 = 1.0 / (params.hidden as f64).sqrt();
    let mut theta: Vec<f64> = (0..l.len())
        .map(|i| match i {
            i if i < l.b1() => rng.gen_range(-scale_1..scale_1),
            i if i >= l.w2() && i < l.b2() => rng.gen_range(-scale_2..scale_2),
            _ => 0.0,
        })
        .collect();
    let (b1, b2, eps) = (0.9f64, 0.999f64, 1e-8);
    let (mut m, mut v) = (vec![0.0; l.len()], vec![0.0; l.len()]);
    let mut loss = f64::NAN;
    for it in 1..=params.iterations {
        let (lo, mut g) = loss_and_gradient(&theta, &z, &y, &l);
        loss = lo;
        for (i, gi) in g.iter_mut().enumerate() {
            let is_weight = i < l.b1() || (i >= l.w2() && i < l.b2());
            if is_weight {
                *gi += params.l2 * theta[i];
            }
        }
        let (c1, c2) = (1.0 - b1.powi(it as i32), 1.0 - b2.powi(it as i32));
        for i in 0..l.len() {
            m[i] = b1 * m[i] + (1.0 - b1) * g[i];
            v[i] = b2 * v[i] + (1.0 - b2) * g[i] * g[i];
            theta[i] -= params.learning_rate * (m[i] / c1) / ((v[i] / c2).sqrt() + eps);
        }
    }
    record.samples = samples.len();
    record.positives = samples.iter().filter(|s| s.positive).count();
    record.iterations = params.iterations;
    record.train_log_loss = loss;
    Mlp {
        model: "cluster-mlp".into(),
        version: 1,
        features: FEATURE_NAMES.iter().map(|s| (*s).to_string()).collect(),
        mean: mean.to_vec(),
        std: std.to_vec(),
        w1: (0..l.hidden)
            .map(|j| theta[j * NUM_FEATURES..(j + 1) * NUM_FEATURES].to_vec())
            .collect(),
        b1: theta[l.b1()..l.w2()].to_vec(),
        w2: theta[l.w2()..l.b2()].to_vec(),
        b2: theta[l.b2()],
        training: record,
    }
}
