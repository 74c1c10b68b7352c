//! `embody doctor`: what this machine offers the headset, each item with its reason when it
//! is missing. The OpenXR part opens a real session and runs it for a while.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::frame::{FrameInputs, Step};
use crate::lifecycle::SessionState;
use crate::session::{SessionConfig, XrSession};

/// What to probe.
#[derive(Clone, Debug)]
pub struct DoctorOptions {
    /// How long the OpenXR session runs frames (default 2 s).
    pub session_duration: Duration,
    /// Baxter's upstream description folder (`shared/baxter`), if known.
    pub baxter_dir: Option<PathBuf>,
}

impl Default for DoctorOptions {
    fn default() -> Self {
        Self {
            session_duration: Duration::from_secs(2),
            baxter_dir: None,
        }
    }
}

/// One item: whether it is there, and what it is or why it is not.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Check {
    /// It is there and usable.
    pub ok: bool,
    /// What was found, or why nothing was.
    pub detail: String,
}

/// The OpenXR part of the report.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct OpenXrReport {
    /// The runtime's name and version, when one answered.
    pub runtime: Option<String>,
    /// The headset's name and tracking.
    pub system: Option<String>,
    /// The Vulkan adapter the runtime chose.
    pub adapter: Option<String>,
    /// The furthest state the session reached.
    pub session_state: SessionState,
    /// Frames the Vulkan session ran in [`DoctorOptions::session_duration`].
    pub frames: u64,
    /// Both controllers' poses were located in a focused frame.
    pub controllers_located: bool,
    /// The runtime offers bare-hand tracking on this system; `None` when no runtime answered.
    pub hand_tracking: Option<bool>,
    /// Why the session could not be made or failed, if it did.
    pub error: Option<String>,
}

/// Everything `embody doctor` reports.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DoctorReport {
    /// A display server to open a window on.
    pub display: Check,
    /// The wgpu adapter the desktop panel would use.
    pub wgpu_adapter: Check,
    /// OpenXR: runtime, headset, a session's progress.
    pub openxr: OpenXrReport,
    /// Baxter's meshes (for the 3D view).
    pub baxter_meshes: Check,
}

/// Probes everything.
pub fn probe(options: &DoctorOptions) -> DoctorReport {
    DoctorReport {
        display: display(),
        wgpu_adapter: wgpu_adapter(),
        openxr: openxr(options.session_duration),
        baxter_meshes: baxter_meshes(options.baxter_dir.as_deref()),
    }
}

fn display() -> Check {
    let found = ["WAYLAND_DISPLAY", "DISPLAY"]
        .into_iter()
        .find_map(|var| std::env::var(var).ok().map(|v| format!("{var}={v}")));
    match found {
        Some(detail) => Check { ok: true, detail },
        None => Check {
            ok: false,
            detail: "neither WAYLAND_DISPLAY nor DISPLAY is set: no window, the headset and CLI still work"
                .to_owned(),
        },
    }
}

fn wgpu_adapter() -> Check {
    match embody_render::HeadlessGpu::from_env() {
        Ok(gpu) => Check {
            ok: true,
            detail: gpu.adapter_summary(),
        },
        Err(e) => Check {
            ok: false,
            detail: e.to_string(),
        },
    }
}

fn openxr(duration: Duration) -> OpenXrReport {
    let mut report = OpenXrReport {
        runtime: None,
        system: None,
        adapter: None,
        session_state: SessionState::Unknown,
        frames: 0,
        controllers_located: false,
        hand_tracking: None,
        error: None,
    };
    let mut session = match XrSession::new(&SessionConfig::default()) {
        Ok(session) => session,
        Err(e) => {
            report.error = Some(e.to_string());
            return report;
        }
    };
    let info = session.runtime_info();
    report.runtime = Some(format!("{} {}", info.name, info.version));
    let tracking = match (info.orientation_tracking, info.position_tracking) {
        (true, true) => "orientation and position tracking",
        (true, false) => "orientation tracking only",
        (false, true) => "position tracking only",
        (false, false) => "no tracking",
    };
    report.system = Some(format!("{} ({tracking})", info.system_name));
    report.hand_tracking = Some(info.hand_tracking);
    report.adapter = Some(session.adapter_summary());
    let inputs = FrameInputs::default();
    let started = Instant::now();
    let mut exit_requested = false;
    // Run for `duration`, then ask the runtime to stop and follow it to EXITING (bounded).
    while started.elapsed() < duration + Duration::from_secs(2) {
        if started.elapsed() >= duration && !exit_requested {
            exit_requested = true;
            match session.request_exit() {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => {
                    report.error = Some(e.to_string());
                    break;
                }
            }
        }
        match session.step(&inputs) {
            Ok(Step::NotRunning) => std::thread::sleep(Duration::from_millis(10)),
            Ok(Step::Frame(frame)) => {
                if !exit_requested {
                    report.frames += 1;
                }
                report.controllers_located |= frame.controllers_located;
            }
            Ok(Step::Ended(_)) => break,
            Err(e) => {
                report.error = Some(e.to_string());
                break;
            }
        }
    }
    report.session_state = session.furthest_state();
    report
}

fn baxter_meshes(dir: Option<&Path>) -> Check {
    let Some(dir) = dir else {
        return Check {
            ok: false,
            detail: "no Baxter description folder given (shared/baxter or $EMBODY_SHARED/baxter)"
                .to_owned(),
        };
    };
    let meshes = dir.join("baxter_description").join("meshes");
    let count = count_meshes(&meshes);
    if count > 0 {
        Check {
            ok: true,
            detail: format!("{count} mesh files under {}", meshes.display()),
        }
    } else {
        Check {
            ok: false,
            detail: format!("no STL or COLLADA files under {}", meshes.display()),
        }
    }
}

fn count_meshes(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .flatten()
        .map(|entry| {
            let path = entry.path();
            if path.is_dir() {
                count_meshes(&path)
            } else {
                let ext = path
                    .extension()
                    .and_then(|e| e.to_str())
                    .map(str::to_ascii_lowercase);
                usize::from(matches!(ext.as_deref(), Some("stl" | "dae")))
            }
        })
        .sum()
}

impl DoctorReport {
    /// The report as lines for a terminal.
    pub fn to_text(&self) -> String {
        let mark = |ok: bool| if ok { "ok     " } else { "missing" };
        let x = &self.openxr;
        let mut lines = vec![
            format!("{} display: {}", mark(self.display.ok), self.display.detail),
            format!(
                "{} wgpu adapter: {}",
                mark(self.wgpu_adapter.ok),
                self.wgpu_adapter.detail
            ),
            format!(
                "{} OpenXR runtime: {}",
                mark(x.runtime.is_some()),
                x.runtime.as_deref().unwrap_or("none")
            ),
        ];
        if let Some(system) = &x.system {
            lines.push(format!("{} OpenXR system: {system}", mark(true)));
        }
        if let Some(adapter) = &x.adapter {
            lines.push(format!("{} OpenXR Vulkan adapter: {adapter}", mark(true)));
        }
        lines.push(format!(
            "{} OpenXR session: reached {}, {} frames",
            mark(x.session_state == SessionState::Focused),
            x.session_state.name(),
            x.frames
        ));
        lines.push(format!(
            "{} controllers: {}",
            mark(x.controllers_located),
            if x.controllers_located {
                "both located"
            } else {
                "not both located"
            }
        ));
        if let Some(offered) = x.hand_tracking {
            lines.push(format!(
                "{} hand tracking: {}",
                mark(offered),
                if offered {
                    "offered (XR_EXT_hand_tracking)"
                } else {
                    "not offered by the runtime"
                }
            ));
        }
        if let Some(error) = &x.error {
            lines.push(format!("        OpenXR: {error}"));
        }
        lines.push(format!(
            "{} Baxter meshes: {}",
            mark(self.baxter_meshes.ok),
            self.baxter_meshes.detail
        ));
        lines.join("\n")
    }
}
