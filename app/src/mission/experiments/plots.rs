//! The experiments' own plots: the leave-one-out error per K and where a step's time goes.

use plotters::prelude::*;

use super::run::PartTiming;
use crate::mission::demo::DemoRun;
use crate::mission::plots::{DEMO_COLOR, FAILURE_COLOR, SIZE, bounds, err, legend};

/// The leave-one-out error per K.
pub(super) fn k_loo(run: &DemoRun, pixels: &mut [u8]) -> Result<(), String> {
    let selection = &run.training.model.selection;
    let points: Vec<(f64, f64)> = selection
        .table
        .iter()
        .filter_map(|r| r.loo.map(|l| (r.k as f64, l * 1e3)))
        .collect();
    let root = BitMapBackend::with_buffer(pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let ys: Vec<f64> = points.iter().map(|p| p.1).chain([0.0]).collect();
    let (_, hi) = bounds(&ys);
    let k_max = selection.table.len().max(1) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Leave-one-demonstration-out reproduction error",
            ("sans-serif", 28),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.5..k_max + 0.5, 0.0..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(selection.table.len())
        .x_label_formatter(&|k| format!("{k:.0}"))
        .x_desc("K, components of the mixture")
        .y_desc("mean hand error on the held-out demonstration [mm]")
        .label_style(("sans-serif", 18))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(points.clone(), DEMO_COLOR.stroke_width(2)))
        .map_err(err)?
        .label("leave-one-out error")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], DEMO_COLOR.stroke_width(2)));
    chart
        .draw_series(
            points
                .iter()
                .map(|&p| Circle::new(p, 4, DEMO_COLOR.filled())),
        )
        .map_err(err)?;
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(err)
}

/// Median and p99 per part of a step, as bars.
pub(super) fn timing_plot(timing: &[PartTiming], pixels: &mut [u8]) -> Result<(), String> {
    let root = BitMapBackend::with_buffer(pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let hi = timing.iter().map(|p| p.p99_ms).fold(1e-3, f64::max) * 1.25;
    let names: Vec<&str> = timing.iter().map(|p| p.part).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption("Where a reproduction step's time goes", ("sans-serif", 28))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5..timing.len() as f64 - 0.5, 0.0..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(timing.len())
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                names
                    .get(i as usize)
                    .map_or(String::new(), |n| (*n).to_owned())
            } else {
                String::new()
            }
        })
        .x_desc("part of the step")
        .y_desc("wall time [ms]")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(err)?;
    for (offset, color, label, value) in [
        (
            -0.2,
            DEMO_COLOR,
            "median",
            (|p: &PartTiming| p.median_ms) as fn(&PartTiming) -> f64,
        ),
        (0.2, FAILURE_COLOR, "99th percentile", |p: &PartTiming| {
            p.p99_ms
        }),
    ] {
        chart
            .draw_series(timing.iter().enumerate().map(|(i, p)| {
                let x = i as f64 + offset;
                Rectangle::new([(x - 0.18, 0.0), (x + 0.18, value(p))], color.filled())
            }))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], color.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present().map_err(err)
}
