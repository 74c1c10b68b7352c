//! Where an EM iteration's time goes, stage by stage, with the floating-point work each stage
//! does: what `benches/gmm.rs` prints as GFLOP/s. Not part of the stable API.

use std::time::{Duration, Instant};

use nalgebra::DMatrix;

use super::kernels::groups;
use super::pass::{Normalise, StageTimes, Workspace};
use super::problem::{Problem, check_data};
use crate::columns::Rows;
use crate::gmm::{Gmm, GmmError};

/// Floating-point operations an EM run did, by stage (a fused multiply-add counts as two).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageFlops {
    /// `2 N P K` per pass, and the `N P` products `x̃_i x̃_j` once per run of components.
    pub forms: f64,
    /// [`RESPONSIBILITY_FLOPS`] per sample and component, per pass.
    pub responsibilities: f64,
    /// `2 P` per sample and component that had any responsibility in its block, and the `P`
    /// products `x̃_i x̃_j` per sample and run of those components.
    pub accumulate: f64,
}

/// Operations per sample and component in the log-sum-exp: the maximum, the shift, the `exp`
/// (4 for the reduction, 29 for the degree-13 polynomial by Estrin's scheme, 1 for the scale),
/// the sum, the normalisation.
pub const RESPONSIBILITY_FLOPS: f64 = 38.0;

/// An EM run's stages timed (see [`profile_em`]).
#[derive(Debug, Clone, PartialEq)]
pub struct EmProfile {
    /// EM iterations run.
    pub iterations: usize,
    /// Time in each stage of each iteration's pass, iteration by iteration (on a shared machine
    /// the fastest iterations are the ones no other process interrupted).
    pub stages: Vec<StageTimes>,
    /// Time in each iteration's M-step parameter update (the Cholesky factors).
    pub m_step: Vec<Duration>,
    /// Work done in each stage of the passes, over all iterations.
    pub flops: StageFlops,
    /// f64 lanes of the SIMD target the passes ran in (1: scalar).
    pub simd_lanes: usize,
}

/// Runs `iterations` EM iterations on `data` from `initial` (no convergence test), timing each
/// stage.
pub fn profile_em(
    data: &DMatrix<f64>,
    initial: &Gmm,
    iterations: usize,
    reg_covar: f64,
) -> Result<EmProfile, GmmError> {
    check_data(data, initial.n_components())?;
    let problem = Problem::new(Rows::all(data));
    let (n, m, k) = (data.nrows(), data.ncols(), initial.n_components());
    let mut ws = Workspace::new(n, m, k);
    let mut model = problem.shifted(initial, -1.0);
    let mut stages = Vec::with_capacity(iterations);
    let mut m_step = Vec::with_capacity(iterations);
    for iteration in 1..=iterations {
        let mut times = StageTimes::default();
        ws.timed_pass(&problem.x, &model, &mut times);
        stages.push(times);
        let start = Instant::now();
        model = ws.m_step(reg_covar, iteration, Normalise::BySum)?;
        m_step.push(start.elapsed());
    }
    let p = (1 + m + m * (m + 1) / 2) as f64;
    let runs = groups(k).count() as f64;
    let passes = iterations as f64;
    let (n, k) = (n as f64, k as f64);
    Ok(EmProfile {
        iterations,
        stages,
        m_step,
        flops: StageFlops {
            forms: passes * (2.0 * k + runs) * n * p,
            responsibilities: passes * n * k * RESPONSIBILITY_FLOPS,
            accumulate: p * (2.0 * ws.accumulated as f64 + ws.accumulated_runs as f64),
        },
        simd_lanes: ws.simd_lanes,
    })
}
