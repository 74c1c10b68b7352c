//! "Demonstrate for me": the scripted operator of `embody demo` gives demonstrations of the
//! library's task on the simulator in this process, in real time so that the views show it,
//! through the teleop path the desk and the headset use ([`Session::teleoperate`],
//! [`Session::operator_frame`]); the objects are put down anew each time where `embody demo`
//! draws them, and each is recorded into the demonstrations folder as the panel's Record does.
//! A demonstration whose objects did not end as the task puts them is deleted and done again;
//! [`Session::stop`] ends the run, deleting the one it interrupted. At the end the objects are
//! put down on the table again, ready for a reproduction.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Duration;

use embody_robot::{Recording, SceneConfig};
use nalgebra::Point3;
use rand::SeedableRng;
use rand::rngs::StdRng;

use super::pending::Pending;
use super::{Session, SessionError};
use crate::mission::demo::{
    DemoError, DemoSettings, Placing, Stage, put_box_down, return_to_ready,
};
use crate::mission::operator::{self, HumanStyle};

/// Attempts at one demonstration before the run gives up.
const ATTEMPTS: usize = 3;

/// How far from its ready spot (each axis, metres) the operator leaves the hand between
/// demonstrations, as `embody demo` does.
const READY_SPREAD_M: f64 = 0.02;

/// The label's note on each demonstration the scripted operator gives.
const SCRIPTED_NOTE: &str = "given by the scripted operator (Demonstrate for me)";

/// Longest wait for a recording's files to be finished, wall time.
const FINISH_WAIT: Duration = Duration::from_secs(30);

/// Demonstrations to give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemonstrateRequest {
    /// How many.
    pub count: usize,
    /// Seeds the object positions and the operator's variation.
    pub seed: u64,
}

/// How far a run of demonstrations is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemonstratingStatus {
    /// Recorded so far.
    pub done: usize,
    /// Asked for.
    pub of: usize,
    /// The attempt at the current one, from 1.
    pub attempt: usize,
}

/// What a run of demonstrations recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Demonstrated {
    /// The recordings kept, in order.
    pub recordings: Vec<Recording>,
    /// Whether Stop ended the run before all were given.
    pub stopped: bool,
}

/// Starts the run on its own thread.
pub(super) fn spawn(
    session: &Arc<Session>,
    request: DemonstrateRequest,
) -> Result<Pending<Demonstrated>, SessionError> {
    let ctx = &session.ctx;
    if session.robot().scene().is_none() {
        return Err(SessionError::Request(
            "the scripted operator demonstrates on the built-in simulator only".to_owned(),
        ));
    }
    if session.is_busy() || ctx.is_recording() {
        return Err(SessionError::Busy {
            running: if ctx.is_recording() {
                "a recording"
            } else {
                ctx.board.activity().name()
            },
        });
    }
    if ctx.scripted.swap(true, Ordering::AcqRel) {
        return Err(SessionError::Busy {
            running: "the scripted operator",
        });
    }
    ctx.script_stop.store(false, Ordering::Relaxed);
    let (resolver, pending) = Pending::new("the demonstrations", &ctx.board);
    let thread = {
        let session = Arc::clone(session);
        std::thread::Builder::new()
            .name("embody-demonstrator".to_owned())
            .spawn(move || {
                let result = run(&session, request);
                session.ctx.board.set_demonstrating(None);
                session.ctx.scripted.store(false, Ordering::Release);
                resolver.resolve(result);
            })
    };
    thread.map(|_| pending).map_err(|e| {
        ctx.scripted.store(false, Ordering::Release);
        SessionError::Request(format!("starting the scripted operator: {e}"))
    })
}

fn run(session: &Session, request: DemonstrateRequest) -> Result<Demonstrated, SessionError> {
    let ctx = &session.ctx;
    let task = session.library().task.clone();
    let stage = Stage::on_live_table(session, &task).map_err(plain)?;
    let placing: Placing =
        DemoSettings::for_task(task.clone(), SceneConfig::default(), Path::new("").into()).placing;
    let mut rng = StdRng::seed_from_u64(request.seed);
    let stopped = || ctx.script_stop.load(Ordering::Relaxed);
    let mut recordings = Vec::new();
    let status = |done, attempt| {
        ctx.board.set_demonstrating(Some(DemonstratingStatus {
            done,
            of: request.count,
            attempt,
        }));
    };
    status(0, 1);
    ready(session, &mut rng, &stage)?;
    'demos: while recordings.len() < request.count {
        for attempt in 1..=ATTEMPTS {
            if stopped() {
                break 'demos;
            }
            status(recordings.len(), attempt);
            let frames = lay_out(session, &stage, &placing, &mut rng)?;
            let style = HumanStyle::draw(&mut rng);
            let actions = stage.operator_actions(&style, &mut rng, &frames);
            let recorded = session.record_demonstration(stage.named(&frames), SCRIPTED_NOTE)?;
            let performed = operator::perform(session, &style, actions);
            session.stop_recording()?;
            let recording = recorded.wait(FINISH_WAIT)?;
            let keep = match performed {
                Ok(()) => stage.all_placed(session).map_err(plain)?,
                Err(SessionError::Stopped { .. }) => false,
                Err(e) => {
                    delete(session, &recording)?;
                    return Err(e);
                }
            };
            if keep {
                recordings.push(recording);
            } else {
                delete(session, &recording)?;
            }
            if stopped() {
                break 'demos;
            }
            ready(session, &mut rng, &stage)?;
            if keep {
                continue 'demos;
            }
        }
        return Err(SessionError::Request(format!(
            "the scripted operator failed {ATTEMPTS} attempts at demonstration {}",
            recordings.len() + 1
        )));
    }
    // The last demonstration left the object in the box, where Reproduce finds none.
    lay_out(session, &stage, &placing, &mut rng)?;
    Ok(Demonstrated {
        stopped: recordings.len() < request.count,
        recordings,
    })
}

/// Puts the objects down anew where demonstrations start; returns the task's frames' positions.
fn lay_out(
    session: &Session,
    stage: &Stage,
    placing: &Placing,
    rng: &mut StdRng,
) -> Result<Vec<Point3<f64>>, SessionError> {
    let box_bottom = put_box_down(session, None, rng).map_err(plain)?;
    let spots = stage.draw_spots(placing, rng).map_err(plain)?;
    stage
        .put_down(session, &spots, box_bottom, rng)
        .map_err(plain)
}

/// The operator brings the hands back to their ready spots.
fn ready(session: &Session, rng: &mut StdRng, stage: &Stage) -> Result<(), SessionError> {
    match return_to_ready(session, rng, READY_SPREAD_M, stage.sides()) {
        Err(DemoError::Session(SessionError::Stopped { .. })) => Ok(()),
        other => other.map_err(plain),
    }
}

/// Deletes the demonstration `recording` made from the folder.
fn delete(session: &Session, recording: &Recording) -> Result<(), SessionError> {
    let library = session.library();
    match library.entries.iter().position(|e| e.csv == recording.csv) {
        Some(index) => session.delete_demo(index),
        None => Ok(()),
    }
}

/// A mission error in the session's terms.
fn plain(e: DemoError) -> SessionError {
    match e {
        DemoError::Session(e) => e,
        other => SessionError::Request(other.to_string()),
    }
}
