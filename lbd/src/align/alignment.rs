//! Alignment onto a reference demonstration, by DTW or between gripper events.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::dtw::{Band, Series, dtw_path};
use super::error::AlignmentError;
use super::events::{self, GripperEvents};
use super::features::{Features, HandSeenFrom};
use crate::demonstration::Demonstration;
use crate::gripper::Grip;

/// How demonstrations are brought onto a common time axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "method")]
pub enum AlignmentMethod {
    /// Dynamic time warping against the reference on the hand position and gripper (each
    /// standardised), then each reference sample takes the mean of the samples warped onto it.
    Dtw {
        /// Sakoe-Chiba band as a fraction of the longer series; `None` for no band.
        band: Band,
    },
    /// [`Self::Dtw`] on each hand's position seen from where that hand next closes or opens
    /// its gripper (after its last event, from where it ends) instead of from the base: two
    /// approaches match by how far each still has to go, wherever they started. For tasks whose
    /// approaches start from places that differ between demonstrations: in the stack, on base
    /// positions a demonstration still on its way from B to C matched another's descent onto C.
    DtwToNextEvent {
        /// As [`Self::Dtw`]'s.
        band: Band,
    },
    /// Split at every gripper event of every arm (each close and open, in the order they
    /// happen); each segment is resampled to the reference's segment length. Every demonstration
    /// has the reference's events in the reference's order.
    GripperEvents,
}

/// Demonstrations on one time axis, with what it cost to put them there.
#[derive(Clone, Debug)]
pub struct Alignment {
    /// The aligned demonstrations, each as long as the reference, in input order.
    pub demonstrations: Vec<Demonstration>,
    /// Index of the reference demonstration.
    pub reference: usize,
    /// Per demonstration: the square root of the summed squared distance (of the standardised
    /// hand position and gripper) along the alignment path; 0 for the reference.
    pub costs: Vec<f64>,
}

/// The demonstration of median length: the default reference.
pub fn median_length_reference(demos: &[Demonstration]) -> usize {
    let mut order: Vec<usize> = (0..demos.len()).collect();
    order.sort_by_key(|&i| (demos[i].len(), i));
    order
        .get(demos.len().saturating_sub(1) / 2)
        .copied()
        .unwrap_or(0)
}

/// Aligns every demonstration onto `demos[reference]` (the median-length one when `None`).
///
/// DTW keeps memory linear in each pair's lengths ([`dtw_path`]), so any length aligns; its time
/// grows with the product of the two.
pub fn align(
    demos: &[Demonstration],
    method: AlignmentMethod,
    reference: Option<usize>,
) -> Result<Alignment, AlignmentError> {
    if demos.is_empty() {
        return Err(AlignmentError::Empty);
    }
    let reference = reference.unwrap_or_else(|| median_length_reference(demos));
    let Some(reference_demo) = demos.get(reference) else {
        return Err(AlignmentError::NoSuchReference {
            reference,
            count: demos.len(),
        });
    };
    let first = demos[0].arm_count();
    if let Some(demo) = demos.iter().find(|d| d.arm_count() != first) {
        return Err(AlignmentError::MixedArms {
            name: demo.name().to_owned(),
            arms: demo.arm_count(),
            first,
        });
    }
    let seen_from = match method {
        AlignmentMethod::DtwToNextEvent { .. } => HandSeenFrom::NextEvent,
        AlignmentMethod::Dtw { .. } | AlignmentMethod::GripperEvents => HandSeenFrom::Base,
    };
    let features = Features::standardised(demos, seen_from);
    let reference_features = features.of(reference_demo);
    let plan = match method {
        AlignmentMethod::Dtw { band } | AlignmentMethod::DtwToNextEvent { band } => Plan::Dtw(band),
        AlignmentMethod::GripperEvents => {
            let events = events_of(reference_demo)?;
            let lengths = events.segment_lengths(reference_demo.len());
            Plan::Events(events, lengths)
        }
    };
    // Each demonstration aligns onto the reference alone: on every core, results in order.
    let indices: Vec<usize> = (0..demos.len()).collect();
    let results = crate::parallel::map_jobs(&indices, crate::parallel::cores(), |&index| {
        let demo = &demos[index];
        if index == reference {
            return Ok((demo.clone(), 0.0));
        }
        let (values, path_cost) = match &plan {
            Plan::Dtw(band) => {
                let (cost, path) = dtw_path(
                    Series::new(&features.of(demo), features.dim()),
                    Series::new(&reference_features, features.dim()),
                    *band,
                );
                let values = mean_onto_reference(demo.values(), &path, reference_demo.len());
                (values, Some(cost))
            }
            Plan::Events(expected, lengths) => {
                let events = events_of(demo)?;
                if events.sequence() != expected.sequence() {
                    return Err(AlignmentError::EventsDiffer {
                        name: demo.name().to_owned(),
                        found: describe(&events),
                        expected: describe(expected),
                    });
                }
                (events::resample_segments(demo, &events, lengths), None)
            }
        };
        let demo = demo
            .with_samples(reference_demo.time().to_vec(), values)
            .map_err(|source| AlignmentError::Invalid {
                name: demo.name().to_owned(),
                source,
            })?;
        // Event alignment pairs samples one to one, so its path is the diagonal.
        let cost =
            path_cost.unwrap_or_else(|| diagonal_cost(&features.of(&demo), &reference_features));
        Ok((demo, cost))
    });
    let mut aligned = Vec::with_capacity(demos.len());
    let mut costs = Vec::with_capacity(demos.len());
    for result in results {
        let (demo, cost) = result?;
        aligned.push(demo);
        costs.push(cost);
    }
    Ok(Alignment {
        demonstrations: aligned,
        reference,
        costs,
    })
}

/// What [`align`] does to each demonstration.
enum Plan {
    Dtw(Band),
    /// Resample to the reference's segment lengths, between the reference's events.
    Events(GripperEvents, Vec<usize>),
}

fn events_of(demo: &Demonstration) -> Result<GripperEvents, AlignmentError> {
    let events = GripperEvents::find(demo);
    if events.changes.is_empty() {
        return Err(AlignmentError::NoGripperEvents(demo.name().to_owned()));
    }
    Ok(events)
}

/// `events` for a message: `(arm 0 close, arm 0 open)`.
fn describe(events: &GripperEvents) -> String {
    let names: Vec<String> = events
        .changes
        .iter()
        .map(|c| {
            let action = match c.grip {
                Grip::Closed => "close",
                Grip::Open => "open",
            };
            format!("arm {} {action}", c.arm)
        })
        .collect();
    format!("({})", names.join(", "))
}

/// For each reference sample, the mean of the demonstration samples the path pairs with it.
fn mean_onto_reference(
    values: &DMatrix<f64>,
    path: &[(usize, usize)],
    reference_len: usize,
) -> DMatrix<f64> {
    let mut sums = DMatrix::zeros(reference_len, values.ncols());
    let mut counts = vec![0usize; reference_len];
    for &(i, j) in path {
        let mut row = sums.row_mut(j);
        row += values.row(i);
        counts[j] += 1;
    }
    for (j, &count) in counts.iter().enumerate() {
        // A path visits every reference sample at least once.
        let mut row = sums.row_mut(j);
        row /= count.max(1) as f64;
    }
    sums
}

/// The cost along the diagonal of two equally long feature series.
fn diagonal_cost(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::REQUIRED_COLUMNS;

    /// A grasp-like demo: x ramps while the gripper closes over the middle third.
    fn demo(name: &str, n: usize) -> Demonstration {
        let columns: Vec<String> = REQUIRED_COLUMNS.iter().map(|s| s.to_string()).collect();
        let time = (0..n).map(|i| i as f64 * 0.01).collect();
        let values = DMatrix::from_fn(n, columns.len(), |r, c| {
            let s = r as f64 / (n - 1) as f64;
            match c {
                0 => (std::f64::consts::PI * s).sin(),
                1 => s,
                3 => f64::from((n / 3..2 * n / 3).contains(&r)),
                _ => 0.0,
            }
        });
        Demonstration::new(name, columns, time, values).unwrap()
    }

    #[test]
    fn every_method_brings_every_demo_to_the_reference_length() {
        let demos = vec![demo("a", 90), demo("b", 120), demo("c", 150)];
        for method in [
            AlignmentMethod::Dtw { band: Some(0.2) },
            AlignmentMethod::DtwToNextEvent { band: Some(0.2) },
            AlignmentMethod::GripperEvents,
        ] {
            let alignment = align(&demos, method, None).unwrap();
            assert_eq!(alignment.reference, 1, "median length");
            assert_eq!(alignment.costs[1], 0.0);
            for d in &alignment.demonstrations {
                assert_eq!(d.len(), 120);
                assert_eq!(d.time(), demos[1].time());
                // The grasp lands where the reference's is, within a sample or two.
                let events: Vec<usize> = GripperEvents::find(d).samples_of(0).collect();
                assert!(events[0].abs_diff(40) <= 2, "{method:?}: {events:?}");
                assert!(events[1].abs_diff(80) <= 2, "{method:?}: {events:?}");
            }
        }
    }

    /// The stack's approach to C: 1 s along x at 10 cm up to straight over the object at
    /// `object_x`, 0.4 s down onto it, then the gripper closes.
    fn approach(name: &str, object_x: f64) -> Demonstration {
        let columns: Vec<String> = REQUIRED_COLUMNS.iter().map(|s| s.to_string()).collect();
        let n = 150;
        let time = (0..n).map(|i| i as f64 * 0.01).collect();
        let values = DMatrix::from_fn(n, columns.len(), |r, c| {
            let along = (r as f64 / 100.0).min(1.0);
            let down = ((r as f64 - 100.0) / 40.0).clamp(0.0, 1.0);
            match c {
                0 => object_x * along,
                2 => 0.1 * (1.0 - down),
                3 => f64::from(r >= 140),
                _ => 0.0,
            }
        });
        Demonstration::new(name, columns, time, values).unwrap()
    }

    #[test]
    fn seen_from_the_next_event_an_approach_matches_another_by_the_way_still_to_go() {
        let demos = [approach("reference", 0.1), approach("further", 0.2)];
        // Where the aligned `further` is at the reference's top of the descent (sample 100).
        let at_top = |method| {
            let aligned = align(&demos, method, Some(0)).unwrap();
            aligned.demonstrations[1].arm_hand_in_base(0, 100)
        };
        let seen_from_event = at_top(AlignmentMethod::DtwToNextEvent { band: None });
        assert!(
            (seen_from_event.x - 0.2).abs() < 0.005 && (seen_from_event.z - 0.1).abs() < 0.005,
            "straight over its own object: {seen_from_event}"
        );
        // Seen from the base, `further` on its way, over the reference's object, matches there.
        let seen_from_base = at_top(AlignmentMethod::Dtw { band: None });
        assert!(seen_from_base.x < 0.18, "{seen_from_base}");
    }

    #[test]
    fn events_of_both_arms_land_on_the_references() {
        use crate::synthetic::SyntheticTask;
        use crate::task::Task;
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/handover.toml");
        let synthetic = SyntheticTask {
            demonstrations: 3,
            sample_rate_hz: 20.0,
            ..SyntheticTask::handover(Task::read(&path).unwrap())
        };
        let demos = synthetic.generate().unwrap();
        let alignment = align(&demos, AlignmentMethod::GripperEvents, None).unwrap();
        let reference = GripperEvents::find(&demos[alignment.reference]);
        // Right closes, left closes, right opens, left opens: four segments' ends, both arms.
        assert_eq!(
            reference.sequence(),
            [
                (0, Grip::Closed),
                (1, Grip::Closed),
                (0, Grip::Open),
                (1, Grip::Open)
            ]
        );
        for d in &alignment.demonstrations {
            let events = GripperEvents::find(d);
            assert_eq!(events.sequence(), reference.sequence());
            for (e, r) in events.changes.iter().zip(&reference.changes) {
                assert!(e.sample.abs_diff(r.sample) <= 1, "{events:?} {reference:?}");
            }
        }
        // A demonstration whose left hand never acts does not pair with the others.
        let mut values = demos[0].values().clone();
        let left_grip = demos[0]
            .columns()
            .iter()
            .position(|c| c == "left_grip")
            .unwrap();
        values.column_mut(left_grip).fill(0.0);
        let idle = demos[0]
            .with_samples(demos[0].time().to_vec(), values)
            .unwrap();
        let e = align(
            &[idle, demos[1].clone()],
            AlignmentMethod::GripperEvents,
            Some(1),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "demonstration `1` has the gripper events (arm 0 close, arm 0 open), the reference \
             (arm 0 close, arm 1 close, arm 0 open, arm 1 open): alignment by events pairs them \
             in order"
        );
    }

    #[test]
    fn values_at_the_limit_align_at_a_finite_cost() {
        use crate::demonstration::VALUE_LIMIT;
        // The widest spread the rules allow, and a demo that barely moves: the standardised
        // features and their distances must stay finite (1e200 once overflowed them).
        let mut values = demo("a", 30).values().clone();
        for r in 0..30 {
            values[(r, 1)] = if r % 2 == 0 {
                VALUE_LIMIT
            } else {
                -VALUE_LIMIT
            };
        }
        let wild = demo("a", 30)
            .with_samples(demo("a", 30).time().to_vec(), values)
            .unwrap();
        let mut values = demo("b", 40).values().clone();
        values.column_mut(0).fill(VALUE_LIMIT);
        values.column_mut(1).fill(-VALUE_LIMIT);
        let still = demo("b", 40)
            .with_samples(demo("b", 40).time().to_vec(), values)
            .unwrap();
        for method in [
            AlignmentMethod::Dtw { band: None },
            AlignmentMethod::DtwToNextEvent { band: None },
            AlignmentMethod::GripperEvents,
        ] {
            let alignment = align(&[wild.clone(), still.clone()], method, Some(1)).unwrap();
            assert!(alignment.costs.iter().all(|c| c.is_finite()), "{method:?}");
        }
    }

    #[test]
    fn event_alignment_needs_events() {
        let mut values = demo("a", 30).values().clone();
        values.column_mut(3).fill(0.0);
        let flat = demo("a", 30)
            .with_samples(demo("a", 30).time().to_vec(), values)
            .unwrap();
        let err = align(
            &[demo("b", 30), flat],
            AlignmentMethod::GripperEvents,
            Some(0),
        );
        assert!(matches!(err, Err(AlignmentError::NoGripperEvents(name)) if name == "a"));
    }
}
