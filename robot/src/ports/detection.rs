//! Objects the robot sees, in its base frame.

use nalgebra::Point3;

/// One detected object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DetectedObject {
    /// The detector's object id (`find_object_2d`'s, or the simulator's: 1 upwards in scene
    /// order).
    pub id: u32,
    /// The object's position in Baxter's base frame, metres.
    pub position_in_base: Point3<f64>,
}

/// An object detector (`find_object_2d` over ROS, the simulated Xtion in-process).
pub trait ObjectDetector: Send + Sync {
    /// The objects in the latest detection.
    fn detected_objects(&self) -> Vec<DetectedObject>;
}
