//! A session of its own for a run of trials: the simulator in lockstep, the name of its first
//! object, a seeded stream of draws (positions, the operator's returns), and the arm brought to
//! the ready spot; each trial reproduces and brings the arm back.

use embody_robot::Side;
use nalgebra::Point3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::demo::{self, DemoError, TrialRecord};
use crate::workstation::{ReproduceRequest, Session, SimChoice};

/// The session, its object and its draws.
pub struct TrialSession {
    /// The session on the simulator.
    pub session: Session,
    /// The scene's first object, the one the trials put down.
    pub object: String,
    /// Where the trials' positions and the operator's variation come from.
    pub rng: ChaCha8Rng,
    /// How far from the ready spot the operator brings the arm between trials (each axis,
    /// metres).
    pub spread_m: f64,
}

impl TrialSession {
    /// `sim` in lockstep, draws seeded with `seed`, the arm brought within `spread_m` of the
    /// ready spot.
    pub fn start(sim: SimChoice, seed: u64, spread_m: f64) -> Result<Self, DemoError> {
        let session = demo::lockstep_session(sim)?;
        let object = demo::first_object(&session)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        demo::return_to_ready(&session, &mut rng, spread_m, &[Side::Right])?;
        Ok(Self {
            session,
            object,
            rng,
            spread_m,
        })
    }

    /// Reproduces `request` with the object put down at `xy` and the box at `box_bottom` (trial
    /// number `trial`), then brings the arm back to the ready spot.
    pub fn trial(
        &mut self,
        request: &ReproduceRequest,
        xy: [f64; 2],
        box_bottom: Point3<f64>,
        trial: usize,
    ) -> Result<TrialRecord, DemoError> {
        let record =
            demo::reproduce_trial(&self.session, request, &self.object, xy, box_bottom, trial)?;
        demo::return_to_ready(&self.session, &mut self.rng, self.spread_m, &[Side::Right])?;
        Ok(record)
    }
}
