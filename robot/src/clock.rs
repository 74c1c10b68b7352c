//! The one clock a session runs on: its command loop, its operator's frames, the simulator's
//! steps and so the recorder's stamps.
//!
//! In real time it is the process's monotonic clock. In lockstep (for the simulator only) it is
//! simulated time that advances only when every thread sleeping on it ([`Sleeper`]) is asleep, to
//! the earliest time one of them waits for: the simulator's stepping, the command loop and a
//! scripted operator take turns, each sees exactly the time it asked for, and a run takes as much
//! wall time as its computation does instead of the robot's time. Sleepers due at the same
//! instant run one after another in the order they were made (the simulator's stepping first,
//! so a loop due at that instant sees its state), so a run is the same every time. Computation takes no simulated
//! time in lockstep; in real time it does, so timings of the robot's motion depend on the clock,
//! while the wall time an iteration's computation takes (reproduction step timing) is measured
//! the same way on either.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use parking_lot::{Condvar, Mutex};

/// A session's clock, in seconds from its start. Cheap to clone; clones are the same clock.
#[derive(Clone, Debug)]
pub struct Clock {
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    RealTime(Instant),
    Lockstep(Arc<Lockstep>),
}

/// How a [`Sleeper`] takes part in a lockstep clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SleeperRole {
    /// Its sleep lets time advance: a command loop, an operator.
    Drives,
    /// Time waits for it but does not advance for it alone: the simulator's stepping, which would
    /// otherwise run ahead with nothing else to do while the session is idle.
    Follows,
}

impl Clock {
    /// The process's monotonic clock, from now.
    pub fn real_time() -> Self {
        Self {
            kind: Kind::RealTime(Instant::now()),
        }
    }

    /// Simulated time from 0 that advances only when every sleeper sleeps and one of them drives
    /// ([`SleeperRole`]); while none drives (an idle session) it stands still.
    pub fn lockstep() -> Self {
        Self {
            kind: Kind::Lockstep(Arc::default()),
        }
    }

    /// Whether this is a lockstep clock.
    pub fn is_lockstep(&self) -> bool {
        matches!(self.kind, Kind::Lockstep(_))
    }

    /// Seconds since the clock started.
    pub fn now_secs(&self) -> f64 {
        match &self.kind {
            Kind::RealTime(origin) => origin.elapsed().as_secs_f64(),
            Kind::Lockstep(lockstep) => nanos_to_secs(lockstep.state.lock().now_nanos),
        }
    }

    /// A place for the calling thread on this clock, to sleep on it; on a lockstep clock time
    /// waits for it from now until it is dropped.
    pub fn sleeper(&self, role: SleeperRole) -> Sleeper {
        let mut id = 0;
        if let Kind::Lockstep(lockstep) = &self.kind {
            let mut state = lockstep.state.lock();
            state.sleepers += 1;
            if role == SleeperRole::Drives {
                state.drivers += 1;
            }
            state.next_id += 1;
            id = state.next_id;
        }
        Sleeper {
            clock: self.clone(),
            role,
            id,
        }
    }
}

/// One thread's place on a [`Clock`] (see [`Clock::sleeper`]).
#[derive(Debug)]
pub struct Sleeper {
    clock: Clock,
    role: SleeperRole,
    /// Its place in the order sleepers due at one instant run in.
    id: u64,
}

/// How often a stoppable lockstep sleep looks at its stop flag, wall time.
const STOP_POLL: Duration = Duration::from_millis(20);

impl Sleeper {
    /// The clock it sleeps on.
    pub fn clock(&self) -> &Clock {
        &self.clock
    }

    /// Sleeps until the clock reads `t_secs` (returns at once if it already does, or if `t_secs`
    /// is not a number).
    pub fn sleep_until(&mut self, t_secs: f64) {
        self.sleep(t_secs, None);
    }

    /// As [`Self::sleep_until`], but returns `false` as soon as `stop` is set.
    pub fn sleep_until_unless(&mut self, t_secs: f64, stop: &AtomicBool) -> bool {
        self.sleep(t_secs, Some(stop))
    }

    fn sleep(&mut self, t_secs: f64, stop: Option<&AtomicBool>) -> bool {
        match &self.clock.kind {
            Kind::RealTime(origin) => {
                let wait = Duration::try_from_secs_f64(t_secs - origin.elapsed().as_secs_f64());
                if let Ok(wait) = wait {
                    std::thread::sleep(wait);
                }
                stop.is_none_or(|s| !s.load(Ordering::Relaxed))
            }
            Kind::Lockstep(lockstep) => lockstep.sleep_until(self.id, secs_to_nanos(t_secs), stop),
        }
    }
}

impl Drop for Sleeper {
    fn drop(&mut self) {
        if let Kind::Lockstep(lockstep) = &self.clock.kind {
            let mut state = lockstep.state.lock();
            state.sleepers -= 1;
            if self.role == SleeperRole::Drives {
                state.drivers -= 1;
            }
            lockstep.advance_if_all_asleep(&mut state);
        }
    }
}

#[derive(Debug, Default)]
struct Lockstep {
    state: Mutex<LockstepState>,
    advanced: Condvar,
}

#[derive(Debug, Default)]
struct LockstepState {
    now_nanos: u64,
    sleepers: usize,
    drivers: usize,
    next_id: u64,
    /// Each sleeping sleeper: the time it waits for, and its id.
    waiting: Vec<(u64, u64)>,
    /// The sleeper woken last, until it has seen it. One runs at a time.
    woken: Option<u64>,
}

impl Lockstep {
    fn sleep_until(&self, id: u64, deadline: u64, stop: Option<&AtomicBool>) -> bool {
        let mut state = self.state.lock();
        if deadline <= state.now_nanos {
            return true;
        }
        state.waiting.push((deadline, id));
        self.advance_if_all_asleep(&mut state);
        while state.woken != Some(id) {
            match stop {
                None => self.advanced.wait(&mut state),
                Some(stop) => {
                    self.advanced.wait_for(&mut state, STOP_POLL);
                    if stop.load(Ordering::Relaxed) && state.woken != Some(id) {
                        state.waiting.retain(|&(_, waiting)| waiting != id);
                        return false;
                    }
                }
            }
        }
        state.woken = None;
        true
    }

    /// Wakes the sleeper due first (the first made among those due at one instant), advancing
    /// time to its wake-up, when every sleeper sleeps and one drives.
    fn advance_if_all_asleep(&self, state: &mut LockstepState) {
        if state.drivers == 0 || state.waiting.len() < state.sleepers {
            return;
        }
        let Some(i) = (0..state.waiting.len()).min_by_key(|&i| state.waiting[i]) else {
            return;
        };
        let (deadline, id) = state.waiting.swap_remove(i);
        state.now_nanos = deadline;
        state.woken = Some(id);
        self.advanced.notify_all();
    }
}

fn secs_to_nanos(secs: f64) -> u64 {
    if secs.is_finite() && secs > 0.0 {
        // Saturates past u64's 584 years.
        (secs * 1e9).round() as u64
    } else {
        0
    }
}

fn nanos_to_secs(nanos: u64) -> f64 {
    nanos as f64 * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lockstep_time_advances_only_when_every_sleeper_sleeps() {
        let clock = Clock::lockstep();
        let mut follower = clock.sleeper(SleeperRole::Follows);
        let steps = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        // A 10 ms "simulator" that follows.
        let stepping = {
            let (steps, stop, clock) = (Arc::clone(&steps), Arc::clone(&stop), clock.clone());
            std::thread::spawn(move || {
                let mut t = 0.0;
                loop {
                    t += 0.01;
                    if !follower.sleep_until_unless(t, &stop) {
                        break;
                    }
                    steps.lock().push(clock.now_secs());
                }
            })
        };
        // Nothing drives: time stands still.
        std::thread::sleep(Duration::from_millis(50));
        assert_eq!(clock.now_secs(), 0.0);
        assert!(steps.lock().is_empty());
        // A 100 ms driver that does slow work between sleeps: the follower's steps wait for it.
        let mut driver = clock.sleeper(SleeperRole::Drives);
        for k in 1..=3 {
            driver.sleep_until(0.1 * k as f64);
            assert!((clock.now_secs() - 0.1 * k as f64).abs() < 1e-9);
            // The follower was made first: its step at this instant came before the driver woke.
            let seen = steps.lock().len();
            assert_eq!(seen, 10 * k);
            std::thread::sleep(Duration::from_millis(30));
            assert_eq!(
                steps.lock().len(),
                seen,
                "time stood still while the driver worked"
            );
        }
        drop(driver);
        std::thread::sleep(Duration::from_millis(30));
        assert!((clock.now_secs() - 0.3).abs() < 1e-9, "stands still again");
        stop.store(true, Ordering::Relaxed);
        stepping.join().unwrap();
        let steps = steps.lock();
        assert_eq!(steps.len(), 30, "every 10 ms step up to 0.3 s, once");
        for (k, t) in steps.iter().enumerate() {
            assert!((t - 0.01 * (k + 1) as f64).abs() < 1e-9, "step {k} at {t}");
        }
    }

    #[test]
    fn real_time_sleeps_on_the_wall_clock() {
        let clock = Clock::real_time();
        let mut sleeper = clock.sleeper(SleeperRole::Drives);
        sleeper.sleep_until(0.02);
        assert!(clock.now_secs() >= 0.02);
        let stop = AtomicBool::new(true);
        assert!(!sleeper.sleep_until_unless(0.0, &stop));
    }
}
