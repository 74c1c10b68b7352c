//! Baxter's own three cameras, in the head and in each hand, and the choice of those streamed:
//! the robot streams at most two of them at once (Rethink's SDK refuses to open a third).

use std::fmt;
use std::str::FromStr;

use nalgebra::{Translation3, UnitQuaternion, Vector3};

use crate::{Pose, Side};

/// One of Baxter's cameras. Its name is its URDF link, its frame id and its topics' folder
/// (`/cameras/<name>/image`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum BaxterCamera {
    /// The camera above the head's screen.
    Head,
    /// The camera in a hand, looking out between the gripper's fingers.
    Hand(Side),
}

impl BaxterCamera {
    /// The three, head first.
    pub const ALL: [Self; 3] = [Self::Head, Self::Hand(Side::Left), Self::Hand(Side::Right)];

    /// The camera's name: its URDF link and frame id (`head_camera`, `left_hand_camera`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Head => "head_camera",
            Self::Hand(Side::Left) => "left_hand_camera",
            Self::Hand(Side::Right) => "right_hand_camera",
        }
    }

    /// The short name `--cameras` takes (`head`, `left_hand`, `right_hand`).
    pub fn short_name(self) -> &'static str {
        let name = self.name();
        name.strip_suffix("_camera").unwrap_or(name)
    }

    /// The image topic Baxter publishes it on (`/cameras/right_hand_camera/image`), with
    /// `camera_info` beside it.
    pub fn image_topic(self) -> String {
        format!("/cameras/{}/image", self.name())
    }

    /// The camera's optical frame (z forward, x right, y down) on its URDF link. The hand
    /// cameras' links are optical frames already (the Gazebo model's sensors look along the
    /// link's z with image down along its y); the head camera's link has x to the left and y up,
    /// so its optical frame is the link turned half a turn about z.
    pub fn optical_in_link(self) -> Pose {
        match self {
            Self::Head => Pose::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
            ),
            Self::Hand(_) => Pose::identity(),
        }
    }
}

impl fmt::Display for BaxterCamera {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.short_name())
    }
}

impl FromStr for BaxterCamera {
    type Err = String;

    /// A short name (`right_hand`) or a full one (`right_hand_camera`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        Self::ALL
            .into_iter()
            .find(|c| c.short_name() == s || c.name() == s)
            .ok_or_else(|| format!("no camera {s:?}: Baxter has head, left_hand and right_hand"))
    }
}

/// The Baxter cameras streamed: one or two, each once, in the order given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StreamedCameras(Vec<BaxterCamera>);

impl StreamedCameras {
    /// The most Baxter streams at once.
    pub const MAX: usize = 2;

    /// `cameras`, or why Baxter cannot stream them: none, more than two, or one twice.
    pub fn new(cameras: Vec<BaxterCamera>) -> Result<Self, String> {
        if cameras.is_empty() || cameras.len() > Self::MAX {
            return Err(format!(
                "Baxter streams one or two of its three cameras at once, not {}",
                cameras.len()
            ));
        }
        if let Some(twice) = cameras
            .iter()
            .enumerate()
            .find_map(|(i, c)| cameras[..i].contains(c).then_some(c))
        {
            return Err(format!("{twice} is named twice"));
        }
        Ok(Self(cameras))
    }

    /// The cameras, in the order given.
    pub fn cameras(&self) -> &[BaxterCamera] {
        &self.0
    }
}

/// The head camera alone, as the simulator streamed before the hands had cameras.
impl Default for StreamedCameras {
    fn default() -> Self {
        Self(vec![BaxterCamera::Head])
    }
}

impl fmt::Display for StreamedCameras {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.0.iter().map(|c| c.short_name()).collect();
        f.write_str(&names.join(","))
    }
}

impl FromStr for StreamedCameras {
    type Err = String;

    /// A comma-separated list: `head,right_hand`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let cameras = s
            .split(',')
            .map(str::parse)
            .collect::<Result<Vec<BaxterCamera>, _>>()?;
        Self::new(cameras)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Baxter, RobotState};

    #[test]
    fn lists_of_cameras_parse_and_baxter_streams_at_most_two() {
        let picked: StreamedCameras = "head, right_hand".parse().unwrap();
        assert_eq!(
            picked.cameras(),
            [BaxterCamera::Head, BaxterCamera::Hand(Side::Right)]
        );
        assert_eq!(picked.to_string(), "head,right_hand");
        assert_eq!(
            "left_hand_camera".parse::<BaxterCamera>(),
            Ok(BaxterCamera::Hand(Side::Left))
        );
        for bad in ["head,left_hand,right_hand", "head,head", "", "wrist"] {
            let error = bad.parse::<StreamedCameras>().unwrap_err();
            assert!(!error.is_empty(), "{bad}");
        }
        assert_eq!(
            BaxterCamera::Hand(Side::Right).image_topic(),
            "/cameras/right_hand_camera/image"
        );
    }

    #[test]
    fn every_camera_is_a_link_of_the_urdf_and_the_hands_look_out_of_the_grippers() {
        let baxter = Baxter::embedded().unwrap();
        let state = RobotState::at_rest(&baxter, 0.0);
        let poses = baxter.link_poses_by_name(&state);
        for camera in BaxterCamera::ALL {
            assert!(poses.contains_key(camera.name()), "{}", camera.name());
        }
        for side in Side::BOTH {
            let hand = poses[match side {
                Side::Left => "left_hand",
                Side::Right => "right_hand",
            }];
            let camera =
                poses[BaxterCamera::Hand(side).name()] * BaxterCamera::Hand(side).optical_in_link();
            let forward = camera.rotation * Vector3::z();
            let approach = hand.rotation * Vector3::z();
            assert!(forward.dot(&approach) > 0.999, "{forward} vs {approach}");
        }
    }
}
