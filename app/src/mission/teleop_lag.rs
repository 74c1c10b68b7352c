//! Teleoperation's responsiveness: the scripted operator does the task once through the
//! headset's path while every frame's input (the right arm's endpoint target the mapping made
//! of the hand, the head's yaw) and the robot's state (the endpoint, the head's pan) are kept;
//! the lag of each is the shift that brings the robot's curve closest to the input's (the
//! panel's estimator, [`crate::lag`]).

use std::fmt::Write as _;

use embody_robot::{Side, head_yaw};
use plotters::prelude::*;
use serde::Serialize;

use super::demo::{self, DemoError, DemoSettings};
use super::operator::{self, HumanStyle};
use super::plots::{DEMO_COLOR, FAILURE_COLOR, bounds, err, legend, titled_canvas};
use super::regression_plots::TALL;
use super::trial_session::TrialSession;
use crate::lag::lag_secs;
use crate::workstation::Activity;

/// The longest lag looked for, seconds (the panel's too).
pub const MAX_LAG_SECS: f64 = 1.0;

/// One operator frame and the robot as it was when the frame was handed over.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TeleopSample {
    /// The session's clock, seconds.
    pub t: f64,
    /// The right arm's endpoint target, base frame, while it streams.
    pub target: Option<[f64; 3]>,
    /// The right arm's endpoint, base frame.
    pub endpoint: [f64; 3],
    /// The headset's yaw, radians (what the head's pan follows).
    pub head_input_rad: f64,
    /// The head's pan, radians.
    pub head_pan_rad: f64,
}

/// What the run measured.
#[derive(Clone, Debug, Serialize)]
pub struct TeleopLag {
    /// Every frame.
    #[serde(skip)]
    pub samples: Vec<TeleopSample>,
    /// Frames handed over.
    pub frames: usize,
    /// The right endpoint's lag behind its target on x, y and z, seconds; `None` where the
    /// input barely moved.
    pub arm_lag_secs: [Option<f64>; 3],
    /// The head pan's lag behind the headset's yaw, seconds.
    pub head_lag_secs: Option<f64>,
}

/// The task of `settings` done once by the scripted operator (seed `settings.seed`, the
/// objects placed as its demonstrations' were), not recorded, on a session of its own.
pub fn run(settings: &DemoSettings) -> Result<TeleopLag, DemoError> {
    let mut trials_on = TrialSession::start(
        settings.sim_choice(),
        &settings.task,
        settings.seed.wrapping_add(4),
        0.02,
    )?;
    let spots = trials_on.draw(&settings.placing)?;
    let TrialSession {
        session,
        stage,
        mut rng,
        ..
    } = trials_on;
    let box_bottom = demo::put_box_down(&session, None, &mut rng)?;
    let frames = stage.put_down(&session, &spots, box_bottom, &mut rng)?;
    let style = HumanStyle::draw(&mut rng);
    let actions = stage.operator_actions(&style, &mut rng, &frames);
    let mut samples = Vec::new();
    operator::perform_watched(&session, &style, actions, &mut |frame| {
        let status = session.status();
        let Some(state) = &status.state else { return };
        let target = match &status.activity {
            Activity::Teleoperating(teleop) => teleop.targets[Side::Right as usize],
            _ => None,
        };
        samples.push(TeleopSample {
            t: frame.t,
            target: target.map(Into::into),
            endpoint: state.right.endpoint_in_base.translation.vector.into(),
            head_input_rad: head_yaw(&frame.head),
            head_pan_rad: state.head.pan,
        });
    })?;
    Ok(measure(samples))
}

/// The lags of `samples`.
pub fn measure(samples: Vec<TeleopSample>) -> TeleopLag {
    let (input, output) = arm_series(&samples);
    let arm_lag_secs = std::array::from_fn(|a| lag_secs(&input[a], &output[a], MAX_LAG_SECS));
    let (head_input, head_pan) = head_series(&samples);
    TeleopLag {
        frames: samples.len(),
        arm_lag_secs,
        head_lag_secs: lag_secs(&head_input, &head_pan, MAX_LAG_SECS),
        samples,
    }
}

type Series = Vec<[f64; 2]>;

/// Per axis: the target while the arm streams, and the endpoint over the same frames.
fn arm_series(samples: &[TeleopSample]) -> ([Series; 3], [Series; 3]) {
    let streaming: Vec<(f64, [f64; 3], [f64; 3])> = samples
        .iter()
        .filter_map(|s| Some((s.t, s.target?, s.endpoint)))
        .collect();
    (
        std::array::from_fn(|a| streaming.iter().map(|s| [s.0, s.1[a]]).collect()),
        std::array::from_fn(|a| streaming.iter().map(|s| [s.0, s.2[a]]).collect()),
    )
}

fn head_series(samples: &[TeleopSample]) -> (Series, Series) {
    (
        samples.iter().map(|s| [s.t, s.head_input_rad]).collect(),
        samples.iter().map(|s| [s.t, s.head_pan_rad]).collect(),
    )
}

fn lag_text(lag: Option<f64>) -> String {
    lag.map_or("input barely moved".to_owned(), |l| {
        format!("{:.0} ms", l * 1e3)
    })
}

/// The section of the report.
pub fn markdown(found: &TeleopLag, md: &mut String) {
    let span = match (found.samples.first(), found.samples.last()) {
        (Some(a), Some(b)) => b.t - a.t,
        _ => 0.0,
    };
    let _ = write!(
        md,
        "\n## Teleoperation's responsiveness\n\nThe scripted operator does the task once through \
         the headset's path ({} frames at 90 Hz over {span:.1} s of the session's clock, not \
         recorded). Each frame's input (the right endpoint target the mapping made of the hand; \
         the headset's yaw) against the robot when the frame was handed over (the endpoint; the \
         head's pan); the lag is the shift up to {:.0} s, in 10 ms steps, that brings the robot's \
         curve closest to the input's (the panel's estimator).\n\n![teleop](teleop.png)\n\n\
         | axis | lag |\n|---|---|\n",
        found.frames, MAX_LAG_SECS
    );
    for (axis, lag) in ["arm x", "arm y", "arm z"].iter().zip(found.arm_lag_secs) {
        let _ = writeln!(md, "| {axis} | {} |", lag_text(lag));
    }
    let _ = writeln!(md, "| head pan | {} |\n", lag_text(found.head_lag_secs));
}

/// Input against the robot per arm axis and for the head, with the lags.
pub fn plot(found: &TeleopLag, pixels: &mut [u8]) -> Result<(), String> {
    let root = titled_canvas(
        pixels,
        TALL,
        "Teleoperation: the operator's input against the robot",
    )?;
    let (inputs, outputs) = arm_series(&found.samples);
    let (head_input, head_pan) = head_series(&found.samples);
    let t0 = found.samples.first().map_or(0.0, |s| s.t);
    let t_hi = found.samples.last().map_or(1.0, |s| s.t - t0).max(1e-3);
    let panels = root.split_evenly((4, 1));
    let rows = [
        (
            "right endpoint x",
            "x [m]",
            &inputs[0],
            &outputs[0],
            found.arm_lag_secs[0],
            "target",
        ),
        (
            "right endpoint y",
            "y [m]",
            &inputs[1],
            &outputs[1],
            found.arm_lag_secs[1],
            "target",
        ),
        (
            "right endpoint z",
            "z [m]",
            &inputs[2],
            &outputs[2],
            found.arm_lag_secs[2],
            "target",
        ),
        (
            "head",
            "angle [rad]",
            &head_input,
            &head_pan,
            found.head_lag_secs,
            "headset yaw",
        ),
    ];
    for (area, (name, unit, input, output, lag, input_name)) in panels.iter().zip(rows) {
        let values: Vec<f64> = input.iter().chain(output.iter()).map(|p| p[1]).collect();
        let (lo, hi) = bounds(&values);
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{name} (lag {})", lag_text(lag)),
                ("sans-serif", 20),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_hi, lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(unit)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        let robot_name = if name == "head" {
            "head pan"
        } else {
            "endpoint"
        };
        for (series, color, label) in [
            (input, DEMO_COLOR, input_name),
            (output, FAILURE_COLOR, robot_name),
        ] {
            chart
                .draw_series(LineSeries::new(
                    series.iter().map(|p| (p[0] - t0, p[1])),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present().map_err(err)
}
