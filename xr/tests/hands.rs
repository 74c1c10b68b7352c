//! Bare hands on a real OpenXR runtime: Monado's remote driver (a headset and two hands whose
//! poses and finger curls the test sends over TCP), the null compositor on lavapipe.

use std::time::{Duration, Instant};

use embody_robot::{OperatorFrame, Side};
use embody_xr::testing::{RemoteDriver, monado_remote};
use embody_xr::{
    ArmInput, FrameInputs, FrameReport, HandConfig, InputChoice, OneEuroConfig, SessionConfig,
    SessionState, Step, XrSession,
};

/// Long enough for session creation and a few 50 ms frames on a loaded 2-core machine.
const PATIENCE: Duration = Duration::from_secs(30);

/// Finger curls, little to thumb: Monado's hand simulation puts the tips 9 mm apart for a
/// pinch (thumb and index curled), and all four fingertips within 45 mm of the palm for a fist.
const OPEN: [f32; 5] = [0.0; 5];
const PINCH: [f32; 5] = [0.0, 0.0, 0.0, 1.0, 1.0];
const FIST: [f32; 5] = [1.0; 5];

/// Steps until `done` says a focused frame is what was waited for; panics past [`PATIENCE`].
fn step_until(session: &mut XrSession, mut done: impl FnMut(&FrameReport) -> bool) -> FrameReport {
    let started = Instant::now();
    while started.elapsed() < PATIENCE {
        match session.step(&FrameInputs::default()) {
            Ok(Step::NotRunning) => std::thread::sleep(Duration::from_millis(5)),
            Ok(Step::Frame(report)) => {
                if session.state() == SessionState::Focused && done(&report) {
                    return *report;
                }
            }
            Ok(Step::Ended(end)) => panic!("session ended early: {end:?}"),
            Err(e) => panic!("step: {e}"),
        }
    }
    panic!("not done in {PATIENCE:?}: state {:?}", session.state());
}

fn right(report: &FrameReport) -> Option<embody_robot::Hand> {
    report
        .operator
        .as_ref()
        .and_then(|f: &OperatorFrame| f.right)
}

#[test]
fn tracked_hands_pinch_make_a_fist_and_drive_the_arms_in_place_of_controllers() {
    let Some(_monado) = monado_remote("tracked_hands") else {
        return;
    };
    let mut session = XrSession::new(&SessionConfig {
        input: InputChoice::Hands,
        ..SessionConfig::default()
    })
    .unwrap_or_else(|e| panic!("session: {e}"));
    assert!(session.hand_tracking(), "the remote driver tracks hands");
    let mut remote = RemoteDriver::connect(PATIENCE).unwrap();
    let at = [0.2, 1.3, -0.4];
    remote.set_hand(Side::Right, at, OPEN);
    remote.send().unwrap();
    let open = step_until(&mut session, |r| right(r).is_some_and(|h| h.trigger == 0.0));
    assert_eq!(open.driving, [Some(ArmInput::Hand); 2]);
    assert!(open.hands.iter().all(Option::is_some), "both hands tracked");
    let palm = right(&open).unwrap().pose.translation.vector;

    // A pinch is the trigger; opening the hand lets it go.
    remote.set_hand(Side::Right, at, PINCH);
    remote.send().unwrap();
    let pinched = step_until(&mut session, |r| right(r).is_some_and(|h| h.trigger == 1.0));
    assert_eq!(right(&pinched).unwrap().grip, 0.0, "a pinch is no fist");
    remote.set_hand(Side::Right, at, OPEN);
    remote.send().unwrap();
    step_until(&mut session, |r| right(r).is_some_and(|h| h.trigger == 0.0));

    // A fist is the grip once held half a second (on the frames' clock).
    remote.set_hand(Side::Right, at, FIST);
    remote.send().unwrap();
    let mut fist_from = None;
    let gripped = step_until(&mut session, |r| {
        let (Some(frame), Some(hand)) = (r.operator, right(r)) else {
            return false;
        };
        let joints = r.hands[1].unwrap().joints;
        let curled = (joints[15] - joints[0]).norm() < 0.06;
        if curled {
            fist_from.get_or_insert(frame.t);
        }
        hand.grip == 1.0
    });
    let held = gripped.operator.unwrap().t - fist_from.unwrap();
    assert!(
        (0.5..0.7).contains(&held),
        "held {held} s before it counted"
    );
    assert_eq!(right(&gripped).unwrap().trigger, 0.0, "a fist is no pinch");

    // Moving the hand 10 cm moves the palm as much, through the filter; a filter set to
    // smooth far more (0.05 Hz at rest, no speed term) holds it back meanwhile.
    session.set_hand_config(HandConfig {
        filter: OneEuroConfig {
            min_cutoff_hz: 0.05,
            beta: 0.0,
            ..OneEuroConfig::default()
        },
        ..HandConfig::default()
    });
    remote.set_hand(Side::Right, [at[0], at[1] + 0.1, at[2]], OPEN);
    remote.send().unwrap();
    let mut frames = 0;
    let slow = step_until(&mut session, |_| {
        frames += 1;
        frames == 5
    });
    let slow_shift = (right(&slow).unwrap().pose.translation.vector - palm).y;
    assert!(slow_shift < 0.02, "{slow_shift} m after 5 frames");
    session.set_hand_config(HandConfig::default());
    let moved = step_until(&mut session, |r| {
        right(r).is_some_and(|h| (h.pose.translation.vector - palm).y > 0.099)
    });
    let shift = right(&moved).unwrap().pose.translation.vector - palm;
    assert!(shift.x.abs() < 1e-3 && shift.z.abs() < 1e-3, "{shift:?}");

    // Controllers chosen: the remote's controllers drive, the hands are still tracked.
    session.set_input(InputChoice::Controllers);
    let controllers = step_until(&mut session, |r| r.driving[1] == Some(ArmInput::Controller));
    assert!(controllers.hands[1].is_some());
}

#[test]
fn auto_switches_to_the_hand_when_its_controller_is_put_down_and_back_when_picked_up() {
    let Some(_monado) = monado_remote("auto_switch") else {
        return;
    };
    let mut session = XrSession::new(&SessionConfig {
        input: InputChoice::Auto,
        ..SessionConfig::default()
    })
    .unwrap_or_else(|e| panic!("session: {e}"));
    let mut remote = RemoteDriver::connect(PATIENCE).unwrap();
    remote.set_hand(Side::Right, [0.2, 1.3, -0.4], OPEN);
    remote.send().unwrap();
    step_until(&mut session, |r| {
        r.driving == [Some(ArmInput::Controller); 2] && r.controllers_located
    });
    remote.set_controller_held(Side::Right, false);
    remote.send().unwrap();
    let down = step_until(&mut session, |r| r.driving[1] == Some(ArmInput::Hand));
    assert_eq!(
        down.driving[0],
        Some(ArmInput::Controller),
        "the left is still held"
    );
    assert!(!down.controllers_located);
    assert!(right(&down).is_some(), "the hand drives the right arm");
    remote.set_controller_held(Side::Right, true);
    remote.send().unwrap();
    step_until(&mut session, |r| r.driving[1] == Some(ArmInput::Controller));
}
