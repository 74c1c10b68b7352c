//! The headless mission's commands: `embody demo` and `embody experiments`, thin over
//! [`embody::mission`].

mod demo;
mod experiments;

pub use demo::{DemoArgs, run as demo};
pub use experiments::{ExperimentsArgs, run as experiments};
