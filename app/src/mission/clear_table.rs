//! The thesis's clear-the-table experiment: three objects on the table, each found by the
//! simulated detector and put in the box by its own reproduction, announced through the
//! sub-task protocol (the workstation's Clear the table).

use std::fmt::Write as _;
use std::sync::Arc;

use embody_robot::{ObjectColor, ObjectConfig, SceneConfig, Side};
use nalgebra::{Point3, Vector3};
use plotters::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::demo::{self, DemoError, DemoRun, FailureCause, TrialRecord, point_text};
use super::plots::{DEMO_COLOR, FAILURE_COLOR, SIZE, SUCCESS_COLOR, bounds, err, legend, top_view};
use crate::workstation::{ClearTableRequest, ReproduceRequest, SimChoice};

/// Where the three objects stand (x, y, base frame, metres): inside the demonstrated area, at
/// least 8 cm apart.
pub const OBJECTS_XY: [[f64; 2]; 3] = [[0.62, -0.11], [0.70, -0.19], [0.60, -0.22]];

/// What clearing the table did.
#[derive(Clone, Debug, Serialize)]
pub struct ClearTableRun {
    /// Each object as it stood at the start: its name and centre, base frame.
    pub objects: Vec<(String, [f64; 3])>,
    /// Each reproduction, in the order the objects were found (`secs`: its steps over the rate).
    pub reproductions: Vec<TrialRecord>,
    /// No object was left to detect at the end.
    pub clear: bool,
    /// The box's bottom centre, base frame.
    pub r#box: [f64; 3],
    /// The box's outer size, metres.
    #[serde(skip)]
    pub box_outer_size_m: [f64; 3],
}

impl ClearTableRun {
    /// Objects that went into the box, grasped once, released once, never dropped.
    pub fn successes(&self) -> usize {
        self.reproductions
            .iter()
            .filter(|t| t.cause.is_none())
            .count()
    }
}

/// Clears a table of three objects ([`OBJECTS_XY`]) with the model of `run`.
pub fn run(run: &DemoRun) -> Result<ClearTableRun, DemoError> {
    let template = SceneConfig::default();
    let size = template
        .objects
        .first()
        .map_or(Vector3::new(0.04, 0.04, 0.05), |o| o.size);
    let colors = [ObjectColor::Green, ObjectColor::Yellow, ObjectColor::Purple];
    let scene = SceneConfig {
        objects: OBJECTS_XY
            .iter()
            .zip(colors)
            .enumerate()
            .map(|(i, (&position_xy, color))| ObjectConfig {
                name: format!("cube{}", i + 1),
                size,
                position_xy,
                color,
                material: embody_robot::Material::WOOD,
            })
            .collect(),
        ..template
    };
    let session = demo::lockstep_session(SimChoice {
        scene,
        ..run.settings.sim_choice()
    })?;
    let start = session
        .robot()
        .scene()
        .ok_or_else(|| DemoError::Scene("the robot reports no scene".to_owned()))?;
    let objects = start
        .objects
        .iter()
        .map(|o| (o.name.clone(), o.pose_in_base.translation.vector.into()))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(run.settings.seed.wrapping_add(5));
    demo::return_to_ready(&session, &mut rng, 0.0, &[Side::Right])?;
    let model = &run.training.model;
    let reproduction = ReproduceRequest::new(Arc::new(model.clone()));
    let rate_hz = reproduction.rate_hz;
    let result = session
        .clear_table(ClearTableRequest {
            reproduction,
            max_objects: OBJECTS_XY.len(),
        })?
        .wait(demo::EVENT_WAIT)?;
    let reproductions = result
        .objects
        .into_iter()
        .zip(1..)
        .map(|(r, i)| {
            let secs = r.steps as f64 / rate_hz;
            TrialRecord::of(r, model, i, secs)
        })
        .collect();
    Ok(ClearTableRun {
        objects,
        reproductions,
        clear: result.clear,
        r#box: start.container.bottom_center_in_base.into(),
        box_outer_size_m: start.container.outer_size.into(),
    })
}

/// The section of the report.
pub fn markdown(found: &ClearTableRun, md: &mut String) {
    let _ = write!(
        md,
        "\n## Clear the table\n\n{} objects on the table; the session's Clear the table finds \
         them with the simulated detector (the Xtion's view) and puts each in the box by a \
         reproduction of its own, announcing each through the sub-task protocol (start, done). \
         **{}/{} into the box; the table {} clear at the end.**\n\n![clear the table]\
         (clear_table_top.png)\n\n| order | object p_o [m] | steps | grasps | releases | result \
         |\n|---|---|---|---|---|---|\n",
        found.objects.len(),
        found.successes(),
        found.objects.len(),
        if found.clear { "was" } else { "was not" }
    );
    for t in &found.reproductions {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            t.trial,
            point_text(t.object.into()),
            t.steps,
            t.grasps,
            t.releases,
            t.cause.map_or("success", FailureCause::describe)
        );
    }
    md.push('\n');
}

/// The hand's path for each object seen from above, with where the objects stood and the box.
pub fn plot(found: &ClearTableRun, pixels: &mut [u8]) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let [half_x, half_y, _] = found.box_outer_size_m.map(|s| s / 2.0);
    let b = found.r#box;
    let mut xs: Vec<f64> = vec![b[0] - half_x, b[0] + half_x];
    let mut ys: Vec<f64> = vec![-b[1] - half_y, -b[1] + half_y];
    for (_, o) in &found.objects {
        xs.push(o[0]);
        ys.push(-o[1]);
    }
    for t in &found.reproductions {
        for (_, h) in &t.trace {
            xs.push(h.x);
            ys.push(-h.y);
        }
    }
    let (x_lo, x_hi) = bounds(&xs);
    let (y_lo, y_hi) = bounds(&ys);
    let mut chart = top_view(
        &root,
        (
            "Clearing the table, seen from above (base frame; the robot is below the plot)",
            24,
        ),
        y_lo..y_hi,
        x_lo..x_hi + (x_hi - x_lo) * 0.4,
    )?;
    for (i, t) in found.reproductions.iter().enumerate() {
        let color = HSLColor(0.1 + 0.3 * i as f64, 0.8, 0.4);
        chart
            .draw_series(LineSeries::new(
                t.trace
                    .iter()
                    .map(|(_, h): &(Point3<f64>, Point3<f64>)| (-h.y, h.x)),
                color.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!(
                "hand, object {} ({})",
                t.trial,
                t.cause.map_or("success", FailureCause::describe)
            ))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    let put_away = |p: &[f64; 3]| {
        found
            .reproductions
            .iter()
            .any(|t| t.cause.is_none() && (0..2).all(|i| (t.object[i] - p[i]).abs() < 0.01))
    };
    chart
        .draw_series(found.objects.iter().map(|(_, o)| {
            let color = if put_away(o) {
                SUCCESS_COLOR
            } else {
                FAILURE_COLOR
            };
            Cross::new((-o[1], o[0]), 8, color.stroke_width(3))
        }))
        .map_err(err)?
        .label("an object's start (green: put in the box)")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, DEMO_COLOR.stroke_width(2)));
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [
                (-b[1] - half_y, b[0] - half_x),
                (-b[1] + half_y, b[0] + half_x),
            ],
            BLACK.stroke_width(2),
        )))
        .map_err(err)?
        .label("the box")
        .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], BLACK.stroke_width(2)));
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present().map_err(err)
}
