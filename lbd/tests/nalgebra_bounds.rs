//! nalgebra's own bounds check on a view, as the fuzzer met it (issue 15), kept minimal to report
//! upstream.
//!
//! `Matrix::row_mut(i)` checks `start + (step + 1) * shape <= nrows + step` (nalgebra 0.35,
//! `src/base/matrix_view.rs:310`). With `i = usize::MAX` the left side wraps to 0 when overflow
//! checks are off, as they are in a default release build: the check passes and the view points
//! outside the buffer, so safe code writes out of bounds (`align` once aborted with `double free or
//! corruption`). Embody builds release with `overflow-checks = true` (the workspace's
//! `Cargo.toml`), where the wrap is a panic, as in debug builds and in this test; run it with
//! `cargo test --release` too.

#[test]
#[should_panic(expected = "attempt to add with overflow")]
fn a_row_view_at_usize_max_panics_instead_of_wrapping() {
    let mut m = nalgebra::DMatrix::<f64>::zeros(2, 2);
    let _ = m.row_mut(usize::MAX);
}
