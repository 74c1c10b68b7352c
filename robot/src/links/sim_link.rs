//! [`RobotLink`] served in-process by the simulated Baxter, stepped by the caller (tests,
//! deterministic) or by a real-time thread (the app).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use parking_lot::Mutex;

use crate::{LinkError, RobotCommand, RobotLink, RobotState, SceneState, Side, SimBaxter};

/// The simulator behind a [`RobotLink`]. Cheap to clone; clones share one simulation.
#[derive(Clone, Debug)]
pub struct SimLink {
    sim: Arc<Mutex<SimBaxter>>,
}

impl SimLink {
    /// Serves `sim`.
    pub fn new(sim: SimBaxter) -> Self {
        Self {
            sim: Arc::new(Mutex::new(sim)),
        }
    }

    /// Advances the simulation by `dt` seconds (deterministic stepping for tests).
    pub fn step(&self, dt: f64) {
        self.sim.lock().step(dt);
    }

    /// Runs `f` on the simulation, e.g. to read its time or reset it.
    pub fn with_sim<R>(&self, f: impl FnOnce(&mut SimBaxter) -> R) -> R {
        f(&mut self.sim.lock())
    }

    /// Steps the simulation in real time every `period` (10 ms gives Baxter's 100 Hz state) on a
    /// thread named `embody-sim`, until the returned handle is dropped.
    pub fn spawn_real_time(&self, period: Duration) -> std::io::Result<RealTimeSim> {
        let stop = Arc::new(AtomicBool::new(false));
        let sim = Arc::clone(&self.sim);
        let thread_stop = Arc::clone(&stop);
        let thread = std::thread::Builder::new()
            .name("embody-sim".to_owned())
            .spawn(move || {
                let dt = period.as_secs_f64();
                let mut next = Instant::now() + period;
                while !thread_stop.load(Ordering::Relaxed) {
                    std::thread::sleep(next.saturating_duration_since(Instant::now()));
                    sim.lock().step(dt);
                    next += period;
                    // After a long stall, resume from now instead of racing to catch up.
                    if next + period * 10 < Instant::now() {
                        next = Instant::now() + period;
                    }
                }
            })?;
        Ok(RealTimeSim {
            stop,
            thread: Some(thread),
        })
    }
}

impl RobotLink for SimLink {
    fn send(&self, command: &RobotCommand) -> Result<(), LinkError> {
        self.sim.lock().apply(command)
    }

    fn latest_state(&self) -> Option<RobotState> {
        Some(self.sim.lock().state())
    }

    fn calibrate_gripper(&self, side: Side) -> Result<(), LinkError> {
        self.sim.lock().calibrate_gripper(side);
        Ok(())
    }

    fn scene(&self) -> Option<SceneState> {
        Some(self.sim.lock().scene().clone())
    }
}

/// The real-time stepping thread of a [`SimLink`]; dropping it stops the thread.
#[derive(Debug)]
pub struct RealTimeSim {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Drop for RealTimeSim {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("simulator thread panicked");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Baxter, SimConfig};

    #[test]
    fn real_time_runner_advances_and_stops() {
        let link = SimLink::new(SimBaxter::new(
            Baxter::embedded().unwrap(),
            SimConfig::default(),
        ));
        let runner = link.spawn_real_time(Duration::from_millis(10)).unwrap();
        std::thread::sleep(Duration::from_millis(150));
        drop(runner);
        let t = link.latest_state().unwrap().stamp_secs;
        assert!(t >= 0.05, "sim time {t}");
        std::thread::sleep(Duration::from_millis(50));
        assert_eq!(link.latest_state().unwrap().stamp_secs, t, "stopped");
        assert!(link.scene().unwrap().object("cube").is_some());
    }
}
