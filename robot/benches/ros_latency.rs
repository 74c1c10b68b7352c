//! Latency from an `OperatorFrame` entering the teleop path to its `JointCommand` arriving on a
//! subscriber over loopback TCPROS (so "leaving on the wire" plus the loopback hop and a
//! decode: an upper bound), p50 and p99 over 10k frames (the reference over 1k), against a real roscore and
//! `embody sim`'s node.
//!
//! Two paths in the same run:
//! - Embody: mapping -> the command loop (Embody's IK, safety, `RosLink::send`, published at
//!   once).
//! - Reference, the thesis's structure: mapping -> Baxter's IK service over ROS (answered by
//!   the sim node with the same solver) -> the command loop (safety, `RosLink::send`).
//!
//! `cargo bench -p embody-robot --features ros --bench ros_latency [-- FRAMES]`

#![allow(clippy::unwrap_used, clippy::expect_used)] // A benchmark: set-up failures should stop it.

#[path = "../tests/util/mod.rs"]
mod util;

use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use embody_robot::ros::msg::baxter_core_msgs::JointCommand;
use embody_robot::ros::{RosConfig, RosLink, RosLinkConfig, SimNode, SimNodeConfig};
use embody_robot::{
    ArmGoal, Baxter, CommandLoop, CommandLoopConfig, Connection, Goal, Hand,
    JointCommand as Joints, MappingMode, OperatorFrame, Pose, RobotIkService, RobotLink, Side,
    SimBaxter, SimConfig, SimLink, TeleopConfig, TeleopMapping, Teleoperator,
};

/// Received joint commands with their arrival times.
type Arrivals = mpsc::Receiver<(Instant, Vec<f64>)>;

fn listen(uri: &str) -> (tokio::runtime::Runtime, Arrivals) {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .unwrap();
    let (tx, rx) = mpsc::channel();
    let uri = uri.to_owned();
    runtime.spawn(async move {
        let node = roslibrust::ros1::NodeHandle::new(&uri, "/latency_listener")
            .await
            .unwrap();
        let mut sub = node
            .subscribe::<JointCommand>("/robot/limb/right/joint_command", 100)
            .await
            .unwrap();
        while let Some(Ok(msg)) = sub.next().await {
            if tx.send((Instant::now(), msg.command)).is_err() {
                break;
            }
        }
        drop(node);
    });
    (runtime, rx)
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i]
}

fn frame(t: f64, i: usize) -> OperatorFrame {
    // A hand tracing a small circle: every frame a new target.
    let a = i as f64 * 0.05;
    OperatorFrame {
        t,
        head: Pose::translation(0.0, 1.6, 0.0),
        left: None,
        right: Some(Hand {
            pose: Pose::translation(0.25 + 0.03 * a.cos(), 1.2 + 0.03 * a.sin(), -0.35),
            grip: 1.0,
            trigger: 0.0,
            touchpad: false,
            menu: false,
        }),
    }
}

/// Waits for the first arrival equal to `sent` (older messages are the previous frame's
/// repeats) and returns its latency from `t0`.
fn arrival(rx: &Arrivals, sent: &[f64], t0: Instant) -> Option<Duration> {
    let deadline = t0 + Duration::from_secs(2);
    loop {
        let (at, command) = rx
            .recv_timeout(deadline.saturating_duration_since(Instant::now()))
            .ok()?;
        if command == sent {
            return Some(at.duration_since(t0));
        }
    }
}

fn main() {
    let frames: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(10_000);
    let Some(core) = util::Roscore::start() else {
        return;
    };
    let baxter = Baxter::embedded().unwrap();
    let sim = SimLink::new(SimBaxter::new(baxter.clone(), SimConfig::default()));
    let node = SimNode::spawn(
        sim,
        None,
        SimNodeConfig {
            ros: RosConfig::with_master(&core.uri(), "/embody_sim"),
            ..SimNodeConfig::default()
        },
    )
    .unwrap();
    let link_config = RosLinkConfig {
        ros: RosConfig::with_master(&core.uri(), "/embody"),
        ..RosLinkConfig::default()
    };
    let period = link_config.stream_period;
    let link = RosLink::connect(link_config).unwrap();
    let (_listener, rx) = listen(&core.uri());
    util::wait_for(Duration::from_secs(15), || {
        (link.connection() == Connection::Connected
            && node.connection() == Connection::Connected
            && link.latest_state().is_some())
        .then_some(())
    })
    .expect("nodes up");
    std::thread::sleep(Duration::from_secs(1)); // the listener connects to the publisher

    let config = TeleopConfig {
        mode: MappingMode::Relative,
        ..TeleopConfig::for_baxter(&baxter)
    };
    let loop_config = CommandLoopConfig::default();
    let start = Instant::now();
    let link = Arc::new(link);

    for reference in [false, true] {
        let mut teleop = Teleoperator::new(&baxter, config, loop_config.workspace);
        let mut mapping = TeleopMapping::new(&baxter, config);
        let mut command_loop = CommandLoop::new(link.clone(), &baxter, loop_config);
        // The reference takes tens of milliseconds a frame: a tenth of the frames.
        let frames = if reference {
            frames.div_ceil(10)
        } else {
            frames
        };
        let mut latencies = Vec::with_capacity(frames);
        let mut lost = 0;
        let warm_up = 200;
        for i in 0..frames + warm_up {
            let state = link.latest_state().unwrap();
            let t = start.elapsed().as_secs_f64();
            let frame = frame(t, i);
            let t0 = Instant::now();
            let goal = if reference {
                let targets = mapping.map(&frame, &state);
                let mut goal = Goal::hold(t);
                if let Some(solution) = targets.arms[Side::Right as usize]
                    .endpoint_in_base
                    .and_then(|pose| {
                        link.solve_ik_on_robot(Side::Right, &pose, &state.right.joints)
                            .ok()
                    })
                {
                    *goal.arm_mut(Side::Right) = ArmGoal::Joints(solution.joints);
                }
                goal
            } else {
                teleop.step(&frame, &state).goal
            };
            let report = command_loop.cycle(Some(&goal), t);
            assert_eq!(report.link_error, None);
            let Some(Joints::Position(q)) = report.sent.map(|c| c.right.joints) else {
                continue;
            };
            match arrival(&rx, &q.to_array(), t0) {
                Some(latency) if i >= warm_up => latencies.push(latency),
                Some(_) => {}
                None => lost += 1,
            }
            // Frames come at the command loop's pace: the link publishes at most one command per
            // stream period, so a faster caller's commands would wait for its next tick.
            if let Some(rest) = (t0 + period).checked_duration_since(Instant::now()) {
                std::thread::sleep(rest);
            }
        }
        latencies.sort();
        let name = if reference {
            "reference (Baxter's IK service over ROS)"
        } else {
            "embody (in-process IK)"
        };
        println!(
            "{name}: {} frames, p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms, lost {lost}",
            latencies.len(),
            percentile(&latencies, 0.5).as_secs_f64() * 1e3,
            percentile(&latencies, 0.99).as_secs_f64() * 1e3,
            latencies.last().unwrap().as_secs_f64() * 1e3,
        );
    }
}
