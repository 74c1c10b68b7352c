//! `embody`: the operator workstation and its command-line tools.

mod cli;
mod runtime_dir;

use clap::Parser as _;

/// What is logged unless `RUST_LOG` says otherwise: Embody's and its libraries' news, but not
/// wgpu's failed probe of EGL where Vulkan serves (an error line before the window on every
/// machine without a GL driver for the display, Xvfb's included).
const QUIET_START: &str = "info,wgpu_hal::gles::egl=off";

fn main() -> anyhow::Result<()> {
    // Before anything reads the environment: it may run `embody` again.
    let runtime_dir = runtime_dir::ensure();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(QUIET_START)),
        )
        .with_writer(std::io::stderr)
        .init();
    if let Some(why) = runtime_dir {
        tracing::warn!("{why}");
    }
    cli::Cli::parse().run()
}
