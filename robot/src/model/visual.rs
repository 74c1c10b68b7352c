//! What a link looks like, in terms a renderer understands without knowing URDF.

use std::path::PathBuf;

use nalgebra::Vector3;

use crate::Pose;

/// The shape of one visual element, metres.
#[derive(Clone, Debug, PartialEq)]
pub enum VisualGeometry {
    /// A box centred on its origin, full edge lengths along x, y, z.
    Box {
        /// Edge lengths.
        size: Vector3<f64>,
    },
    /// A cylinder centred on its origin, its axis along z.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// A capsule centred on its origin, its axis along z (cylinder part `length` long).
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylinder between the two half spheres.
        length: f64,
    },
    /// A sphere centred on its origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file that exists on this machine (its `package://` URI already resolved).
    Mesh {
        /// The resolved file.
        path: PathBuf,
        /// Per-axis scale to apply to the mesh's vertices.
        scale: Vector3<f64>,
    },
}

/// One visual element of a link: a shape, where it sits on the link, and its colour.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkVisual {
    /// Name of the link it belongs to.
    pub link: String,
    /// Index of that link in [`crate::RobotModel::links`], parallel to the poses of
    /// [`crate::RobotModel::link_poses`].
    pub link_index: usize,
    /// Where the shape sits in the link frame: `link_from_visual`.
    pub visual_in_link: Pose,
    /// The shape.
    pub geometry: VisualGeometry,
    /// Linear RGBA in 0..1 (the URDF material's colour, or grey).
    pub rgba: [f32; 4],
}

/// Colour of visuals whose URDF gives none.
pub(crate) const DEFAULT_RGBA: [f32; 4] = [0.6, 0.6, 0.6, 1.0];

/// Shape drawn in place of a mesh file that could not be found and has no primitive collision.
pub(crate) const FALLBACK_GEOMETRY: VisualGeometry = VisualGeometry::Sphere { radius: 0.03 };
