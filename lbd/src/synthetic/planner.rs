//! The nominal motion of every arm of one demonstration: minimum-jerk segments, event after event.

use nalgebra::{Point3, Vector3};

use super::generator::SyntheticTask;

/// Seconds of the descent from over a place onto it.
const DESCENT_S: f64 = 1.5;
/// Seconds the hand waits at a place while its gripper closes or opens.
const ACTION_S: f64 = 1.0;
/// Seconds of the rise back over the place.
const RISE_S: f64 = 1.5;

/// One minimum-jerk segment of an arm's nominal motion.
#[derive(Clone, Copy, Debug)]
pub(super) struct Segment {
    pub(super) to: Point3<f64>,
    /// The hand's turn from pointing down at its end, radians.
    pub(super) yaw: f64,
    pub(super) samples: usize,
    pub(super) grip: f64,
    /// Whether it bulges sideways (the transfers do).
    pub(super) bulges: bool,
}

/// An arm while its motion is planned.
struct ArmPlan {
    segments: Vec<Segment>,
    at: Point3<f64>,
    /// The hand's turn from pointing down where it is, radians.
    yaw: f64,
    grip: f64,
    /// Samples planned so far.
    clock: usize,
    /// Its next event (an index among its own).
    next: usize,
    /// At the place of its next event.
    arrived: bool,
    /// Waits there, after acting, until the event of this index in the order is done.
    rise_after: Option<usize>,
}

/// Plans every arm's segments for one demonstration, in samples.
pub(super) struct Planner<'a> {
    settings: &'a SyntheticTask,
    /// Per event (arm after arm): its frame and its place.
    events: Vec<(usize, Point3<f64>)>,
    /// Index of each arm's first event among `events`.
    first_event: Vec<usize>,
    /// The demonstration's speed factor: durations divide by it.
    speed: f64,
    /// Seconds per sample.
    dt: f64,
    arms: Vec<ArmPlan>,
}

impl<'a> Planner<'a> {
    pub(super) fn new(
        settings: &'a SyntheticTask,
        starts: &[Point3<f64>],
        frames: &[Point3<f64>],
        speed: f64,
        dt: f64,
    ) -> Self {
        let task = &settings.task;
        let mut events = Vec::with_capacity(task.event_count());
        let mut first_event = Vec::with_capacity(task.arms().len());
        for a in 0..task.arms().len() {
            first_event.push(events.len());
            for frame in task.event_frames(a) {
                let offset = settings.event_offsets_m[events.len()];
                events.push((frame, frames[frame] + offset));
            }
        }
        let arms = starts
            .iter()
            .map(|&at| ArmPlan {
                segments: Vec::new(),
                at,
                yaw: 0.0,
                grip: 0.0,
                clock: 0,
                next: 0,
                arrived: false,
                rise_after: None,
            })
            .collect();
        Self {
            settings,
            events,
            first_event,
            speed,
            dt,
            arms,
        }
    }

    /// Index among `events` of arm `a`'s next event, if it has one.
    fn next_event(&self, a: usize) -> Option<usize> {
        let arm = &self.arms[a];
        let count = self.settings.task.arms()[a].events.len();
        (arm.next < count).then(|| self.first_event[a] + arm.next)
    }

    fn push(&mut self, a: usize, to: Point3<f64>, seconds: f64, grip: f64, bulges: bool) {
        let samples = ((seconds / self.speed) / self.dt).round().max(1.0) as usize;
        let arm = &mut self.arms[a];
        arm.segments.push(Segment {
            to,
            yaw: arm.yaw,
            samples,
            grip,
            bulges,
        });
        arm.clock += samples;
        arm.at = to;
        arm.grip = grip;
    }

    fn rise(&mut self, a: usize) {
        let over = self.arms[a].at + Vector3::z() * self.settings.approach_height_m;
        let grip = self.arms[a].grip;
        self.push(a, over, RISE_S, grip, false);
    }

    /// Arm `a` goes over the place of its next event and down onto it.
    fn approach(&mut self, a: usize) {
        let Some(e) = self.next_event(a) else {
            return;
        };
        if self.arms[a].rise_after.take().is_some() {
            self.rise(a);
        }
        let place = self.events[e].1;
        let up = Vector3::z() * self.settings.approach_height_m;
        let grip = self.arms[a].grip;
        self.arms[a].yaw = self.settings.event_yaws_rad.get(e).copied().unwrap_or(0.0);
        self.push(a, place + up, self.settings.transfer_s[e], grip, true);
        self.push(a, place, DESCENT_S, grip, false);
        if self.settings.settle_s > 0.0 {
            self.push(a, place, self.settings.settle_s, grip, false);
        }
        self.arms[a].arrived = true;
    }

    /// Every arm holds still until the one furthest on.
    fn sync(&mut self) {
        let now = self.arms.iter().map(|a| a.clock).max().unwrap_or(0);
        for arm in &mut self.arms {
            if arm.clock < now {
                arm.segments.push(Segment {
                    to: arm.at,
                    yaw: arm.yaw,
                    samples: now - arm.clock,
                    grip: arm.grip,
                    bulges: false,
                });
                arm.clock = now;
            }
        }
    }

    /// Every arm's segments for the events in `order` (for each, its arm).
    pub(super) fn plan(mut self, order: &[usize]) -> Vec<Vec<Segment>> {
        let task = &self.settings.task;
        for (g, &a) in order.iter().enumerate() {
            let Some(e) = self.next_event(a) else {
                continue;
            };
            let frame = self.events[e].0;
            self.sync();
            // Arms whose next event is at the same frame go there first.
            for b in (0..self.arms.len()).filter(|&b| b != a) {
                let there = self
                    .next_event(b)
                    .is_some_and(|eb| self.events[eb].0 == frame);
                if there && !self.arms[b].arrived {
                    self.approach(b);
                    self.sync();
                }
            }
            if !self.arms[a].arrived {
                self.approach(a);
            }
            self.sync();
            let own = e - self.first_event[a];
            let result = task.arms()[a].events[own].grip.result().as_value();
            let place = self.arms[a].at;
            self.push(a, place, ACTION_S, result, false);
            self.arms[a].arrived = false;
            self.arms[a].next += 1;
            // An arm waiting on this event holds still until it is done, then rises.
            let waiting: Vec<usize> = (0..self.arms.len())
                .filter(|&b| self.arms[b].rise_after == Some(g))
                .collect();
            if !waiting.is_empty() {
                self.sync();
            }
            for b in waiting {
                self.arms[b].rise_after = None;
                self.rise(b);
            }
            let handed_on = order.get(g + 1).is_some_and(|&b| {
                b != a
                    && self
                        .next_event(b)
                        .is_some_and(|eb| self.events[eb].0 == frame)
            });
            if handed_on {
                self.arms[a].rise_after = Some(g + 1);
            } else if self.next_event(a).is_some() || self.settings.rise_after_last {
                self.rise(a);
            }
        }
        for a in 0..self.arms.len() {
            if self.arms[a].rise_after.take().is_some() {
                self.rise(a);
            }
        }
        self.sync();
        self.arms.into_iter().map(|a| a.segments).collect()
    }
}
