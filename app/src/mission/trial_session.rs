//! A session of its own for a run of trials: the simulator in lockstep, the task set on its
//! table, a seeded stream of draws (positions, the operator's returns), and the arms brought to
//! the ready spot; each trial reproduces and brings the arms back.

use embody_lbd::Task;
use nalgebra::Point3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::demo::{self, DemoError, Placing, Stage, TrialRecord};
use crate::workstation::{ReproduceRequest, Session, SimChoice};

/// The session, its task and its draws.
pub struct TrialSession {
    /// The session on the simulator.
    pub session: Session,
    /// The task on its table.
    pub(super) stage: Stage,
    /// Where the trials' positions and the operator's variation come from.
    pub rng: ChaCha8Rng,
    /// How far from the ready spot the operator brings the arm between trials (each axis,
    /// metres).
    pub spread_m: f64,
}

impl TrialSession {
    /// `task` on `sim` in lockstep, draws seeded with `seed`, the arms brought within
    /// `spread_m` of the ready spot.
    pub fn start(sim: SimChoice, task: &Task, seed: u64, spread_m: f64) -> Result<Self, DemoError> {
        let scene = sim.scene.clone();
        let session = demo::lockstep_session(sim)?;
        let stage = Stage::new(&session, task, &scene)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        demo::return_to_ready(&session, &mut rng, spread_m, stage.sides())?;
        Ok(Self {
            session,
            stage,
            rng,
            spread_m,
        })
    }

    /// A spot for each of the task's objects, drawn as `placing` says.
    pub fn draw(&mut self, placing: &Placing) -> Result<Vec<[f64; 2]>, DemoError> {
        self.stage.draw_spots(placing, &mut self.rng)
    }

    /// Reproduces `request` with the objects put down at `spots` and the box at `box_bottom`
    /// (trial number `trial`), then brings the arms back to the ready spot.
    pub fn trial(
        &mut self,
        request: &ReproduceRequest,
        spots: &[[f64; 2]],
        box_bottom: Point3<f64>,
        trial: usize,
    ) -> Result<TrialRecord, DemoError> {
        let record = demo::reproduce_trial(
            &self.session,
            &self.stage,
            request,
            spots,
            box_bottom,
            trial,
            &mut self.rng,
        )?;
        demo::return_to_ready(
            &self.session,
            &mut self.rng,
            self.spread_m,
            self.stage.sides(),
        )?;
        Ok(record)
    }
}
