//! The task on the simulator's table: what each of the task's frames stands for (one of the
//! scene's objects in the detector's order, the box, or where one hand lets go into the other
//! the handover point), putting the objects down before each demonstration and reproduction
//! (the scene-setup port), the scripted operator's actions for the task's placements
//! ([`placements`]), and whether the objects ended as the task puts them.

use embody_lbd::{Destination, FrameSource, Placement, Task, placements};
use embody_robot::{Arrangement, OperatorAction, SceneConfig, SceneSetup, SceneState, Side};
use nalgebra::{Point3, Vector3};
use rand::Rng;
use std::sync::Arc;

use super::records::{DemoError, FramePosition};
use super::settings::{ObjectArea, Placing};
use crate::mission::operator::{HandActions, HumanStyle};
use crate::workstation::{Session, SessionError, arm_side};

/// Objects are put down at least this far apart (centre to centre, metres): a 4 cm cube's
/// diagonal and a finger's room.
const OBJECT_CLEARANCE_M: f64 = 0.07;

/// Draws of a layout before giving up on keeping the objects apart.
const LAYOUT_DRAWS: usize = 100;

/// Where the right hand holds the object's centre at the handover, at the middle of its spread:
/// in front of the robot, a little to the right of the midline so that the left closes beside
/// it on the midline, 25 cm over the table.
const HANDOVER_IN_BASE: [f64; 3] = [0.70, -0.015, 0.05];

/// How far from its home (each axis, metres) the handover point is drawn. Narrow across, as it
/// was drawn when pointing down held each wrist 0.22 rad from its roll limit and teleoperation's
/// IK (no restarts) stopped a hand 2.75 mm short at 1 cm past the midline; pointing down as it
/// is now, streamed from the ready spot to 5 cm past it (x 0.70, endpoint z 0.035), it stops
/// 0.00 mm short.
const HANDOVER_SPREAD_M: [f64; 3] = [0.03, 0.005, 0.02];

/// What each of the task's frames stands for in the scene.
#[derive(Clone, Debug)]
enum FrameObject {
    /// The scene's object of this name, this tall.
    Object { name: String, height_m: f64 },
    /// The box.
    Box,
    /// A point in the air where the hands meet.
    Handover,
}

/// A task set on a session's table.
#[derive(Debug)]
pub(crate) struct Stage {
    task: Task,
    plan: Vec<Placement>,
    /// Per task frame.
    objects: Vec<FrameObject>,
    /// Where the scene has each object frame's object, (x, y), base frame.
    home: Vec<[f64; 2]>,
    /// The arms the scripted operator moves.
    sides: Vec<Side>,
}

impl Stage {
    /// `task` on the table of `session`, whose simulator was started with `scene` (where the
    /// objects' heights come from).
    pub(crate) fn new(
        session: &Session,
        task: &Task,
        scene: &SceneConfig,
    ) -> Result<Self, DemoError> {
        Self::with_heights(session, task, &|name| {
            scene
                .objects
                .iter()
                .find(|c| c.name == name)
                .map_or(0.0, |c| c.size.z)
        })
    }

    /// `task` on the table of `session`'s simulator in this process, the objects' heights as
    /// its scene has them now.
    pub(crate) fn on_live_table(session: &Session, task: &Task) -> Result<Self, DemoError> {
        let scene = session.robot().scene().ok_or_else(|| {
            DemoError::Scene("the robot shows no scene: it is not the simulator".to_owned())
        })?;
        Self::with_heights(session, task, &|name| {
            scene.object(name).map_or(0.0, |o| o.size.z)
        })
    }

    fn with_heights(
        session: &Session,
        task: &Task,
        height_of: &dyn Fn(&str) -> f64,
    ) -> Result<Self, DemoError> {
        let plan = placements(task);
        let sides = operator_sides(task, &plan)?;
        let arranged = arrangement(session)?;
        let objects = frame_objects(task, &plan, &arranged, height_of)?;
        let home = objects
            .iter()
            .filter_map(|o| match o {
                FrameObject::Object { name, .. } => arranged.object(name).map(|o| {
                    let p = o.position_in_base;
                    [p.x, p.y]
                }),
                FrameObject::Box | FrameObject::Handover => None,
            })
            .collect();
        Ok(Self {
            task: task.clone(),
            plan,
            objects,
            home,
            sides,
        })
    }

    /// The arms the scripted operator moves.
    pub(crate) fn sides(&self) -> &[Side] {
        &self.sides
    }

    /// A spot for each object, (x, y), drawn as `placing` says and apart from each other.
    pub(crate) fn draw_spots(
        &self,
        placing: &Placing,
        rng: &mut impl Rng,
    ) -> Result<Vec<[f64; 2]>, DemoError> {
        let apart = |spots: &[[f64; 2]]| {
            spots.iter().enumerate().all(|(i, a)| {
                spots[i + 1..]
                    .iter()
                    .all(|b| (a[0] - b[0]).hypot(a[1] - b[1]) >= OBJECT_CLEARANCE_M)
            })
        };
        std::iter::repeat_with(|| {
            self.home
                .iter()
                .map(|&h| placing.draw(h, rng))
                .collect::<Vec<_>>()
        })
        .take(LAYOUT_DRAWS)
        .find(|s| apart(s))
        .ok_or_else(|| {
            DemoError::Scene(format!(
                "no layout with the objects {OBJECT_CLEARANCE_M} m apart in {LAYOUT_DRAWS} draws"
            ))
        })
    }

    /// Puts the objects down at `spots` (as [`Self::draw_spots`] gives them) and draws the
    /// handover point near its home; returns each frame's position (an object's centre, the
    /// box's bottom centre `box_bottom`, the handover point).
    pub(crate) fn put_down(
        &self,
        session: &Session,
        spots: &[[f64; 2]],
        box_bottom: Point3<f64>,
        rng: &mut impl Rng,
    ) -> Result<Vec<Point3<f64>>, DemoError> {
        let mut spots = spots.iter();
        self.objects
            .iter()
            .map(|o| match o {
                FrameObject::Object { name, .. } => {
                    let &xy = spots
                        .next()
                        .ok_or_else(|| DemoError::Scene(format!("no spot for `{name}`")))?;
                    put_object_down(session, name, xy)
                }
                FrameObject::Box => Ok(box_bottom),
                FrameObject::Handover => Ok(Point3::from(HANDOVER_IN_BASE)
                    + Vector3::from_fn(|i, _| {
                        let spread = HANDOVER_SPREAD_M[i];
                        rng.random_range(-spread..=spread)
                    })),
            })
            .collect()
    }

    /// The operator's actions for the placements in order, with the frames at `frames`: each
    /// object onto the top of what it goes on by then, or into the box, or handed from the right
    /// hand to the left and into the box (as [`operator_sides`] accepts it).
    pub(crate) fn operator_actions(
        &self,
        style: &HumanStyle,
        rng: &mut impl Rng,
        frames: &[Point3<f64>],
    ) -> HandActions {
        let arms = self.task.arms();
        // Where each frame's object stands now, as the placements move them.
        let mut centres = frames.to_vec();
        let height = |i: usize| match self.objects.get(i) {
            Some(FrameObject::Object { height_m, .. }) => *height_m,
            _ => 0.0,
        };
        let mut actions = HandActions::default();
        let mut placements = self.plan.iter();
        while let Some(p) = placements.next() {
            let (Some(&object), Some(&onto)) = (
                centres.get(p.object),
                centres.get(match p.destination {
                    Destination::OnObject(under) => under,
                    Destination::Box | Destination::Hand(_) => p.released_at,
                }),
            ) else {
                continue;
            };
            let hand = actions.of_mut(arm_side(arms[p.arm].name));
            match p.destination {
                Destination::Box => hand.extend(style.grab_and_place(rng, object, onto).actions()),
                Destination::OnObject(under) => {
                    let top = onto + Vector3::z() * (height(under) / 2.0);
                    let carried = height(p.object);
                    if let Some(c) = centres.get_mut(p.object) {
                        *c = top + Vector3::z() * (carried / 2.0);
                    }
                    hand.extend(style.place_onto(rng, object, carried, top).actions());
                }
                Destination::Hand(_) => {
                    let Some(&box_bottom) =
                        placements.next().and_then(|to| centres.get(to.released_at))
                    else {
                        continue;
                    };
                    // Both hands start the handover together.
                    let secs =
                        |a: &[OperatorAction]| a.iter().map(OperatorAction::secs).sum::<f64>();
                    let behind = secs(&actions.right) - secs(&actions.left);
                    actions.left.push(OperatorAction::Hold {
                        secs: behind.max(0.0),
                    });
                    actions.right.push(OperatorAction::Hold {
                        secs: (-behind).max(0.0),
                    });
                    let (right, left) = style.handover(rng, object, onto, box_bottom).actions();
                    actions.right.extend(right);
                    actions.left.extend(left);
                }
            }
        }
        actions
    }

    /// Whether every placement's object ended where it goes (a handover: where the next
    /// placement puts it). The simulator in this process shows its whole scene; over ROS the
    /// scene-setup services tell only what holds each object: enough for the box, not for one
    /// object on another.
    pub(crate) fn all_placed(&self, session: &Session) -> Result<bool, DemoError> {
        let name = |i: usize| match self.objects.get(i) {
            Some(FrameObject::Object { name, .. }) => Some(name.as_str()),
            _ => None,
        };
        if let Some(scene) = session.robot().scene() {
            return Ok(self.plan.iter().all(|p| placed_in(&scene, p, name)));
        }
        let arranged = arrangement(session)?;
        Ok(self
            .plan
            .iter()
            .all(|p| match (name(p.object), p.destination) {
                (Some(object), Destination::Box) => arranged.is_in_box(object),
                (Some(_), Destination::Hand(_)) => true,
                (Some(_), Destination::OnObject(_)) | (None, _) => false,
            }))
    }

    /// The frames at `frames` by the task's names.
    pub(crate) fn named(&self, frames: &[Point3<f64>]) -> Vec<(String, Point3<f64>)> {
        self.task
            .frames()
            .iter()
            .zip(frames)
            .map(|(f, p)| (f.name.clone(), *p))
            .collect()
    }

    /// The frames at `frames`, for a record.
    pub(crate) fn positions(&self, frames: &[Point3<f64>]) -> Vec<FramePosition> {
        self.task
            .frames()
            .iter()
            .zip(frames)
            .map(|(f, p)| FramePosition {
                name: f.name.clone(),
                position: (*p).into(),
            })
            .collect()
    }

    /// The task's placements.
    pub(crate) fn plan(&self) -> &[Placement] {
        &self.plan
    }
}

/// Whether placement `p`'s object, named by frame as `name` says, ended where it goes in
/// `scene`.
fn placed_in<'a>(
    scene: &SceneState,
    p: &Placement,
    name: impl Fn(usize) -> Option<&'a str>,
) -> bool {
    match (name(p.object), p.destination) {
        (Some(object), Destination::Box) => scene.is_in_container(object),
        (Some(object), Destination::OnObject(under)) => {
            name(under).is_some_and(|under| scene.is_on(object, under))
        }
        (Some(_), Destination::Hand(_)) => true,
        (None, _) => false,
    }
}

/// Per task frame, what it stands for: the detected frames the scene's objects in order, a
/// typed one the handover point where one hand lets go into the other, else the box.
fn frame_objects(
    task: &Task,
    plan: &[Placement],
    arranged: &Arrangement,
    height_of: &dyn Fn(&str) -> f64,
) -> Result<Vec<FrameObject>, DemoError> {
    let mut objects = arranged.objects.iter();
    task.frames()
        .iter()
        .enumerate()
        .map(|(i, frame)| match frame.source {
            FrameSource::Detected => objects
                .next()
                .map(|o| FrameObject::Object {
                    name: o.name.clone(),
                    height_m: height_of(&o.name),
                })
                .ok_or_else(|| {
                    DemoError::Scene(format!(
                        "the scene has {} objects, too few for the task `{}`",
                        arranged.objects.len(),
                        task.name()
                    ))
                }),
            FrameSource::Typed => Ok(
                if plan
                    .iter()
                    .any(|p| p.released_at == i && matches!(p.destination, Destination::Hand(_)))
                {
                    FrameObject::Handover
                } else {
                    FrameObject::Box
                },
            ),
            FrameSource::Column => Err(DemoError::Scene(format!(
                "the frame `{}` comes from files only: the simulator cannot set it",
                frame.name
            ))),
        })
        .collect()
}

/// The arms the scripted operator moves for `plan`, checking that it can: placements by either
/// hand, each handover from the right hand to the left followed by the left's placement of the
/// same object into the box.
fn operator_sides(task: &Task, plan: &[Placement]) -> Result<Vec<Side>, DemoError> {
    let side = |arm: usize| arm_side(task.arms()[arm].name);
    let mut placements = plan.iter();
    while let Some(p) = placements.next() {
        let fits = match p.destination {
            Destination::Hand(_) => {
                side(p.arm) == Side::Right
                    && placements.next().is_some_and(|then| {
                        side(then.arm) == Side::Left
                            && then.object == p.object
                            && then.destination == Destination::Box
                    })
            }
            Destination::Box | Destination::OnObject(_) => true,
        };
        if !fits {
            return Err(DemoError::Scene(format!(
                "the task `{}`: the scripted operator places with either hand, or hands over \
                 from the right to the left and the left puts it in the box",
                task.name()
            )));
        }
    }
    Ok(task.arms().iter().map(|a| arm_side(a.name)).collect())
}

/// The robot's scene setup (the simulator's, in this process or over ROS).
fn scene_setup(session: &Session) -> Result<&Arc<dyn SceneSetup>, DemoError> {
    Ok(session.robot().scene_setup().map_err(SessionError::from)?)
}

/// Where the box and the objects are now.
pub(crate) fn arrangement(session: &Session) -> Result<Arrangement, DemoError> {
    scene_setup(session)?
        .arrangement()
        .map_err(|e| DemoError::Scene(e.to_string()))
}

/// Moves the box to a place drawn in `area`, if any; returns where its bottom's centre is.
pub(crate) fn put_box_down(
    session: &Session,
    area: Option<ObjectArea>,
    rng: &mut impl Rng,
) -> Result<Point3<f64>, DemoError> {
    match area {
        Some(area) => scene_setup(session)?.place_box(area.draw(rng)),
        None => scene_setup(session)?
            .arrangement()
            .map(|a| a.box_bottom_in_base),
    }
    .map_err(|e| DemoError::Scene(e.to_string()))
}

/// Puts the object down at `xy` and returns where its centre is.
fn put_object_down(session: &Session, name: &str, xy: [f64; 2]) -> Result<Point3<f64>, DemoError> {
    scene_setup(session)?
        .place_object(name, xy)
        .map_err(|e| DemoError::Scene(e.to_string()))
}
