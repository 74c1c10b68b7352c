//! Baxter's camera services as the SDK's `CameraController` calls them: `/cameras/list` names the
//! simulator's cameras (whatever its camera set holds), `/cameras/open` and `/cameras/close`
//! start and stop a camera's images. The simulator renders at its own size and rate: the
//! settings an open asks for are not applied, and the first open that sends some says so.

use std::collections::BTreeSet;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use parking_lot::Mutex;
use roslibrust::ros1::ServiceServer;

use crate::CameraSource;
use crate::ros::msg::baxter_core_msgs::{
    CloseCamera, CloseCameraResponse, ListCameras, ListCamerasResponse, OpenCamera,
    OpenCameraResponse,
};
use crate::ros::session::RosNode;

/// Baxter's answer for a camera it does not have (`errno` `ENODEV`).
const NO_SUCH_CAMERA: i32 = 19;

/// The cameras whose images are stopped (`/cameras/close`).
pub(super) type ClosedCameras = Arc<Mutex<BTreeSet<String>>>;

/// Advertises the three services for `cameras` (none: an empty list).
pub(super) async fn advertise(
    node: &RosNode,
    cameras: Option<Arc<dyn CameraSource>>,
    closed: &ClosedCameras,
) -> Result<Vec<ServiceServer>, String> {
    let names = move || {
        cameras
            .as_ref()
            .map(|c| c.camera_names())
            .unwrap_or_default()
    };
    let listed = names.clone();
    let list = node
        .advertise_service::<ListCameras, _>("/cameras/list", move |_| {
            Ok(ListCamerasResponse { cameras: listed() })
        })
        .await?;
    let (opened, to_open, said) = (
        names.clone(),
        Arc::clone(closed),
        Arc::new(AtomicBool::new(false)),
    );
    let open = node
        .advertise_service::<OpenCamera, _>("/cameras/open", move |request| {
            if !opened().contains(&request.name) {
                return Ok(OpenCameraResponse { err: NO_SUCH_CAMERA });
            }
            if !said.swap(true, Ordering::Relaxed) {
                let s = &request.settings;
                tracing::error!(
                    "/cameras/open {}: the settings ({}x{} at {} fps, {} controls) are not supported, the simulator renders at its own size and rate",
                    request.name,
                    s.width,
                    s.height,
                    s.fps,
                    s.controls.len()
                );
            }
            to_open.lock().remove(&request.name);
            Ok(OpenCameraResponse { err: 0 })
        })
        .await?;
    let to_close = Arc::clone(closed);
    let close = node
        .advertise_service::<CloseCamera, _>("/cameras/close", move |request| {
            if !names().contains(&request.name) {
                return Ok(CloseCameraResponse {
                    err: NO_SUCH_CAMERA,
                });
            }
            to_close.lock().insert(request.name);
            Ok(CloseCameraResponse { err: 0 })
        })
        .await?;
    Ok(vec![list, open, close])
}
