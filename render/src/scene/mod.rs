//! The 3D scene: lit meshes with per-instance transforms and colours, and line overlays.

mod camera;
mod lines;
mod renderer;

pub use camera::SceneCamera;
pub use lines::{LineSegment, axes, box_wireframe};
pub use renderer::{Lighting, MeshHandle, MeshInstance, Scene, SceneRenderer, SceneView};
