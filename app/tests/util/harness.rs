//! The desktop workstation's test harness: a [`Workstation`] on the in-process simulator over a
//! temporary folder, stepped in real time by `egui_kittest`, read through its AccessKit labels.

use std::path::Path;
use std::time::{Duration, Instant};

use egui::Vec2;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use embody::gui::Workstation;
use embody::workstation::{Activity, RobotChoice, Session, SimChoice};
use embody_lbd::Task;
use embody_robot::SceneConfig;

pub const WINDOW: Vec2 = Vec2::new(1440.0, 900.0);

/// A workstation on the simulator over `dir`'s `demos/` and `model.json`; `None` (skipped, or a
/// failure under CI) where there is no wgpu adapter.
pub fn workstation(
    test: &str,
    dir: &Path,
    camera_fps: f64,
) -> Option<Harness<'static, Workstation>> {
    workstation_of_task(test, dir, camera_fps, "grab-and-place")
}

/// [`workstation`] for the task `assets/tasks/<task>.toml`, on the simulator's scene
/// `assets/scenes/<task>.toml` where there is one (else the default scene).
pub fn workstation_of_task(
    test: &str,
    dir: &Path,
    camera_fps: f64,
    task: &str,
) -> Option<Harness<'static, Workstation>> {
    // Says why it skips, and fails under CI=true, as the render tests do.
    drop(embody_render::testing::device(test)?);
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets");
    let task = Task::read(&assets.join(format!("tasks/{task}.toml"))).unwrap();
    let scene_file = assets.join(format!("scenes/{}.toml", task.name()));
    let scene = if scene_file.exists() {
        SceneConfig::from_toml_file(&scene_file).unwrap()
    } else {
        SceneConfig::default()
    };
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps,
        scene,
        ..SimChoice::default()
    }))
    .unwrap();
    session.wait_for_state(Duration::from_secs(5)).unwrap();
    let (demos, model) = (dir.join("demos"), dir.join("model.json"));
    let harness = Harness::builder()
        .with_size(WINDOW)
        .wgpu()
        .build_eframe(move |cc| Workstation::with_demos_dir(cc, session, task, demos, model));
    Some(harness)
}

/// Steps the real app in real time until `done`, or fails naming `what`.
pub fn step_until(
    harness: &mut Harness<'_, Workstation>,
    limit: Duration,
    what: &str,
    mut done: impl FnMut(&Harness<'_, Workstation>) -> bool,
) {
    let deadline = Instant::now() + limit;
    loop {
        harness.step();
        if done(harness) {
            return;
        }
        assert!(
            Instant::now() < deadline,
            "{what} within {limit:?}; the session: {:?}",
            harness.state().session().status()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Clicks Teleoperate and steps until the session teleoperates.
pub fn start_teleoperating(harness: &mut Harness<'_, Workstation>) {
    harness.get_by_label("Teleoperate").click();
    step_until(
        harness,
        Duration::from_secs(5),
        "teleoperation starts",
        |h| {
            matches!(
                h.state().session().status().activity,
                Activity::Teleoperating(_)
            )
        },
    );
}

pub fn shows(harness: &Harness<'_, Workstation>, text: &str) -> bool {
    harness.query_all_by_label_contains(text).next().is_some()
}

/// Trains on the six test demonstrations with a fixed K and no leave-one-out (quick in a debug
/// build), through the panel's own controls.
pub fn train(harness: &mut Harness<'_, Workstation>) {
    harness.get_by_label("fixed").click();
    harness.get_by_label("leave-one-out column").click();
    harness.step();
    harness.get_by_label("Train on 6 demonstrations").click();
    step_until(harness, Duration::from_secs(180), "training ends", |h| {
        shows(h, "trained on 6 demonstrations")
    });
}
