//! Colours of the things Embody draws, in one place (linear RGBA).

/// The simulated table.
pub const TABLE: [f32; 4] = [0.45, 0.32, 0.2, 1.0];
/// The walls and floor of the box objects go into.
pub const CONTAINER: [f32; 4] = [0.2, 0.35, 0.75, 1.0];
/// Objects on the table.
pub const OBJECT: [f32; 4] = [0.85, 0.2, 0.15, 1.0];
