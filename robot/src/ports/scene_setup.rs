//! Setting a simulated world up: what a person does by hand at a real robot's table (put an
//! object or the box down somewhere else), which only a simulator can be asked to do.

/// Why a scene could not be set up as asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneSetupError {
    /// The scene has no object of that name.
    #[error("the scene has no object called `{name}`")]
    NoSuchObject {
        /// The name asked for.
        name: String,
    },
}

/// A world whose objects can be put down by hand.
pub trait SceneSetup: Send + Sync {
    /// Puts the object called `name` down at (x, y) in the base frame, standing on whatever is
    /// under it; a gripper holding it lets go of it first.
    fn place_object(&self, name: &str, position_xy: [f64; 2]) -> Result<(), SceneSetupError>;

    /// Moves the box (the container) to stand with its bottom's centre at (x, y) in the base
    /// frame; whatever lay in it falls onto what is under it now.
    fn place_box(&self, position_xy: [f64; 2]);
}
