//! The desktop workstation: one egui window over a [`Session`] — the camera, the 3D Baxter,
//! teleoperation with a desktop operator, the demonstrations, learning and reproduction — with a
//! status bar and a Stop that always works. The 3D views draw with `embody-render` on eframe's
//! own wgpu device.

mod camera_view;
mod choices;
mod demos;
mod demos_panel;
mod desktop_operator;
mod gpu_view;
mod history;
mod learning_panel;
mod replay_panel;
mod reproduce_panel;
mod robot_view;
mod status_bar;
mod teleop_panel;

use std::sync::Arc;
use std::time::Duration;

use embody_lbd::{Model, Task};
use embody_robot::{CommandLoopConfig, SceneState, TeleopConfig, Workspace};

use crate::workstation::{Activity, Session, SessionError, SessionEvent, SessionStatus};
use camera_view::CameraView;
use choices::{Choices, PlotTab};
use demos::DemoLibrary;
use desktop_operator::DesktopOperator;
use robot_view::{Overlay, RobotView};

use crate::headset_bridge::HeadsetBridge;

pub use crate::workstation::RobotChoice;

/// How the window repaints when nothing happens: the robot moves, so about 30 times a second.
const REPAINT_EVERY: Duration = Duration::from_millis(33);

/// How `embody` opens the workstation.
#[derive(Clone, Debug)]
pub struct WorkstationOptions {
    /// The robot.
    pub robot: RobotChoice,
    /// The camera to show first (a ROS topic or a simulated camera's name), overriding the
    /// stored choice.
    pub camera: Option<String>,
    /// Baxter's upstream description to draw (`--baxter-meshes`); else `ROS_PACKAGE_PATH`'s
    /// `baxter_description` or `../shared/baxter`, else Embody's primitives.
    pub baxter_meshes: Option<std::path::PathBuf>,
    /// Open the headset too (`--xr`): it teleoperates while the panel stays up.
    pub xr: bool,
    /// A recording to open for replay (`embody replay FILE.mcap`).
    pub replay: Option<std::path::PathBuf>,
    /// The task the panel records and trains (`--task FILE`); default the thesis's
    /// grab-and-place. A model carries its own task for reproduction.
    pub task: Task,
}

/// Why the window could not open.
#[derive(Debug, thiserror::Error)]
pub enum LaunchError {
    /// No display to open a window on.
    #[error(
        "no display (DISPLAY and WAYLAND_DISPLAY are unset): the workstation needs a window; `embody demo` runs the mission headless"
    )]
    NoDisplay,
    /// The robot's session did not start.
    #[error(transparent)]
    Session(SessionError),
    /// eframe or the GPU refused.
    #[error("opening the workstation window: {0}; `embody demo` runs the mission headless")]
    Window(String),
}

/// Opens the workstation and runs it until its window closes.
pub fn run(options: &WorkstationOptions) -> Result<(), LaunchError> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    if !has_display {
        return Err(LaunchError::NoDisplay);
    }
    let session = Session::start(&options.robot).map_err(LaunchError::Session)?;
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Embody")
            .with_inner_size([1440.0, 900.0]),
        renderer: eframe::Renderer::Wgpu,
        ..eframe::NativeOptions::default()
    };
    let options = options.clone();
    eframe::run_native(
        "Embody",
        native,
        Box::new(move |cc| Ok(Box::new(Workstation::new(cc, session, &options)))),
    )
    .map_err(|e| LaunchError::Window(e.to_string()))
}

/// The 3D views, when eframe runs on wgpu.
struct Views {
    render: egui_wgpu::RenderState,
    robot: RobotView,
    camera: Option<CameraView>,
}

/// A message for the operator, shown in the panel where it happened.
#[derive(Clone, Debug, Default)]
struct Notices {
    demos: Option<Result<String, String>>,
    learning: Option<Result<String, String>>,
    reproduce: Option<Result<String, String>>,
    teleop: Option<Result<String, String>>,
    replay: Option<Result<String, String>>,
}

/// The workstation app.
pub struct Workstation {
    session: Arc<Session>,
    /// The headset, when `--xr` opened one.
    headset: Option<HeadsetBridge>,
    choices: Choices,
    /// The demonstrations folder, and the task recorded and trained (its frames are the panel's
    /// point rows).
    library: DemoLibrary,
    /// The selected demonstration (for its plot and rename).
    selected_demo: Option<usize>,
    rename_to: String,
    import_from: String,
    training: Option<learning_panel::Learned>,
    /// The K shown in the learning plots and used when saving or reproducing.
    selected_k: Option<usize>,
    /// The model reproductions use.
    model: Option<Arc<Model>>,
    /// A reproduction a discontinuity interrupted, which Resume continues.
    interrupted: Option<crate::workstation::ReproductionResult>,
    operator: DesktopOperator,
    workspace: Workspace,
    teleop_plots: teleop_panel::TeleopPlots,
    reproduction_plots: reproduce_panel::ReproductionPlots,
    notices: Notices,
    views: Option<Views>,
    /// The status this frame.
    status: SessionStatus,
    world: Option<SceneState>,
    /// A recording being played back: the views and plots show it instead of the robot.
    replay: Option<replay_panel::ReplayPlayer>,
    replay_file: String,
    /// The Baxter the 3D view draws (upstream meshes or Embody's primitives), and from where.
    drawn: embody_robot::Baxter,
    drawn_from: String,
}

impl Workstation {
    /// The workstation over `session`, with the operator's stored choices (and the options'
    /// camera, when given, as the camera shown).
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        session: Session,
        options: &WorkstationOptions,
    ) -> Self {
        let mut choices: Choices = cc
            .storage
            .and_then(|s| eframe::get_value(s, Choices::STORAGE_KEY))
            .unwrap_or_default();
        if options.camera.is_some() {
            choices.camera.clone_from(&options.camera);
        }
        let drawn = crate::baxter_meshes::drawing_baxter(
            options.baxter_meshes.as_deref(),
            session.baxter(),
        );
        let mut workstation = Self::with_choices(cc, session, choices, options.task.clone(), drawn);
        if options.xr {
            workstation.open_headset();
        }
        if let Some(file) = &options.replay {
            workstation.open_replay(file);
        }
        workstation
    }

    /// Opens the headset and teleoperates from it; without one the panel says why and goes on
    /// with the desktop operator.
    fn open_headset(&mut self) {
        match HeadsetBridge::start(Arc::clone(&self.session)) {
            Ok(bridge) => {
                self.headset = Some(bridge);
                self.notices.teleop = self
                    .session
                    .teleoperate()
                    .err()
                    .map(|e| Err(e.to_string()))
                    .or(Some(Ok("teleoperating from the headset".to_owned())));
            }
            Err(e) => {
                tracing::warn!("no headset, desktop mode: {e}");
                self.notices.teleop = Some(Err(format!("no headset, desktop mode: {e}")));
            }
        }
    }

    /// Whether the headset drives teleoperation now (else the desktop operator does).
    fn headset_drives(&self) -> bool {
        self.headset
            .as_ref()
            .is_some_and(|h| !h.status().headset.exited)
    }

    /// The workstation for `task` with default choices but for its folders (as tests need),
    /// drawing Embody's own primitives.
    pub fn with_demos_dir(
        cc: &eframe::CreationContext<'_>,
        session: Session,
        task: Task,
        demos_dir: std::path::PathBuf,
        model_file: std::path::PathBuf,
    ) -> Self {
        let choices = Choices {
            demos_dir,
            model_file,
            ..Choices::default()
        };
        let drawn = (session.baxter().clone(), "Embody's primitives".to_owned());
        Self::with_choices(cc, session, choices, task, drawn)
    }

    fn with_choices(
        cc: &eframe::CreationContext<'_>,
        session: Session,
        choices: Choices,
        task: Task,
        (drawn, drawn_from): (embody_robot::Baxter, String),
    ) -> Self {
        let mut notices = Notices::default();
        let library = DemoLibrary::open(&choices.demos_dir, task.clone()).unwrap_or_else(|e| {
            notices.demos = Some(Err(e));
            DemoLibrary::new(&choices.demos_dir, task)
        });
        let views = cc.wgpu_render_state.as_ref().map(|render| Views {
            robot: RobotView::new(render, &drawn),
            camera: session.robot().cameras().ok().and_then(|_| {
                CameraView::new(render, cc.egui_ctx.clone())
                    .inspect_err(|e| notices.teleop = Some(Err(format!("camera view: {e}"))))
                    .ok()
            }),
            render: render.clone(),
        });
        let teleop = TeleopConfig::for_baxter(session.baxter());
        let status = session.status();
        Self {
            headset: None,
            choices,
            library,
            selected_demo: None,
            rename_to: String::new(),
            import_from: String::new(),
            training: None,
            selected_k: None,
            model: None,
            interrupted: None,
            operator: DesktopOperator::new(teleop.scale),
            workspace: CommandLoopConfig::at_rate(100.0).workspace,
            teleop_plots: teleop_panel::TeleopPlots::default(),
            reproduction_plots: reproduce_panel::ReproductionPlots::default(),
            notices,
            views,
            status,
            world: None,
            replay: None,
            replay_file: String::new(),
            drawn,
            drawn_from,
            session: Arc::new(session),
        }
    }

    /// The session the panel drives.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// Takes what the session finished since the last frame.
    fn take_events(&mut self) {
        while let Some(event) = self.session.next_event(Duration::ZERO) {
            match event {
                SessionEvent::Recorded(result) => self.recorded(result),
                SessionEvent::Trained(result) => self.trained(result),
                SessionEvent::Reproduced(result) => self.reproduced(result),
                SessionEvent::TableCleared(result) => self.table_cleared(result),
            }
        }
    }

    fn teleoperating(&self) -> bool {
        matches!(self.status.activity, Activity::Teleoperating(_))
    }

    fn central(&mut self, ui: &mut egui::Ui) {
        let plots_height = (ui.available_height() * 0.38).max(160.0);
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(plots_height)
            .show(ui, |ui| self.plots(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            ui.columns(2, |columns| {
                self.robot_view(&mut columns[0]);
                self.camera_view(&mut columns[1]);
            });
        });
    }

    fn robot_view(&mut self, ui: &mut egui::Ui) {
        let Some(views) = &mut self.views else {
            ui.label("The 3D view needs eframe's wgpu renderer.");
            return;
        };
        let targets = match &self.status.activity {
            Activity::Teleoperating(teleop) if self.replay.is_none() => teleop.targets,
            _ => [None, None],
        };
        let overlay = Overlay {
            targets,
            paths: self.reproduction_plots.paths(),
            workspace: self.choices.show_workspace.then_some(&self.workspace),
        };
        let (state, world) = match &self.replay {
            Some(player) => (Some(player.state()), None),
            None => (self.status.state.as_ref(), self.world.as_ref()),
        };
        ui.weak(&self.drawn_from);
        let moved = views
            .robot
            .show(ui, &views.render, &self.drawn, state, world, &overlay);
        if let Some(moved) = moved {
            self.operator.drag_target(moved);
        }
    }

    fn camera_view(&mut self, ui: &mut egui::Ui) {
        let replay_cameras = self
            .replay
            .as_ref()
            .map(replay_panel::ReplayPlayer::cameras);
        let cameras: &dyn embody_robot::CameraSource =
            match (&replay_cameras, self.session.robot().cameras()) {
                (Some(recorded), _) => recorded,
                (None, Ok(live)) => live.as_ref(),
                (None, Err(_)) => {
                    ui.label("No camera: the robot offers none.");
                    return;
                }
            };
        let Some(views) = &mut self.views else {
            ui.label("The camera view needs eframe's wgpu renderer.");
            return;
        };
        let Some(view) = &mut views.camera else {
            ui.label("The camera view could not start.");
            return;
        };
        // A choice the robot does not offer (yet: a ROS master's image topics are listed a
        // moment after connecting) is kept while the first camera on offer is shown.
        let names = cameras.camera_names();
        let current = self
            .choices
            .camera
            .clone()
            .filter(|c| names.contains(c))
            .or_else(|| names.first().cloned());
        let Some(mut camera) = current else {
            ui.label("The robot offers no camera.");
            return;
        };
        egui::ComboBox::from_label("Camera")
            .selected_text(&camera)
            .show_ui(ui, |ui| {
                for name in &names {
                    if ui
                        .selectable_value(&mut camera, name.clone(), name)
                        .clicked()
                    {
                        self.choices.camera = Some(name.clone());
                    }
                }
            });
        cameras.choose_camera(&camera);
        let (pan, live) = match &self.replay {
            Some(player) => (player.state().head.pan, false),
            None => (self.status.state.as_ref().map_or(0.0, |s| s.head.pan), true),
        };
        view.show(ui, &views.render, cameras, &camera, pan, live);
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            for (tab, name) in [
                (PlotTab::Teleop, "Teleop plots"),
                (PlotTab::Demonstrations, "Demonstration plots"),
                (PlotTab::Learning, "Learning plots"),
                (PlotTab::Reproduction, "Reproduction plots"),
            ] {
                ui.selectable_value(&mut self.choices.plot_tab, tab, name);
            }
        });
        ui.separator();
        match self.choices.plot_tab {
            PlotTab::Teleop => match &self.replay {
                Some(player) => player.show_plots(ui),
                None => self.teleop_plots.show(ui, None),
            },
            PlotTab::Demonstrations => self.demo_plots(ui),
            PlotTab::Learning => self.learning_plots(ui),
            PlotTab::Reproduction => self.reproduction_plots.show(ui),
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        let sections: [(&str, Section); 5] = [
            ("Teleoperation", Self::teleop_section),
            ("Demonstrations", Self::demos_section),
            ("Learning", Self::learning_section),
            ("Reproduction", Self::reproduce_section),
            ("Replay", Self::replay_section),
        ];
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (name, section) in sections {
                egui::CollapsingHeader::new(name)
                    .default_open(true)
                    .show(ui, |ui| section(self, ui));
            }
        });
    }
}

/// One collapsible part of the side panel.
type Section = fn(&mut Workstation, &mut egui::Ui);

/// A notice under the part of the panel it concerns: green for done, red for an error.
fn show_notice(ui: &mut egui::Ui, notice: &Option<Result<String, String>>) {
    match notice {
        Some(Ok(text)) => {
            ui.colored_label(egui::Color32::from_rgb(110, 200, 110), text);
        }
        Some(Err(text)) => {
            ui.colored_label(ui.visuals().error_fg_color, text);
        }
        None => {}
    }
}

impl eframe::App for Workstation {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.status = self.session.status();
        self.world = self.session.robot().scene();
        self.take_events();
        if let Some(player) = &mut self.replay {
            player.advance(f64::from(ui.input(|i| i.stable_dt)));
        }
        if let Some(headset) = &self.headset {
            headset.set_lag(self.teleop_plots.arm_lag());
            headset.set_camera(self.choices.camera.clone());
        }
        if self.teleoperating() && !self.headset_drives() {
            if !ui.ctx().egui_wants_keyboard_input() {
                ui.input(|i| self.operator.read_keys(i));
            }
            self.session.operator_frame(self.operator.frame());
        }
        self.teleop_plots
            .sample(&self.status, &self.operator.frame());
        self.reproduction_plots.sample(&self.status);
        egui::Panel::top("top").show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(380.0)
            .show(ui, |ui| self.side_panel(ui));
        self.central(ui);
        ui.ctx().request_repaint_after(REPAINT_EVERY);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, Choices::STORAGE_KEY, &self.choices);
    }
}
