//! The headless mission's commands: `embody demo`, thin over [`embody::mission`].

mod demo;

pub use demo::{DemoArgs, run as demo};
