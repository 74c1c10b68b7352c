//! The plot of `scripts/measure-train-scaling.sh`'s CSV: Train's wall time and peak memory against
//! the demonstrations, the fastest run of each binary at each size.
//!
//! `cargo run --release -p embody --example train_scaling_plot -- RUNS.csv OUT.png`

use std::collections::BTreeMap;

use std::path::Path;

use anyhow::Context as _;
use embody::mission::plots::write_plot_sized;
use plotters::prelude::*;

/// The fastest run's wall time (s) and the lowest peak (MB) per binary and size.
type Best = BTreeMap<String, BTreeMap<u32, (f64, f64)>>;

/// A panel: its caption, its axis and which of the pair it shows.
type Panel = (&'static str, &'static str, fn(&(f64, f64)) -> f64);

fn read(path: &str) -> anyhow::Result<Best> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {path}"))?;
    let mut best = Best::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let [binary, demos, wall, peak, ..] = fields[..] else {
            anyhow::bail!("{path}:{}: expected binary,demos,wall_s,peak_mb,…", i + 1);
        };
        let parse = |v: &str| {
            v.parse::<f64>()
                .with_context(|| format!("{path}:{}: `{v}` is not a number", i + 1))
        };
        let n: u32 = demos
            .parse()
            .with_context(|| format!("{path}:{}: `{demos}` is not a count", i + 1))?;
        let (wall, peak) = (parse(wall)?, parse(peak)?);
        let entry = best
            .entry(binary.to_owned())
            .or_default()
            .entry(n)
            .or_insert((wall, peak));
        *entry = (entry.0.min(wall), entry.1.min(peak));
    }
    Ok(best)
}

/// The plot's size in pixels.
const SIZE: (u32, u32) = (1200, 520);

fn draw(best: &Best, pixels: &mut [u8]) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let root = BitMapBackend::with_buffer(pixels, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let halves = root.split_evenly((1, 2));
    let n_max = best
        .values()
        .flat_map(|r| r.keys())
        .max()
        .copied()
        .unwrap_or(1) as f64;
    let colors = [
        RGBColor(30, 150, 60),
        RGBColor(60, 110, 200),
        RGBColor(210, 40, 40),
    ];
    let panels: [Panel; 2] = [
        ("Train: wall time", "wall time [s]", |v| v.0),
        ("Train: peak memory", "peak resident memory [MB]", |v| v.1),
    ];
    for (area, (caption, unit, value)) in halves.iter().zip(panels) {
        let y_max = best
            .values()
            .flat_map(|r| r.values().map(value))
            .fold(1e-3, f64::max)
            * 1.1;
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(0.0..n_max * 1.05, 0.0..y_max)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("demonstrations")
            .y_desc(unit)
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        for ((binary, runs), color) in best.iter().zip(colors.iter().cycle()) {
            let points: Vec<(f64, f64)> = runs.iter().map(|(&n, v)| (n as f64, value(v))).collect();
            chart
                .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(binary.as_str())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let [_, runs, out] = &args[..] else {
        anyhow::bail!("usage: train_scaling_plot RUNS.csv OUT.png");
    };
    let best = read(runs)?;
    write_plot_sized(Path::new(out), SIZE, &|pixels| draw(&best, pixels))?;
    Ok(())
}
