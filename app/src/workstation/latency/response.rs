//! The robot's response to each command: from the command on the wire to the first robot state
//! that has covered half the way from where the joints were then to where it sent them. Half
//! way is reached by the first-order servo of an arm in 0.69 time constants after a step, and
//! later behind a moving target: what the operator sees as the arm following.

use std::collections::VecDeque;

use nalgebra::SVector;

/// A command that moves the joints less than this (radians, all joints together) tells nothing
/// of the response and is not timed.
const MIN_STEP_RAD: f64 = 1e-3;
/// A command the state has not shown half way by then is dropped (held, unreachable, or
/// overtaken by the next command), seconds.
const GIVE_UP_SECS: f64 = 2.0;
/// Commands waiting at most: two seconds of 100 Hz with room to spare.
const MAX_PENDING: usize = 512;

/// One command waiting for the state to show it.
#[derive(Clone, Copy, Debug)]
struct Waiting<const N: usize> {
    sent_secs: f64,
    from: SVector<f64, N>,
    step: SVector<f64, N>,
}

/// The commands of one joint group (an arm, the head) waiting for the state to show them.
#[derive(Clone, Debug, Default)]
pub(in crate::workstation) struct ResponseMeter<const N: usize> {
    waiting: VecDeque<Waiting<N>>,
}

impl<const N: usize> ResponseMeter<N> {
    /// A command to `to` went on the wire at `sent_secs` while the joints were at `from`.
    pub(in crate::workstation) fn sent(
        &mut self,
        sent_secs: f64,
        from: &SVector<f64, N>,
        to: &SVector<f64, N>,
    ) {
        let step = to - from;
        if step.norm() < MIN_STEP_RAD || step.norm().is_nan() || !sent_secs.is_finite() {
            return;
        }
        if self.waiting.len() == MAX_PENDING {
            self.waiting.pop_front();
        }
        self.waiting.push_back(Waiting {
            sent_secs,
            from: *from,
            step,
        });
    }

    /// The joints are at `joints` at `now_secs`: the response time of each command this state
    /// shows half way, oldest first.
    pub(in crate::workstation) fn observed(
        &mut self,
        now_secs: f64,
        joints: &SVector<f64, N>,
    ) -> Vec<f64> {
        let mut shown = Vec::new();
        self.waiting.retain(|w| {
            let waited = now_secs - w.sent_secs;
            if waited > GIVE_UP_SECS {
                return false;
            }
            let covered = (joints - w.from).dot(&w.step) / w.step.norm_squared();
            if waited > 0.0 && covered >= 0.5 {
                shown.push(waited);
                return false;
            }
            true
        });
        shown
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn a_first_order_response_to_a_step_is_timed_at_its_half_way_point() {
        let tau = 0.2;
        let dt = 0.001;
        let mut meter = ResponseMeter::<1>::default();
        let target = Vector1::new(0.5);
        let mut q = Vector1::new(0.0);
        meter.sent(0.0, &q, &target);
        let mut times = Vec::new();
        for i in 1..1000 {
            q += (target - q) * (dt / tau);
            times.extend(meter.observed(f64::from(i) * dt, &q));
        }
        assert_eq!(times.len(), 1);
        let half_way = tau * std::f64::consts::LN_2;
        assert!((times[0] - half_way).abs() < 2.0 * dt, "{times:?}");
    }

    #[test]
    fn no_motion_and_a_held_arm_give_no_figure() {
        let mut meter = ResponseMeter::<1>::default();
        let here = Vector1::new(0.3);
        meter.sent(0.0, &here, &here);
        meter.sent(0.0, &here, &Vector1::new(1.0));
        for i in 1..300 {
            assert!(meter.observed(f64::from(i) * 0.01, &here).is_empty());
        }
        assert!(meter.waiting.is_empty(), "given up after 2 s");
    }
}
