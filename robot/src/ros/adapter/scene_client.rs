//! The scene-setup port over ROS: `embody sim`'s own services ([`crate::ros::names`]), called
//! when asked. On a real Baxter nothing answers them, and each call says so.

use std::time::Duration;

use nalgebra::Point3;
use roslibrust::RosServiceType;

use super::RosLink;
use crate::ros::msg::embody_msgs;
use crate::ros::names;
use crate::ros::scene_setup::{arrangement_from_msg, point_from_msg};
use crate::{Arrangement, SceneSetup, SceneSetupError, SceneState};

/// Longest wait for a scene-setup service (it answers from memory; the rest is the master's
/// lookup and a TCP connection).
const CALL_TIMEOUT: Duration = Duration::from_secs(5);

impl RosLink {
    /// Calls `service` once, on a connection of its own.
    fn call_scene_service<T: RosServiceType>(
        &self,
        service: &str,
        request: &T::Request,
    ) -> Result<T::Response, SceneSetupError> {
        let failed = |reason: String| SceneSetupError::Call {
            service: service.to_owned(),
            reason,
        };
        let node = self
            .shared
            .node
            .lock()
            .clone()
            .ok_or_else(|| failed("not on the ROS master".to_owned()))?;
        let runtime = self
            .runtime
            .as_ref()
            .ok_or_else(|| failed("the ROS node has stopped".to_owned()))?;
        let call = async {
            let client = node
                .service_client::<T>(service)
                .await
                .map_err(|e| format!("{e} (is the robot `embody sim`?)"))?;
            client.call(request).await.map_err(|e| e.to_string())
        };
        runtime
            .block_on(async { tokio::time::timeout(CALL_TIMEOUT, call).await })
            .map_err(|_| failed(format!("no answer within {} s", CALL_TIMEOUT.as_secs())))?
            .map_err(failed)
    }
}

impl SceneSetup for RosLink {
    fn place_object(
        &self,
        name: &str,
        position_xy: [f64; 2],
    ) -> Result<Point3<f64>, SceneSetupError> {
        let [x, y] = position_xy;
        let request = embody_msgs::PlaceObjectRequest {
            name: name.to_owned(),
            x,
            y,
        };
        let response = self.call_scene_service::<embody_msgs::PlaceObject>(
            names::PLACE_OBJECT_SERVICE,
            &request,
        )?;
        if !response.found {
            return Err(SceneSetupError::NoSuchObject {
                name: name.to_owned(),
            });
        }
        Ok(point_from_msg(&response.position))
    }

    fn place_box(&self, position_xy: [f64; 2]) -> Result<Point3<f64>, SceneSetupError> {
        let [x, y] = position_xy;
        let request = embody_msgs::PlaceBoxRequest { x, y };
        let response =
            self.call_scene_service::<embody_msgs::PlaceBox>(names::PLACE_BOX_SERVICE, &request)?;
        Ok(point_from_msg(&response.bottom_center))
    }

    fn arrangement(&self) -> Result<Arrangement, SceneSetupError> {
        let response = self.call_scene_service::<embody_msgs::GetArrangement>(
            names::ARRANGEMENT_SERVICE,
            &embody_msgs::GetArrangementRequest {},
        )?;
        arrangement_from_msg(&response).ok_or_else(|| SceneSetupError::Call {
            service: names::ARRANGEMENT_SERVICE.to_owned(),
            reason: "a malformed answer (lists of different lengths, or an unknown support)"
                .to_owned(),
        })
    }

    /// `None`: `embody sim`'s services tell the arrangement, not the table or the objects'
    /// shapes and colours.
    fn scene(&self) -> Option<SceneState> {
        None
    }
}
