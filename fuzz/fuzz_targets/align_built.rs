//! DTW and alignment on directly built series and demonstrations, with any `f64` (NaN, infinities,
//! 1e300): `dtw_path` always returns a warping path inside the matrix and its band, and `align`
//! returns or errs, never panics.

#![no_main]

use embody_lbd::{
    AlignmentMethod, Demonstration, REQUIRED_COLUMNS, Series, align, dtw_cost, dtw_path,
};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use nalgebra::DMatrix;

/// Samples per series at most: enough for every shape of band, small enough to run fast.
const MAX_SAMPLES: usize = 48;

fn series(u: &mut Unstructured<'_>, dim: usize) -> Result<Vec<f64>> {
    let n = u.int_in_range(1..=MAX_SAMPLES)?;
    (0..n * dim).map(|_| u.arbitrary::<f64>()).collect()
}

fn band(u: &mut Unstructured<'_>) -> Result<Option<f64>> {
    Ok(if u.arbitrary::<bool>()? {
        Some(u.arbitrary::<f64>()?)
    } else {
        None
    })
}

/// A demonstration whose hand and gripper come from the input and whose frames are constant.
fn demonstration(u: &mut Unstructured<'_>, name: &str) -> Result<Option<Demonstration>> {
    let n = u.int_in_range(1..=MAX_SAMPLES)?;
    let columns: Vec<String> = REQUIRED_COLUMNS.iter().map(|c| c.to_string()).collect();
    let frames: [f64; 6] = u.arbitrary()?;
    let mut values = DMatrix::zeros(n, columns.len());
    for r in 0..n {
        for c in 0..4 {
            values[(r, c)] = u.arbitrary::<f64>()?;
        }
        for (c, &v) in frames.iter().enumerate() {
            values[(r, 4 + c)] = v;
        }
    }
    let time = (0..n).map(|i| i as f64 * 0.01).collect();
    Ok(Demonstration::new(name, columns, time, values).ok())
}

fn run(u: &mut Unstructured<'_>) -> Result<()> {
    let dim = u.int_in_range(1..=5)?;
    let (a, b) = (series(u, dim)?, series(u, dim)?);
    let band = band(u)?;
    let (sa, sb) = (Series::new(&a, dim), Series::new(&b, dim));
    let (cost, path) = dtw_path(sa, sb, band);
    let (n, m) = (sa.len(), sb.len());
    assert_eq!(path.first(), Some(&(0, 0)));
    assert_eq!(path.last(), Some(&(n - 1, m - 1)));
    for pair in path.windows(2) {
        let ((i0, j0), (i1, j1)) = (pair[0], pair[1]);
        assert!(
            matches!((i1 - i0, j1 - j0), (1, 1) | (1, 0) | (0, 1)),
            "{pair:?}"
        );
    }
    let banded = dtw_cost(sa, sb, band);
    assert!(
        cost.to_bits() == banded.to_bits() || (cost.is_nan() && banded.is_nan()),
        "dtw_path {cost} and dtw_cost {banded} disagree"
    );

    let mut demos = Vec::new();
    for name in ["a", "b", "c"] {
        demos.extend(demonstration(u, name)?);
    }
    let method = match u.int_in_range(0..=2u8)? {
        0 => AlignmentMethod::Dtw { band },
        1 => AlignmentMethod::DtwToNextEvent { band },
        _ => AlignmentMethod::GripperEvents,
    };
    if let Ok(alignment) = align(&demos, method, None) {
        assert!(
            alignment.costs.iter().all(|c| c.is_finite()),
            "{:?}",
            alignment.costs
        );
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(&mut Unstructured::new(data));
});
