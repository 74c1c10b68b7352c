//! Plot axes a person reads: ticks with as many decimals as their spacing needs and the unit,
//! one time window shared by a row of plots, and a y range with room around a flat signal (which
//! egui_plot otherwise zooms into until one tick such as `0.64625804563` fills the axis).

use std::ops::RangeInclusive;

use egui_plot::{AxisHints, GridMark, Plot, PlotUi};

/// The range `values` span, widened to at least `min_span` about its middle and by a tenth on
/// each side; `None` for no finite value.
pub(super) fn padded(values: impl IntoIterator<Item = f64>, min_span: f64) -> Option<[f64; 2]> {
    let [lo, hi] = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], v| {
            [lo.min(v), hi.max(v)]
        });
    if lo > hi {
        return None;
    }
    let middle = (lo + hi) / 2.0;
    let half = ((hi - lo) * 1.2).max(min_span) / 2.0;
    Some([middle - half, middle + half])
}

/// The time window of all `series` (each a list of `[t, value]`): the whole of them, or the last
/// `window_secs` of the newest.
pub(super) fn time_window<'a>(
    series: impl IntoIterator<Item = &'a [[f64; 2]]>,
    window_secs: f64,
) -> Option<[f64; 2]> {
    let [first, last] = series
        .into_iter()
        .flatten()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], p| {
            [lo.min(p[0]), hi.max(p[0])]
        });
    if first > last {
        return None;
    }
    let from = if window_secs.is_finite() {
        last - window_secs
    } else {
        first
    };
    // A window of one instant still shows a second.
    Some([from, last.max(from + 1.0)])
}

/// A tick's text: `value` with the decimals its spacing needs, and `unit`.
fn tick_text(mark: GridMark, unit: &str) -> String {
    let decimals = (-mark.step_size.abs().log10().floor()).clamp(0.0, 6.0) as usize;
    let value = if mark.value.abs() < mark.step_size.abs() * 1e-6 {
        0.0
    } else {
        mark.value
    };
    if unit.is_empty() {
        format!("{value:.decimals$}")
    } else {
        format!("{value:.decimals$} {unit}")
    }
}

/// `plot` with ticks in seconds along x and in `unit` along y, labelled closer together than
/// egui_plot's default (60 points apart along x: a 6 s demonstration in a third of the window
/// showed only its 0).
pub(super) fn with_units<'a>(plot: Plot<'a>, unit: &'a str) -> Plot<'a> {
    plot.custom_x_axes(vec![
        AxisHints::new_x()
            .formatter(|mark, _: &RangeInclusive<f64>| tick_text(mark, "s"))
            .label_spacing(28.0..=40.0),
    ])
    .custom_y_axes(vec![
        AxisHints::new_y()
            .formatter(move |mark, _: &RangeInclusive<f64>| tick_text(mark, unit))
            .label_spacing(14.0..=20.0),
    ])
    .y_axis_min_width(48.0)
}

/// Shows the window `x` and the range `y` (each when known) in `plot`, this frame.
pub(super) fn set_bounds(plot: &mut PlotUi<'_>, x: Option<[f64; 2]>, y: Option<[f64; 2]>) {
    if let Some([from, to]) = x {
        plot.set_plot_bounds_x(from..=to);
    }
    if let Some([lo, hi]) = y {
        plot.set_plot_bounds_y(lo..=hi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_signal_gets_room_and_a_moving_one_a_tenth_each_side() {
        let flat = padded([0.646_258_045_63; 50], 0.1).unwrap();
        assert!((flat[1] - flat[0] - 0.1).abs() < 1e-12, "{flat:?}");
        assert!(flat[0] < 0.6463 && flat[1] > 0.6462);
        let moving = padded([0.0, 1.0], 0.1).unwrap();
        assert!((moving[0] + 0.1).abs() < 1e-12 && (moving[1] - 1.1).abs() < 1e-12);
        assert_eq!(padded([f64::NAN], 0.1), None);
    }

    #[test]
    fn ticks_have_the_decimals_their_spacing_needs_and_the_unit() {
        let mark = |value, step_size| GridMark { value, step_size };
        assert_eq!(tick_text(mark(0.65, 0.05), "m"), "0.65 m");
        assert_eq!(tick_text(mark(0.646_258_045_63, 0.01), "m"), "0.65 m");
        assert_eq!(tick_text(mark(12.0, 5.0), "s"), "12 s");
        assert_eq!(tick_text(mark(-1e-17, 0.1), "rad"), "0.0 rad");
    }

    #[test]
    fn the_window_is_the_newest_seconds_of_all_series_or_all_of_them() {
        let a = [[0.0, 1.0], [30.0, 1.0]];
        let b = [[5.0, 1.0], [32.0, 1.0]];
        assert_eq!(time_window([&a[..], &b[..]], 20.0), Some([12.0, 32.0]));
        assert_eq!(
            time_window([&a[..], &b[..]], f64::INFINITY),
            Some([0.0, 32.0])
        );
        assert_eq!(time_window([&[][..]], 20.0), None);
    }
}
