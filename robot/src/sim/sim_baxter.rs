//! The simulated Baxter: deterministic fixed-step stepping of arms, head, grippers and scene.

use crate::warn_limit::WarnLimiter;
use nalgebra::{SVector, UnitQuaternion, Vector1, Vector3};

use super::gripper::SimGripper;
use super::scene::{ObjectSupport, SceneConfig, SceneState};
use super::servo::{ServoConfig, servo_step};
use crate::{
    ARM_DOF, ArmState, Baxter, GripperCommand, HeadState, JointCommand, JointPositions,
    JointVelocities, LinkError, Pose, RobotCommand, RobotState, Side,
};

type Joints = SVector<f64, ARM_DOF>;

/// Settings of [`SimBaxter`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Arm response. Default [`ServoConfig::ARM`].
    pub arm: ServoConfig,
    /// Head response; its speed ratio is replaced by each head command's. Default
    /// [`ServoConfig::HEAD`].
    pub head: ServoConfig,
    /// Head pan speed at speed ratio 1, rad/s. The URDF gives none that is physical; default 2.0
    /// (a simulator choice).
    pub head_max_velocity: f64,
    /// Without arm commands for this long the arm holds, seconds. Default 0.2 (as Baxter).
    pub command_timeout_secs: f64,
    /// An object's centre must lie this close to the point between the finger pads to be
    /// grasped, metres. Default 0.02.
    pub grasp_tolerance_m: f64,
    /// Gravity for falling objects, m/s². Default 9.81.
    pub gravity: f64,
    /// The world. Default [`SceneConfig::default`].
    pub scene: SceneConfig,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            arm: ServoConfig::ARM,
            head: ServoConfig::HEAD,
            head_max_velocity: 2.0,
            command_timeout_secs: 0.2,
            grasp_tolerance_m: 0.02,
            gravity: 9.81,
            scene: SceneConfig::default(),
        }
    }
}

/// The point between the finger pads, in the endpoint frame: the pads' centres lie 15 mm
/// behind the fingertip frame (URDF collision geometry of the tips).
const GRASP_POINT_IN_ENDPOINT: Vector3<f64> = Vector3::new(0.0, 0.0, -0.015);

#[derive(Clone, Copy, Debug)]
struct SimArm {
    joints: Joints,
    target: Joints,
    velocities: Joints,
    last_command_secs: f64,
    gripper: SimGripper,
}

/// A Baxter in a table scene, advanced by [`SimBaxter::step`].
#[derive(Clone, Debug)]
pub struct SimBaxter {
    baxter: Baxter,
    config: SimConfig,
    time_secs: f64,
    arms: [SimArm; 2],
    head_pan: f64,
    head_target: f64,
    head_speed_ratio: f64,
    scene: SceneState,
    /// Per object: downward speed while falling, and its pose in the holding endpoint.
    fall_speed: Vec<f64>,
    held_in_endpoint: Vec<Option<Pose>>,
    /// Per object held by one gripper: the other gripper closed on it too, with the object's pose
    /// in that endpoint. When the first opens, the object stays in the second: a handover.
    also_held: Vec<Option<(Side, Pose)>>,
    /// Warnings about commands it refused or clamped, per cause.
    warnings: WarnLimiter,
}

impl SimBaxter {
    /// Baxter in its neutral posture, grippers open and uncalibrated, at time 0.
    pub fn new(baxter: Baxter, config: SimConfig) -> Self {
        let arm = |side| {
            let q = *Baxter::neutral(side).as_vector();
            SimArm {
                joints: q,
                target: q,
                velocities: Joints::zeros(),
                last_command_secs: 0.0,
                gripper: SimGripper::default(),
            }
        };
        let scene = config.scene.initial_state();
        let n = scene.objects.len();
        Self {
            baxter,
            arms: [arm(Side::Left), arm(Side::Right)],
            head_pan: 0.0,
            head_target: 0.0,
            head_speed_ratio: 1.0,
            scene,
            fall_speed: vec![0.0; n],
            held_in_endpoint: vec![None; n],
            also_held: vec![None; n],
            warnings: WarnLimiter::default(),
            config,
            time_secs: 0.0,
        }
    }

    /// The robot description it simulates.
    pub fn baxter(&self) -> &Baxter {
        &self.baxter
    }

    /// Simulated time, seconds since start.
    pub fn time_secs(&self) -> f64 {
        self.time_secs
    }

    /// Takes one command, as Baxter's controllers would; returns at once.
    ///
    /// A gripper `go` before calibration is refused with [`LinkError::GripperNotCalibrated`]
    /// after the rest of the command has been applied.
    pub fn apply(&mut self, command: &RobotCommand) -> Result<(), LinkError> {
        let mut refused = None;
        for side in Side::BOTH {
            let part = command.arm(side);
            let arm = &mut self.arms[side as usize];
            arm.last_command_secs = self.time_secs;
            let names = side.joint_names();
            arm.target = match part.joints {
                JointCommand::Hold => arm.joints,
                JointCommand::Position(q) if q.is_finite() => {
                    let clamped = self.baxter.arm(side).clamp(q.as_vector());
                    for (i, (wanted, got)) in q.as_vector().iter().zip(clamped.iter()).enumerate() {
                        if wanted != got {
                            self.warnings.warn(names[i], || {
                                format!("joint command {}: {wanted} rad is past the joint's limit; clamped to {got:.4} rad", names[i])
                            });
                        }
                    }
                    clamped
                }
                JointCommand::Position(q) => {
                    let bad = q
                        .as_vector()
                        .iter()
                        .position(|v| !v.is_finite())
                        .unwrap_or(0);
                    self.warnings.warn(&format!("{}:finite", names[bad]), || {
                        format!("joint command {}: {} is not a number; the command was refused, the arm holds", names[bad], q.as_vector()[bad])
                    });
                    arm.joints
                }
            };
            if let Some(GripperCommand { position }) = part.gripper {
                if !(0.0..=100.0).contains(&position) {
                    let field = format!("{side:?} gripper go position");
                    self.warnings.warn(&field, || {
                        if position.is_nan() {
                            format!("{field}: NaN; refused")
                        } else {
                            format!(
                                "{field}: {position} is outside 0..100; clamped to {}",
                                position.clamp(0.0, 100.0)
                            )
                        }
                    });
                }
                if position.is_nan() {
                    continue;
                }
                if !arm.gripper.go(position) {
                    refused = Some(side);
                }
            }
        }
        if let Some(head) = command.head {
            let (lo, hi) = self.baxter.head_pan_limits();
            if !head.pan.is_finite() || !head.speed_ratio.is_finite() {
                self.warnings.warn("head:finite", || {
                    format!(
                        "head pan command: target {} with speed ratio {} is not a number; refused",
                        head.pan, head.speed_ratio
                    )
                });
            } else {
                if !(lo..=hi).contains(&head.pan) {
                    self.warnings.warn("head:target", || {
                        format!(
                            "head pan command: target {} rad is outside {lo:.3}..{hi:.3}; clamped",
                            head.pan
                        )
                    });
                }
                if !(0.0..=1.0).contains(&head.speed_ratio) {
                    self.warnings.warn("head:speed_ratio", || {
                        format!(
                            "head pan command: speed ratio {} is outside 0..1; clamped",
                            head.speed_ratio
                        )
                    });
                }
                self.head_target = head.pan.clamp(lo, hi);
                self.head_speed_ratio = head.speed_ratio.clamp(0.0, 1.0);
            }
        }
        match refused {
            Some(side) => Err(LinkError::GripperNotCalibrated { side }),
            None => Ok(()),
        }
    }

    /// Calibrates one gripper (at once in the simulator); it opens.
    pub fn calibrate_gripper(&mut self, side: Side) {
        self.arms[side as usize].gripper.calibrate();
    }

    /// Advances the simulation by `dt` seconds.
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.time_secs += dt;
        for side in Side::BOTH {
            let limits = *self.baxter.arm(side).velocity_limits();
            let arm = &mut self.arms[side as usize];
            // Baxter holds an arm that has had no command for 0.2 s.
            if self.time_secs - arm.last_command_secs > self.config.command_timeout_secs {
                arm.target = arm.joints;
            }
            let next = servo_step(&arm.joints, &arm.target, &limits, &self.config.arm, dt);
            arm.velocities = (next - arm.joints) / dt;
            arm.joints = next;
            arm.gripper.step(dt);
        }
        let head = ServoConfig {
            speed_ratio: self.head_speed_ratio,
            ..self.config.head
        };
        self.head_pan = servo_step(
            &Vector1::new(self.head_pan),
            &Vector1::new(self.head_target),
            &Vector1::new(self.config.head_max_velocity),
            &head,
            dt,
        )[0];
        self.step_grasps();
        self.step_objects(dt);
    }

    fn endpoint(&self, side: Side) -> Pose {
        self.baxter
            .arm(side)
            .forward(&self.arms[side as usize].joints)
    }

    /// Closing grippers catch an object between their pads, also one the other gripper holds;
    /// opening ones let go, and an object the other gripper also holds stays in it.
    fn step_grasps(&mut self) {
        for side in Side::BOTH {
            let endpoint = self.endpoint(side);
            let gripper = &mut self.arms[side as usize].gripper;
            let holding = (0..self.scene.objects.len())
                .find(|&i| self.scene.objects[i].support == ObjectSupport::Held(side));
            let also_holding = (0..self.scene.objects.len())
                .find(|&i| self.also_held[i].is_some_and(|(s, _)| s == side));
            match (gripper.is_closing(), holding.or(also_holding)) {
                (false, Some(i)) if also_holding == Some(i) => self.also_held[i] = None,
                (false, Some(i)) => match self.also_held[i].take() {
                    Some((other, local)) => {
                        self.scene.objects[i].support = ObjectSupport::Held(other);
                        self.held_in_endpoint[i] = Some(local);
                    }
                    None => {
                        let object = &mut self.scene.objects[i];
                        let (_, _, yaw) = object.pose_in_base.rotation.euler_angles();
                        object.pose_in_base.rotation =
                            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
                        object.support = ObjectSupport::Falling;
                        self.fall_speed[i] = 0.0;
                        self.held_in_endpoint[i] = None;
                    }
                },
                (true, None) => {
                    let gap = SimGripper::gap_at(gripper.position());
                    let tolerance = self.config.grasp_tolerance_m;
                    let also_held = &self.also_held;
                    let candidate = self.scene.objects.iter().enumerate().position(|(i, o)| {
                        let local = endpoint.inverse() * o.pose_in_base;
                        let offset = local.translation.vector - GRASP_POINT_IN_ENDPOINT;
                        // Free, or held by the other gripper alone.
                        let takeable = match o.support {
                            ObjectSupport::Held(holder) => holder != side && also_held[i].is_none(),
                            _ => true,
                        };
                        offset.norm() <= tolerance
                            && width_across_fingers(&local, &o.size) <= gap + 1e-6
                            && takeable
                    });
                    if let Some(i) = candidate {
                        let local = endpoint.inverse() * self.scene.objects[i].pose_in_base;
                        let width = width_across_fingers(&local, &self.scene.objects[i].size);
                        gripper.block_at(SimGripper::position_for_gap(width));
                        if gripper.is_gripping() {
                            if matches!(self.scene.objects[i].support, ObjectSupport::Held(_)) {
                                self.also_held[i] = Some((side, local));
                            } else {
                                self.scene.objects[i].support = ObjectSupport::Held(side);
                                self.held_in_endpoint[i] = Some(local);
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }

    /// Held objects follow their gripper; released ones fall to the surface below.
    fn step_objects(&mut self, dt: f64) {
        let endpoints = Side::BOTH.map(|s| self.endpoint(s));
        for i in 0..self.scene.objects.len() {
            let support = self.scene.objects[i].support;
            match support {
                ObjectSupport::Held(side) => {
                    if let Some(local) = self.held_in_endpoint[i] {
                        self.scene.objects[i].pose_in_base = endpoints[side as usize] * local;
                    }
                }
                ObjectSupport::Falling => {
                    let p = self.scene.objects[i].pose_in_base.translation.vector;
                    let bottom = p.z - self.scene.objects[i].size.z / 2.0;
                    let (surface, lands_on) = self.scene.support_below(p.x, p.y, bottom, i);
                    self.fall_speed[i] += self.config.gravity * dt;
                    let object = &mut self.scene.objects[i];
                    let rest_z = surface + object.size.z / 2.0;
                    let z = p.z - self.fall_speed[i] * dt;
                    if z <= rest_z {
                        object.pose_in_base.translation.vector.z = rest_z;
                        object.support = lands_on;
                        self.fall_speed[i] = 0.0;
                    } else {
                        object.pose_in_base.translation.vector.z = z;
                    }
                }
                _ => {}
            }
        }
    }

    /// The robot's state now.
    pub fn state(&self) -> RobotState {
        let arm = |side: Side| {
            let a = &self.arms[side as usize];
            ArmState {
                joints: JointPositions::from_vector(a.joints),
                velocities: JointVelocities::from_vector(a.velocities),
                endpoint_in_base: self.endpoint(side),
                gripper: a.gripper.state(),
            }
        };
        RobotState {
            stamp_secs: self.time_secs,
            left: arm(Side::Left),
            right: arm(Side::Right),
            head: HeadState {
                pan: self.head_pan,
                is_turning: (self.head_target - self.head_pan).abs() > 1e-3,
            },
        }
    }

    /// Puts the object called `name` down at (x, y), standing on the surface under it (a
    /// gripper holding it lets go of it first); `false` if there is no such object.
    pub fn place_object(&mut self, name: &str, position_xy: [f64; 2]) -> bool {
        let Some(i) = self.scene.objects.iter().position(|o| o.name == name) else {
            return false;
        };
        let [x, y] = position_xy;
        let (surface, support) = self.scene.surface_below(x, y);
        let object = &mut self.scene.objects[i];
        object.pose_in_base = Pose::translation(x, y, surface + object.size.z / 2.0);
        object.support = support;
        self.fall_speed[i] = 0.0;
        self.held_in_endpoint[i] = None;
        self.also_held[i] = None;
        true
    }

    /// Moves the container to stand with its bottom's centre at (x, y) on the table; whatever lay
    /// in it falls onto what is under it now.
    pub fn place_container(&mut self, position_xy: [f64; 2]) {
        let [x, y] = position_xy;
        let bottom = &mut self.scene.container.bottom_center_in_base;
        bottom.x = x;
        bottom.y = y;
        for (i, object) in self.scene.objects.iter_mut().enumerate() {
            if object.support == ObjectSupport::Container {
                object.support = ObjectSupport::Falling;
                self.fall_speed[i] = 0.0;
            }
        }
    }

    /// The scene now.
    pub fn scene(&self) -> &SceneState {
        &self.scene
    }
}

/// The extent of a box of `size`, posed `local` in the endpoint frame, along the endpoint's y
/// axis (the direction the fingers close in).
fn width_across_fingers(local: &Pose, size: &Vector3<f64>) -> f64 {
    let y_in_object = local.rotation.inverse() * Vector3::y();
    y_in_object.abs().dot(size)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ArmCommand, ArmIk, IkConfig, IkTarget, gripper_pointing_down};

    fn sim() -> SimBaxter {
        SimBaxter::new(Baxter::embedded().unwrap(), SimConfig::default())
    }

    fn run(sim: &mut SimBaxter, command: &RobotCommand, secs: f64) {
        for _ in 0..(secs / 0.01).round() as usize {
            let _ = sim.apply(command);
            sim.step(0.01);
        }
    }

    fn right_to(
        sim: &SimBaxter,
        x: f64,
        y: f64,
        z: f64,
        gripper: Option<GripperCommand>,
    ) -> RobotCommand {
        let command = arm_to(sim, Side::Right, [x, y, z], gripper);
        RobotCommand {
            right: command,
            ..RobotCommand::HOLD
        }
    }

    /// `side`'s hand to `at`, gripper pointing down, and its gripper to `gripper`.
    fn arm_to(
        sim: &SimBaxter,
        side: Side,
        at: [f64; 3],
        gripper: Option<GripperCommand>,
    ) -> ArmCommand {
        let [x, y, z] = at;
        let mut ik = ArmIk::new(
            sim.baxter().arm(side).clone(),
            IkConfig {
                time_budget: std::time::Duration::from_secs(1),
                ..IkConfig::default()
            },
        );
        let seed = sim.state().arm(side).joints;
        let pose = Pose::from_parts(Vector3::new(x, y, z).into(), gripper_pointing_down(0.0));
        let joints = ik
            .solve(&IkTarget::Pose(pose), &seed, &seed)
            .unwrap()
            .joints;
        ArmCommand {
            joints: JointCommand::Position(joints),
            gripper,
        }
    }

    /// `command` with the right gripper moved to `gripper`.
    fn with_right_gripper(command: &RobotCommand, gripper: GripperCommand) -> RobotCommand {
        RobotCommand {
            right: ArmCommand {
                gripper: Some(gripper),
                ..command.right
            },
            ..*command
        }
    }

    /// Brings the right hand from 15 cm above object `name` down onto it and closes the
    /// gripper; the object's position before, and the command the hand is left on.
    fn grasp_from_above(sim: &mut SimBaxter, name: &str) -> (Vector3<f64>, RobotCommand) {
        let p = sim
            .scene()
            .object(name)
            .unwrap()
            .pose_in_base
            .translation
            .vector;
        let above = right_to(sim, p.x, p.y, p.z + 0.15, None);
        run(sim, &above, 3.0);
        let down = right_to(sim, p.x, p.y, p.z - 0.015, None);
        run(sim, &down, 2.0);
        let grab = with_right_gripper(&down, GripperCommand::CLOSE);
        run(sim, &grab, 0.5);
        (p, grab)
    }

    #[test]
    fn gripper_go_is_refused_until_calibrated() {
        let mut sim = sim();
        let close = RobotCommand {
            left: ArmCommand {
                gripper: Some(GripperCommand::CLOSE),
                ..ArmCommand::HOLD
            },
            ..RobotCommand::HOLD
        };
        assert_eq!(
            sim.apply(&close),
            Err(LinkError::GripperNotCalibrated { side: Side::Left })
        );
        sim.calibrate_gripper(Side::Left);
        assert_eq!(sim.apply(&close), Ok(()));
        sim.step(1.0);
        assert_eq!(sim.state().left.gripper.position, 0.0);
    }

    #[test]
    fn arm_lags_like_baxter_and_holds_without_commands() {
        let mut sim = sim();
        let mut target = Baxter::neutral(Side::Left).to_array();
        target[5] += 0.05;
        let cmd = RobotCommand {
            left: ArmCommand {
                joints: JointCommand::Position(JointPositions::from_array(target)),
                gripper: None,
            },
            ..RobotCommand::HOLD
        };
        run(&mut sim, &cmd, 0.3);
        let part = (sim.state().left.joints.to_array()[5] - 1.26) / 0.05;
        assert!(part > 0.6 && part < 0.9, "{part} of the step after 0.3 s");
        run(&mut sim, &cmd, 0.5);
        let part = (sim.state().left.joints.to_array()[5] - 1.26) / 0.05;
        assert!(part > 0.95, "{part} after 0.8 s");
        // The head reaches a small pan step in about 0.25 s.
        let look = RobotCommand {
            head: Some(crate::HeadCommand {
                pan: 0.1,
                speed_ratio: 1.0,
            }),
            ..cmd
        };
        run(&mut sim, &look, 0.2);
        assert!(sim.state().head.pan < 0.095 && sim.state().head.is_turning);
        run(&mut sim, &look, 0.06);
        assert!(sim.state().head.pan >= 0.095, "{}", sim.state().head.pan);
        // One command toward a far target, then silence: the arm stops after 0.2 s.
        target[0] = 1.0;
        let far = RobotCommand {
            left: ArmCommand {
                joints: JointCommand::Position(JointPositions::from_array(target)),
                gripper: None,
            },
            ..RobotCommand::HOLD
        };
        sim.apply(&far).unwrap();
        for _ in 0..50 {
            sim.step(0.01);
        }
        let s0 = sim.state().left.joints.to_array()[0];
        // 0.2 s at 0.3 × 1.5 rad/s at most.
        assert!(s0 > 0.0 && s0 <= 0.2 * 0.45 + 1e-9, "{s0}");
    }

    #[test]
    fn the_left_gripper_takes_an_object_the_right_holds() {
        let mut sim = sim();
        sim.calibrate_gripper(Side::Right);
        sim.calibrate_gripper(Side::Left);
        grasp_from_above(&mut sim, "cube");
        // The right hand holds it up in front of the robot; the left comes beside it, 15 mm to
        // its left: both grasp points within the tolerance of the cube's centre.
        let meet = [0.7, 0.06, 0.05];
        let right = arm_to(&sim, Side::Right, meet, Some(GripperCommand::CLOSE));
        let beside = [meet[0], meet[1] + 0.01, meet[2]];
        let both = |left: ArmCommand, right: ArmCommand| RobotCommand {
            left,
            right,
            ..RobotCommand::HOLD
        };
        run(&mut sim, &both(ArmCommand::HOLD, right), 3.0);
        // Over there by way of a point above its own side: from the neutral posture the solver
        // does not find the point in front in one go.
        let on_the_way = arm_to(&sim, Side::Left, [0.65, 0.25, 0.1], None);
        run(&mut sim, &both(on_the_way, right), 3.0);
        let left = arm_to(&sim, Side::Left, beside, Some(GripperCommand::OPEN));
        run(&mut sim, &both(left, right), 3.0);
        let support = |sim: &SimBaxter| sim.scene().object("cube").unwrap().support;
        assert_eq!(support(&sim), ObjectSupport::Held(Side::Right));
        let closed = |arm: ArmCommand| ArmCommand {
            gripper: Some(GripperCommand::CLOSE),
            ..arm
        };
        run(&mut sim, &both(closed(left), right), 0.5);
        assert!(sim.state().left.gripper.gripping, "the left holds it too");
        assert_eq!(support(&sim), ObjectSupport::Held(Side::Right));
        let opened = |arm: ArmCommand| ArmCommand {
            gripper: Some(GripperCommand::OPEN),
            ..arm
        };
        run(&mut sim, &both(closed(left), opened(right)), 0.5);
        assert_eq!(
            support(&sim),
            ObjectSupport::Held(Side::Left),
            "it stays in the left"
        );
        // It goes where the left hand goes, and falls when the left opens.
        let away = arm_to(
            &sim,
            Side::Left,
            [0.6, 0.25, 0.05],
            Some(GripperCommand::CLOSE),
        );
        run(&mut sim, &both(away, opened(right)), 3.0);
        let cube = sim
            .scene()
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .vector;
        let hand = sim.state().left.endpoint_in_base.translation.vector;
        assert!((cube - hand).norm() < 0.03, "cube {cube} hand {hand}");
        run(&mut sim, &both(opened(away), opened(right)), 2.0);
        assert_eq!(support(&sim), ObjectSupport::Table);
    }

    #[test]
    fn grasps_carries_and_drops_into_the_container_or_onto_the_table() {
        let mut sim = sim();
        sim.calibrate_gripper(Side::Right);
        let (cube, _) = grasp_from_above(&mut sim, "cube");
        assert_eq!(
            sim.scene().object("cube").unwrap().support,
            ObjectSupport::Held(Side::Right)
        );
        assert!(sim.state().right.gripper.gripping);
        assert!(
            sim.state().right.gripper.position > 40.0,
            "stopped on the 4 cm cube"
        );

        // Lift, release over the table: it falls back onto the table.
        let lift = right_to(&sim, cube.x, cube.y, cube.z + 0.15, None);
        run(&mut sim, &lift, 2.0);
        let held_z = sim
            .scene()
            .object("cube")
            .unwrap()
            .pose_in_base
            .translation
            .z;
        assert!(held_z > cube.z + 0.1);
        let release = with_right_gripper(&lift, GripperCommand::OPEN);
        run(&mut sim, &release, 1.0);
        let cube_now = sim.scene().object("cube").unwrap();
        assert_eq!(cube_now.support, ObjectSupport::Table);
        assert!((cube_now.pose_in_base.translation.z - cube.z).abs() < 1e-9);

        // Grasp again, carry over the container, release: it lands inside.
        let p = cube_now.pose_in_base.translation.vector;
        let down = right_to(&sim, p.x, p.y, p.z - 0.015, Some(GripperCommand::OPEN));
        run(&mut sim, &down, 2.0);
        let grab = with_right_gripper(&down, GripperCommand::CLOSE);
        run(&mut sim, &grab, 0.5);
        let bin = sim.scene().container.bottom_center_in_base;
        let over = right_to(&sim, bin.x, bin.y, bin.z + 0.25, None);
        run(&mut sim, &over, 3.0);
        let drop = with_right_gripper(&over, GripperCommand::OPEN);
        run(&mut sim, &drop, 1.0);
        assert!(
            sim.scene().is_in_container("cube"),
            "{:?}",
            sim.scene().object("cube")
        );
    }

    /// A simulator with 4 × 4 × 5 cm cubes `a` and `b` on the table at these places.
    fn sim_with_cubes(a_xy: [f64; 2], b_xy: [f64; 2]) -> SimBaxter {
        use crate::sim::scene::{ObjectColor, ObjectConfig, SceneConfig};
        let cube = |name: &str, position_xy| ObjectConfig {
            name: name.to_owned(),
            size: Vector3::new(0.04, 0.04, 0.05),
            position_xy,
            color: ObjectColor::Green,
        };
        let config = SimConfig {
            scene: SceneConfig {
                objects: vec![cube("a", a_xy), cube("b", b_xy)],
                ..SceneConfig::default()
            },
            ..SimConfig::default()
        };
        SimBaxter::new(Baxter::embedded().unwrap(), config)
    }

    #[test]
    fn an_object_released_over_another_lands_on_it() {
        let mut sim = sim_with_cubes([0.65, -0.2], [0.6, -0.32]);
        sim.calibrate_gripper(Side::Right);
        let b = sim.scene().object("b").unwrap().clone();
        grasp_from_above(&mut sim, "a");
        // Over b, a's bottom 2 cm above b's top; let go.
        let bp = b.pose_in_base.translation.vector;
        let over = right_to(&sim, bp.x, bp.y, b.top_z() + 0.025 + 0.02 - 0.015, None);
        run(&mut sim, &over, 3.0);
        let release = with_right_gripper(&over, GripperCommand::OPEN);
        run(&mut sim, &release, 1.0);
        let a = sim.scene().object("a").unwrap();
        assert_eq!(a.support, ObjectSupport::OnObject, "{a:?}");
        assert!((a.pose_in_base.translation.z - (b.top_z() + 0.025)).abs() < 1e-9);
        assert!(b.footprint_holds(a.pose_in_base.translation.x, a.pose_in_base.translation.y));
    }

    #[test]
    fn an_object_let_go_onto_one_in_the_box_is_in_the_box_too() {
        let mut sim = sim_with_cubes([0.65, -0.2], [0.7, -0.1]);
        let bin = sim.scene().container.bottom_center_in_base;
        assert!(sim.place_object("a", [bin.x, bin.y]));
        assert!(!sim.scene().is_in_container("b"));
        // b let go of 10 cm above a.
        assert!(sim.place_object("b", [bin.x + 0.005, bin.y]));
        let b = sim
            .scene
            .objects
            .iter_mut()
            .find(|o| o.name == "b")
            .unwrap();
        b.pose_in_base.translation.vector.z += 0.1;
        b.support = ObjectSupport::Falling;
        for _ in 0..100 {
            sim.step(0.01);
        }
        let scene = sim.scene();
        assert_eq!(scene.object("b").unwrap().support, ObjectSupport::OnObject);
        assert!(scene.is_on("b", "a"));
        assert!(scene.is_in_container("a") && scene.is_in_container("b"));
    }

    #[test]
    fn objects_and_the_box_are_put_down_by_hand() {
        let mut sim = sim();
        assert!(!sim.place_object("no such", [0.6, -0.1]));
        // Onto the table, then into the box (it stands on the box's floor).
        assert!(sim.place_object("cube", [0.7, -0.1]));
        let cube = sim.scene().object("cube").unwrap().clone();
        assert_eq!(cube.support, ObjectSupport::Table);
        assert!((cube.pose_in_base.translation.z - (-0.2 + 0.025)).abs() < 1e-12);
        let bin = sim.scene().container.bottom_center_in_base;
        assert!(sim.place_object("cube", [bin.x, bin.y]));
        assert!(sim.scene().is_in_container("cube"));
        // The box moves away from under it: the cube falls onto the table.
        sim.place_container([0.5, -0.6]);
        let moved = sim.scene().container.bottom_center_in_base;
        assert_eq!((moved.x, moved.y, moved.z), (0.5, -0.6, bin.z));
        for _ in 0..100 {
            sim.step(0.01);
        }
        let cube = sim.scene().object("cube").unwrap();
        assert_eq!(cube.support, ObjectSupport::Table);
        assert!((cube.pose_in_base.translation.z - (-0.2 + 0.025)).abs() < 1e-9);
    }
}
