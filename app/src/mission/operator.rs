//! The scripted operator of the headless mission: a person's variation drawn from a seed (tempo,
//! path, pauses, aim, tremor) on the library's [`ScriptedOperator`], and its frames handed to the
//! session through the headset's path ([`Session::teleoperate`], [`Session::operator_frame`]) on
//! the session's clock.

use std::time::{Duration, Instant};

use crate::workstation::{Activity, Session, SessionError};
use embody_robot::{
    BothHands, GrabAndPlace, Handover, OperatorAction, OperatorFrame, Pose, ScriptedOperator, Side,
    SleeperRole, Stack, TeleopConfig, TremorComponent,
};
use nalgebra::{Point3, Vector3};
use rand::Rng;

/// The headset's frame period: 90 Hz, as the XR loop.
const FRAME_PERIOD_SECS: f64 = 1.0 / 90.0;

/// Where the operator's head is in the stage frame (standing, 1.6 m), and where its right hand
/// rests before it squeezes the grip (the left rests mirrored, at -x).
const HEAD_IN_STAGE: [f64; 3] = [0.0, 1.6, 0.0];
const HAND_AT_REST_IN_STAGE: [f64; 3] = [0.25, 1.2, -0.35];

/// Where the operator brings the right endpoint between tasks (above the table, between the
/// objects and the box, gripper pointing down), base frame; the left's is mirrored, at +y.
pub const READY_IN_BASE: [f64; 3] = [0.62, -0.30, 0.05];

/// What the operator's hands do, each its own actions; a hand with none rests.
#[derive(Clone, Debug, Default)]
pub struct HandActions {
    /// The right hand's.
    pub right: Vec<OperatorAction>,
    /// The left hand's.
    pub left: Vec<OperatorAction>,
}

impl HandActions {
    /// The actions of the hand on `side`, mutable.
    pub fn of_mut(&mut self, side: Side) -> &mut Vec<OperatorAction> {
        match side {
            Side::Right => &mut self.right,
            Side::Left => &mut self.left,
        }
    }
}

impl From<Vec<OperatorAction>> for HandActions {
    /// The right hand does `right`, the left rests.
    fn from(right: Vec<OperatorAction>) -> Self {
        Self {
            right,
            left: Vec::new(),
        }
    }
}

/// Longest wait for the session to take up or end an activity, wall time.
const ACTIVITY_WAIT: Duration = Duration::from_secs(10);

/// One person's way of doing the task this time.
#[derive(Clone, Debug)]
pub struct HumanStyle {
    /// Multiplies every motion's duration: below 1 quicker.
    pub tempo: f64,
    /// The hand's tremor.
    pub tremor: Vec<TremorComponent>,
}

impl HumanStyle {
    /// A style drawn from `rng`: tempo 0.8 to 1.25, tremor of three sines at 8 to 12 Hz of up to
    /// 0.6 mm each per axis (about a millimetre together, physiological tremor's size).
    pub fn draw(rng: &mut impl Rng) -> Self {
        let tremor = (0..3)
            .map(|_| TremorComponent {
                amplitude_m: Vector3::from_fn(|_, _| rng.random_range(0.0..0.0006)),
                frequency_hz: rng.random_range(8.0..12.0),
                phase_rad: rng.random_range(0.0..std::f64::consts::TAU),
            })
            .collect();
        Self {
            tempo: rng.random_range(0.8..1.25),
            tremor,
        }
    }

    /// The grab-and-place of `object` into the box at `box_bottom` as this person does it now:
    /// each duration scaled by the tempo and varied by ±15 %, pauses of their own, the paths
    /// bowed by up to 3 cm, the grasp aimed within about 4 mm, a look and a correction before
    /// closing.
    pub fn grab_and_place(
        &self,
        rng: &mut impl Rng,
        object: Point3<f64>,
        box_bottom: Point3<f64>,
    ) -> GrabAndPlace {
        let mut secs = |nominal: f64| nominal * self.tempo * rng.random_range(0.85..1.15);
        let approach_secs = secs(2.5);
        let descend_secs = secs(1.3);
        let lift_secs = secs(1.1);
        let carry_secs = secs(2.2);
        let mut bow = |m: f64| {
            Vector3::new(
                rng.random_range(-m..m),
                rng.random_range(-m..m),
                rng.random_range(0.0..m),
            )
        };
        let approach_bow_m = bow(0.03);
        let carry_bow_m = bow(0.03);
        GrabAndPlace {
            aim_error_m: Vector3::new(
                rng.random_range(-0.003..0.003),
                rng.random_range(-0.003..0.003),
                rng.random_range(-0.002..0.002),
            ),
            start_pause_secs: rng.random_range(0.2..0.7),
            point_down: true,
            approach_secs,
            approach_bow_m,
            approach_height_m: rng.random_range(0.12..0.17),
            over_object_pause_secs: rng.random_range(0.3..0.9),
            descend_secs,
            settle_secs: rng.random_range(0.5..0.9),
            correct_secs: rng.random_range(0.4..0.7),
            close_wait_secs: rng.random_range(0.7..1.0),
            lift_secs,
            lift_height_m: rng.random_range(0.17..0.23),
            carry_secs,
            carry_bow_m,
            release_height_m: rng.random_range(0.185..0.215),
            over_box_pause_secs: rng.random_range(0.3..0.8),
            end_pause_secs: rng.random_range(1.5..2.0),
            ..GrabAndPlace::plain(object, box_bottom)
        }
    }

    /// One placement of a stack as this person does it now: the grab-and-place of the object
    /// centred at `object`, `height_m` tall, onto the top face centred at `top`, let go of 6 to
    /// 14 mm above it (it drops that far; the stack operator's [`Stack::RELEASE_GAP_M`] is 10),
    /// then drawn straight up clear of it ([`Stack::retreat_m`]).
    ///
    /// [`Stack::RELEASE_GAP_M`]: embody_robot::Stack::RELEASE_GAP_M
    /// [`Stack::retreat_m`]: embody_robot::Stack::retreat_m
    pub fn place_onto(
        &self,
        rng: &mut impl Rng,
        object: Point3<f64>,
        height_m: f64,
        top: Point3<f64>,
    ) -> GrabAndPlace {
        // The endpoint holds the object `GRASP_BELOW_CENTRE_M` below its centre.
        let release_height_m =
            rng.random_range(0.006..0.014) + height_m / 2.0 - GrabAndPlace::GRASP_BELOW_CENTRE_M;
        GrabAndPlace {
            release_height_m,
            retreat_m: Stack::retreat_m(height_m),
            ..self.grab_and_place(rng, object, top)
        }
    }

    /// The handover of `object` from the right hand to the left at `meet` (where the right
    /// holds the object's centre), then into the box at `box_bottom`, as this person does it
    /// now: each hand's pick and place varied as [`Self::grab_and_place`]; the left comes down
    /// to the held object from only 4 to 6 cm above it, since higher up, past the midline, its
    /// gripper cannot point down.
    pub fn handover(
        &self,
        rng: &mut impl Rng,
        object: Point3<f64>,
        meet: Point3<f64>,
        box_bottom: Point3<f64>,
    ) -> Handover {
        let plain = Handover::plain(object, meet, box_bottom);
        let right = self.grab_and_place(rng, object, meet);
        let left = GrabAndPlace {
            approach_height_m: rng.random_range(0.04..0.06),
            ..self.grab_and_place(rng, plain.left.object, box_bottom)
        };
        Handover {
            right,
            left,
            ..plain
        }
    }

    /// The `side` hand back to within `spread_m` (each axis) of its ready spot, not part of a
    /// demonstration: engage, open the gripper if it is closed, up first if low, over to the
    /// spot, gripper pointing down.
    pub fn return_to_ready(
        &self,
        rng: &mut impl Rng,
        side: Side,
        endpoint: Point3<f64>,
        gripper_closed: bool,
        spread_m: f64,
    ) -> Vec<OperatorAction> {
        let spread = spread_m.abs();
        let [x, y, z] = READY_IN_BASE;
        let ready = match side {
            Side::Right => Point3::new(x, y, z),
            Side::Left => Point3::new(x, -y, z),
        } + Vector3::from_fn(|_, _| {
            if spread > 0.0 {
                rng.random_range(-spread..spread)
            } else {
                0.0
            }
        });
        let mut actions = vec![OperatorAction::Engage];
        if gripper_closed {
            actions.extend([
                OperatorAction::PullTrigger,
                OperatorAction::ReleaseTrigger,
                OperatorAction::Hold { secs: 0.5 },
            ]);
        }
        if endpoint.z < ready.z - 0.05 {
            actions.push(OperatorAction::Reach {
                endpoint_in_base: Point3::new(endpoint.x, endpoint.y, ready.z),
                secs: 1.0 * self.tempo,
                bow_m: Vector3::zeros(),
            });
        }
        actions.extend([
            OperatorAction::Reach {
                endpoint_in_base: ready,
                secs: 2.0 * self.tempo,
                bow_m: Vector3::zeros(),
            },
            OperatorAction::ClickTouchpad,
            OperatorAction::Hold { secs: 1.0 },
        ]);
        actions
    }
}

/// Teleoperates `session` with a fresh operator doing `actions` (their hand at rest, nothing
/// pressed, as a person picking up the controller), frame after frame at 90 Hz on the session's
/// clock, until the last action is done; then teleoperation stops and the arms hold. A
/// teleoperation stopped meanwhile ([`Session::stop`]) ends it with [`SessionError::Stopped`].
pub fn perform(
    session: &Session,
    style: &HumanStyle,
    actions: impl Into<HandActions>,
) -> Result<(), SessionError> {
    perform_watched(session, style, actions, &mut |_| {})
}

/// [`perform`], with `watch` shown each frame (on the session's clock) as it is handed over.
pub fn perform_watched(
    session: &Session,
    style: &HumanStyle,
    actions: impl Into<HandActions>,
    watch: &mut dyn FnMut(&OperatorFrame),
) -> Result<(), SessionError> {
    let scale = TeleopConfig::for_baxter(session.baxter()).scale;
    let actions = actions.into();
    let hand = |side: Side, actions: Vec<OperatorAction>| {
        let [x, y, z] = HAND_AT_REST_IN_STAGE;
        let x = match side {
            Side::Right => x,
            Side::Left => -x,
        };
        ScriptedOperator::new(
            side,
            scale,
            Pose::translation(HEAD_IN_STAGE[0], HEAD_IN_STAGE[1], HEAD_IN_STAGE[2]),
            Pose::translation(x, y, z),
            actions,
        )
        .with_tremor(style.tremor.clone())
    };
    let mut operator = BothHands {
        right: hand(Side::Right, actions.right),
        left: hand(Side::Left, actions.left),
    };
    // On the clock before teleoperation starts, so that on a lockstep clock no time passes
    // before the first frame, however long the control thread takes to start: the run is the
    // same every time.
    let mut sleeper = session.clock().sleeper(SleeperRole::Drives);
    session.teleoperate(embody_robot::MappingMode::Relative)?;
    // A stop already asked for (the panel's Stop between demonstrations) ends it at once, too
    // soon for the wait to see it teleoperating: then it is no longer busy.
    wait_until(session, "teleoperation to start", |s| {
        matches!(s.status().activity, Activity::Teleoperating(_)) || !s.is_busy()
    })?;
    let mut t = session.clock().now_secs();
    loop {
        // Teleoperation was stopped under the operator (the panel's Stop): it is done.
        if !session.is_busy() {
            return Err(SessionError::Stopped {
                what: "the scripted operator",
            });
        }
        let state = session.wait_for_state(ACTIVITY_WAIT)?;
        let Some(frame) = operator.frame(t, &state) else {
            break;
        };
        watch(&frame);
        session.operator_frame(frame);
        t += FRAME_PERIOD_SECS;
        sleeper.sleep_until(t);
    }
    // Stop first: the control thread then ends at its next cycle, whatever the wall clock.
    session.stop_activity();
    drop(sleeper);
    wait_until(session, "teleoperation to end", |s| !s.is_busy())
}

/// Waits, on the wall clock, until `done` holds.
fn wait_until(
    session: &Session,
    what: &str,
    done: impl Fn(&Session) -> bool,
) -> Result<(), SessionError> {
    let start = Instant::now();
    while !done(session) {
        if start.elapsed() > ACTIVITY_WAIT {
            return Err(SessionError::Request(format!(
                "waited {} s for {what}",
                ACTIVITY_WAIT.as_secs()
            )));
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    Ok(())
}
