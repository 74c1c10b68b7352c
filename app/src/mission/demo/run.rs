//! Running the mission: the scripted operator demonstrates the task N times with the objects
//! put down anew each time, the session trains on the CSVs read back, and M reproductions with
//! new positions are judged by what the simulator saw.

use std::sync::Arc;
use std::time::Instant;

use embody_lbd::{Demonstration, TrainingSettings};
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::records::{
    DemoError, DemoRecord, DemoRun, PhaseTimes, TrialRecord, ends, point_text, supports_text,
};
use super::session::{
    lockstep_session, read_back, record_performed, reproduced, return_to_ready, ros_session,
};
use super::settings::DemoSettings;
use super::stage::{Stage, arrangement, put_box_down};
use crate::mission::operator::HumanStyle;
use crate::workstation::{Evidence, RecordRequest, ReproduceRequest, Session, TrainRequest};

/// Attempts the operator gets per demonstration.
const DEMO_ATTEMPTS: usize = 3;

/// Runs the mission; `progress` hears a line per step.
pub fn run(settings: DemoSettings, progress: &dyn Fn(&str)) -> Result<DemoRun, DemoError> {
    let session = match &settings.ros {
        None => lockstep_session(settings.sim_choice())?,
        Some(ros) => ros_session(ros)?,
    };
    let stage = Stage::new(&session, &settings.task, &settings.scene)?;
    let scene = arrangement(&session)?;
    let demos_dir = settings.out.join("demos");
    std::fs::create_dir_all(&demos_dir).map_err(|e| DemoError::io(&demos_dir, &e))?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut times = PhaseTimes::default();

    let started = Instant::now();
    return_to_ready(&session, &mut rng, settings.ready_spread_m, stage.sides())?;
    let mut demos = Vec::new();
    let mut demonstrations = Vec::new();
    for demo in 1..=settings.demos {
        let (record, demonstration) =
            demonstrate(&session, &stage, &settings, &mut rng, demo, progress)?;
        progress(&format!(
            "demonstration {demo}: object at {}, {} states over {:.1} s",
            point_text(record.object.into()),
            record.samples,
            record.duration_secs
        ));
        demos.push(record);
        demonstrations.push(demonstration);
    }
    times.demonstrations_secs = started.elapsed().as_secs_f64();

    let started = Instant::now();
    progress("training");
    let training = session.train_here(&TrainRequest {
        demos: demonstrations.clone(),
        settings: TrainingSettings {
            task: settings.task.clone(),
            ..settings.training.clone()
        },
        out: Some(settings.out.join("model.json")),
    })?;
    times.training_secs = started.elapsed().as_secs_f64();
    let model = Arc::new(training.model.clone());
    progress(&format!("K = {}", model.selection.k));
    let reproduction = ReproduceRequest::new(Arc::clone(&model));

    let started = Instant::now();
    let mut trials = Vec::new();
    for trial in 1..=settings.trials {
        let box_bottom = put_box_down(&session, settings.box_area, &mut rng)?;
        let spots = stage.draw_spots(&settings.trial_placing, &mut rng)?;
        let record = reproduce_trial(
            &session,
            &stage,
            &reproduction,
            &spots,
            box_bottom,
            trial,
            &mut rng,
        )?;
        progress(&format!(
            "trial {trial}: object at {}, {}",
            point_text(record.object.into()),
            record.failure.as_deref().unwrap_or("success")
        ));
        trials.push(record);
        return_to_ready(&session, &mut rng, settings.ready_spread_m, stage.sides())?;
    }
    times.reproductions_secs = started.elapsed().as_secs_f64();
    times.robot_secs = session.clock().now_secs();
    Ok(DemoRun {
        box_bottom: scene.box_bottom_in_base,
        box_outer_size_m: scene.box_outer_size.into(),
        reproduction_rate_hz: reproduction.rate_hz,
        settings,
        demos,
        demonstrations,
        training,
        trials,
        times,
    })
}

/// Demonstration `demo`: the objects put down, recording started, the operator doing the task,
/// recording stopped; again, up to [`DEMO_ATTEMPTS`] times, until the objects end as the task
/// puts them.
fn demonstrate(
    session: &Session,
    stage: &Stage,
    settings: &DemoSettings,
    rng: &mut impl Rng,
    demo: usize,
    progress: &dyn Fn(&str),
) -> Result<(DemoRecord, Demonstration), DemoError> {
    let task = &settings.task;
    let file = settings.out.join("demos").join(format!("demo{demo}.mcap"));
    for attempts in 1..=DEMO_ATTEMPTS {
        let box_bottom = put_box_down(session, settings.box_area, rng)?;
        let spots = stage.draw_spots(&settings.placing, rng)?;
        let frames = stage.put_down(session, &spots, box_bottom, rng)?;
        let request = RecordRequest {
            task: task.clone(),
            frames: stage.named(&frames),
            rate_hz: settings.record_rate_hz,
            ..RecordRequest::new(file.clone())
        };
        let style = HumanStyle::draw(rng);
        let actions = stage.operator_actions(&style, rng, &frames);
        let recording = record_performed(session, &request, &style, actions)?;
        let placed = stage.all_placed(session)?;
        let ended = (!placed)
            .then(|| arrangement(session).map(|a| supports_text(&a)))
            .transpose()?;
        return_to_ready(session, rng, settings.ready_spread_m, stage.sides())?;
        let Some(ended) = ended else {
            let demonstration = read_back(task, &recording.csv)?;
            let (object, r#box) = ends(&frames, stage.plan());
            let record = DemoRecord {
                demo,
                frames: stage.positions(&frames),
                object: object.into(),
                r#box: r#box.into(),
                mcap: recording.mcap,
                csv: recording.csv,
                samples: recording.samples,
                duration_secs: recording.duration_secs,
                attempts,
            };
            return Ok((record, demonstration));
        };
        progress(&format!(
            "demonstration {demo}, attempt {attempts}: the objects did not end as the task puts \
             them ({ended})"
        ));
    }
    Err(DemoError::Operator {
        demo,
        attempts: DEMO_ATTEMPTS,
    })
}

/// One reproduction of `request` with the objects put down at `spots` and the box at
/// `box_bottom`, judged by what the simulator saw.
pub(crate) fn reproduce_trial(
    session: &Session,
    stage: &Stage,
    request: &ReproduceRequest,
    spots: &[[f64; 2]],
    box_bottom: Point3<f64>,
    trial: usize,
    rng: &mut impl Rng,
) -> Result<TrialRecord, DemoError> {
    let frames = stage.put_down(session, spots, box_bottom, rng)?;
    let began = session.clock().now_secs();
    let mut result = reproduced(
        session,
        ReproduceRequest {
            frames: stage.named(&frames),
            ..request.clone()
        },
    )?;
    // Over ROS the reproduction tells the task from the gripper alone, which lets go over the box
    // whether or not the object falls in; where the objects ended is the simulator's to say.
    if result.task.evidence == Evidence::Gripper {
        result.task.placed &= stage.all_placed(session)?;
    }
    Ok(TrialRecord::of(
        result,
        &request.model,
        trial,
        session.clock().now_secs() - began,
    ))
}
