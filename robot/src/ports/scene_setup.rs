//! The scene port: setting a simulated world up, what a person does by hand at a real robot's
//! table (put an object or the box down somewhere else), which only a simulator can be asked to
//! do, and reading it back, what only a simulator can tell: where everything lies, and on what
//! (the [`Arrangement`], which judges a task), and the whole scene (which draws it). Every front
//! end reads the world here, so the workstation and the mission see the same one.

use nalgebra::{Point3, Vector3};

use crate::{ObjectSupport, SceneState};

/// Why a scene could not be set up or looked at as asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneSetupError {
    /// The scene has no object of that name.
    #[error("the scene has no object called `{name}`")]
    NoSuchObject {
        /// The name asked for.
        name: String,
    },
    /// The simulator could not be asked (over ROS: its service is not there, or did not answer).
    #[error("{service}: {reason}")]
    Call {
        /// The service.
        service: String,
        /// Why.
        reason: String,
    },
}

/// One object of the world: where it is and what it rests on.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedObject {
    /// Its name, e.g. `"cube"`.
    pub name: String,
    /// Its centre, base frame.
    pub position_in_base: Point3<f64>,
    /// What holds it up.
    pub support: ObjectSupport,
}

/// Where the world's box and objects are.
#[derive(Clone, Debug, PartialEq)]
pub struct Arrangement {
    /// The box's bottom centre, base frame.
    pub box_bottom_in_base: Point3<f64>,
    /// The box's outer length (x), width (y) and height (z), metres.
    pub box_outer_size: Vector3<f64>,
    /// The objects, in the scene's order.
    pub objects: Vec<PlacedObject>,
}

impl Arrangement {
    /// The simulator's scene, as arranged.
    pub fn of_scene(scene: &SceneState) -> Self {
        Self {
            box_bottom_in_base: scene.container.bottom_center_in_base,
            box_outer_size: scene.container.outer_size,
            objects: scene
                .objects
                .iter()
                .map(|o| PlacedObject {
                    name: o.name.clone(),
                    position_in_base: o.pose_in_base.translation.vector.into(),
                    support: o.support,
                })
                .collect(),
        }
    }

    /// The object called `name`.
    pub fn object(&self, name: &str) -> Option<&PlacedObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// Whether the object called `name` lies in the box.
    pub fn is_in_box(&self, name: &str) -> bool {
        self.object(name)
            .is_some_and(|o| o.support == ObjectSupport::Container)
    }
}

/// A world whose objects can be put down by hand and read back.
pub trait SceneSetup: Send + Sync {
    /// Puts the object called `name` down at (x, y) in the base frame, standing on whatever is
    /// under it; a gripper holding it lets go of it first. Returns where its centre came to rest.
    fn place_object(
        &self,
        name: &str,
        position_xy: [f64; 2],
    ) -> Result<Point3<f64>, SceneSetupError>;

    /// Moves the box (the container) to stand with its bottom's centre at (x, y) in the base
    /// frame; whatever lay in it falls onto what is under it now. Returns its bottom's centre.
    fn place_box(&self, position_xy: [f64; 2]) -> Result<Point3<f64>, SceneSetupError>;

    /// Where the box and the objects are now.
    fn arrangement(&self) -> Result<Arrangement, SceneSetupError>;

    /// The whole scene now (the table, the box, each object's pose, size, colour and support),
    /// where the port holds it: the simulator in this process does; over ROS only the
    /// [`arrangement`](Self::arrangement) travels, and this is `None`.
    fn scene(&self) -> Option<SceneState>;
}
