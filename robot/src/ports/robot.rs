//! One robot and what it offers, as a front end sees it: never a concrete adapter.

use std::sync::Arc;

use crate::{
    CameraSource, ObjectDetector, RobotIkService, RobotLink, SceneSetup, SceneState, StateStream,
    StatusSource, SubtaskProtocol,
};

/// A capability a robot may lack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Capability {
    /// Camera images.
    Cameras,
    /// Detected objects.
    Detection,
    /// The sub-task protocol.
    Subtasks,
    /// The robot's own IK service.
    IkService,
    /// Every state as it arrives.
    StateStream,
    /// Objects put down by hand (a simulator).
    SceneSetup,
}

impl Capability {
    fn describe(self) -> &'static str {
        match self {
            Self::Cameras => "cameras",
            Self::Detection => "object detection",
            Self::Subtasks => "the sub-task protocol",
            Self::IkService => "an IK service",
            Self::StateStream => "a stream of every state",
            Self::SceneSetup => "a world whose objects can be put down by hand",
        }
    }
}

/// A capability the robot does not have.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{robot} offers no {}", .capability.describe())]
pub struct Unavailable {
    /// Which robot (`sim`, a master's URI).
    pub robot: String,
    /// What it lacks.
    pub capability: Capability,
}

/// A robot: the link that commands it, and each capability it has.
#[derive(Clone)]
pub struct Robot {
    link: Arc<dyn RobotLink>,
    status: Arc<dyn StatusSource>,
    cameras: Option<Arc<dyn CameraSource>>,
    detector: Option<Arc<dyn ObjectDetector>>,
    subtasks: Option<Arc<dyn SubtaskProtocol>>,
    ik_service: Option<Arc<dyn RobotIkService>>,
    states: Option<Arc<dyn StateStream>>,
    scene_setup: Option<Arc<dyn SceneSetup>>,
}

impl std::fmt::Debug for Robot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Robot")
            .field("endpoint", &self.status.link_status().endpoint)
            .finish_non_exhaustive()
    }
}

impl Robot {
    /// A robot that is commanded through `link` and reports its health through `status`, with no
    /// other capability yet (add them with the `with_` calls).
    pub fn new(link: Arc<dyn RobotLink>, status: Arc<dyn StatusSource>) -> Self {
        Self {
            link,
            status,
            cameras: None,
            detector: None,
            subtasks: None,
            ik_service: None,
            states: None,
            scene_setup: None,
        }
    }

    /// With cameras.
    pub fn with_cameras(mut self, cameras: Arc<dyn CameraSource>) -> Self {
        self.cameras = Some(cameras);
        self
    }

    /// With an object detector.
    pub fn with_detector(mut self, detector: Arc<dyn ObjectDetector>) -> Self {
        self.detector = Some(detector);
        self
    }

    /// With the sub-task protocol.
    pub fn with_subtasks(mut self, subtasks: Arc<dyn SubtaskProtocol>) -> Self {
        self.subtasks = Some(subtasks);
        self
    }

    /// With the robot's own IK service.
    pub fn with_ik_service(mut self, ik_service: Arc<dyn RobotIkService>) -> Self {
        self.ik_service = Some(ik_service);
        self
    }

    /// With every state as it arrives.
    pub fn with_state_stream(mut self, states: Arc<dyn StateStream>) -> Self {
        self.states = Some(states);
        self
    }

    /// With objects that can be put down by hand.
    pub fn with_scene_setup(mut self, scene_setup: Arc<dyn SceneSetup>) -> Self {
        self.scene_setup = Some(scene_setup);
        self
    }

    /// Putting the world's objects down by hand, and reading them back.
    pub fn scene_setup(&self) -> Result<&Arc<dyn SceneSetup>, Unavailable> {
        self.scene_setup
            .as_ref()
            .ok_or_else(|| self.lacks(Capability::SceneSetup))
    }

    /// The whole scene now, where the robot's scene port holds it ([`SceneSetup::scene`]: the
    /// simulator in this process); `None` for a robot without one.
    pub fn scene(&self) -> Option<SceneState> {
        self.scene_setup.as_ref()?.scene()
    }

    /// Every state as it arrives.
    pub fn state_stream(&self) -> Result<&Arc<dyn StateStream>, Unavailable> {
        self.states
            .as_ref()
            .ok_or_else(|| self.lacks(Capability::StateStream))
    }

    /// The link commands go through.
    pub fn link(&self) -> &Arc<dyn RobotLink> {
        &self.link
    }

    /// The connection's health.
    pub fn status(&self) -> &Arc<dyn StatusSource> {
        &self.status
    }

    /// The cameras.
    pub fn cameras(&self) -> Result<&Arc<dyn CameraSource>, Unavailable> {
        self.cameras
            .as_ref()
            .ok_or_else(|| self.lacks(Capability::Cameras))
    }

    /// The object detector.
    pub fn detector(&self) -> Result<&Arc<dyn ObjectDetector>, Unavailable> {
        self.detector
            .as_ref()
            .ok_or_else(|| self.lacks(Capability::Detection))
    }

    /// The sub-task protocol.
    pub fn subtasks(&self) -> Result<&Arc<dyn SubtaskProtocol>, Unavailable> {
        self.subtasks
            .as_ref()
            .ok_or_else(|| self.lacks(Capability::Subtasks))
    }

    /// The robot's own IK service.
    pub fn ik_service(&self) -> Result<&Arc<dyn RobotIkService>, Unavailable> {
        self.ik_service
            .as_ref()
            .ok_or_else(|| self.lacks(Capability::IkService))
    }

    fn lacks(&self, capability: Capability) -> Unavailable {
        Unavailable {
            robot: self.status.link_status().endpoint,
            capability,
        }
    }
}
