//! The SDK's input and output: `Navigator`, `DigitalIO`, `CameraController` and the camera
//! list, and `baxter_examples`' IK service client.

use std::time::Duration;

use crate::harness::{field, output_text, start, start_with_cameras};

const NAVIGATORS_CUFFS_AND_CAMERAS: &str = r#"
import rospy, baxter_interface
from baxter_core_msgs.srv import ListCameras
rospy.init_node('sdk_io')
for at in ('left', 'right', 'torso_left', 'torso_right'):
    navigator = made(baxter_interface.Navigator, at)
    print('navigator', at, navigator.wheel, navigator.button0, navigator.button1,
          navigator.button2)
light = baxter_interface.DigitalIO('torso_left_inner_light')
light.set_output(True)
print('light', light.is_output, light.state)
cuff = baxter_interface.DigitalIO('left_lower_cuff')
print('cuff', cuff.is_output, cuff.state)
rospy.wait_for_service('/cameras/list', 10)
print('cameras', ' '.join(sorted(rospy.ServiceProxy('/cameras/list', ListCameras)().cameras)))
camera = baxter_interface.CameraController('head_camera')
camera.resolution = (640, 400)
camera.close()
print('camera', 'opened and closed')
"#;

#[test]
fn the_sdks_navigators_cuffs_lights_and_camera_controller_find_the_sim() {
    let Some(running) = start_with_cameras("2") else {
        return;
    };
    let out = running.sdk.script_run(
        &running.core,
        NAVIGATORS_CUFFS_AND_CAMERAS,
        &[],
        Duration::from_secs(120),
    );
    let text = output_text(&out);
    for at in ["left", "right", "torso_left", "torso_right"] {
        assert!(
            text.contains(&format!("navigator {at} 0 False False False")),
            "{text}"
        );
    }
    assert_eq!(field(&text, "light"), "True True", "{text}");
    assert_eq!(field(&text, "cuff"), "False False", "{text}");
    let logged = running.logged();
    // The sim's camera set (rendered offscreen, on Mesa without a GPU).
    assert!(
        field(&text, "cameras")
            .split(' ')
            .any(|c| c == "head_camera"),
        "{text}"
    );
    assert_eq!(field(&text, "camera"), "opened and closed", "{text}");
    assert!(
        logged.contains("/cameras/open head_camera: the settings (640x400"),
        "the sim did not say it ignores camera settings:\n{logged}"
    );
}

#[test]
fn baxter_examples_ik_service_client_finds_a_solution_for_each_limb() {
    let Some(running) = start() else {
        return;
    };
    let client = running
        .sdk
        .script("baxter_examples", "ik_service_client.py");
    for limb in ["left", "right"] {
        let out = running.sdk.python(
            &running.core,
            &[&client, "-l", limb],
            Duration::from_secs(60),
        );
        let text = output_text(&out);
        assert!(out.status.success(), "{limb}: {text}");
        assert!(
            text.contains("SUCCESS - Valid Joint Solution Found"),
            "{limb}: {text}"
        );
    }
}
