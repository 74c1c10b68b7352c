//! Demonstrations for the tests that train: what a teleoperator gives in the default scene.

use std::path::Path;

use embody_robot::gripper_pointing_down;

/// Straight-line grab-and-place demonstrations with the right arm, as a teleoperator would
/// give them in the default scene: from in front of the robot down onto the object (`p_o`
/// around the sim's cube, at its centre), close, up, over the box, open 15 cm above its floor
/// (`p_f`, the box's bottom centre).
/// `count` of them, each `slowness` times as long (640 samples at 1).
pub fn write_demos(dir: &Path, count: usize, slowness: f64) {
    write_demos_turning(dir, count, slowness, None);
}

/// [`write_demos`], and with `turn_rad` the hand's orientation as well (quaternion columns, the
/// task `assets/tasks/grab-and-place-oriented.toml`): pointing down at the start, turned by
/// `turn_rad` about the vertical on the way to the object, and so to the end.
pub fn write_demos_turning(dir: &Path, count: usize, slowness: f64, turn_rad: Option<f64>) {
    let start = [0.60, -0.45, 0.10];
    for d in 0..count {
        let wobble = |k: usize| ((d * 7 + k * 3) % 11) as f64 / 11.0 * 0.06 - 0.03;
        let p_o = [0.65 + wobble(0), -0.20 + wobble(1), -0.175];
        let p_f = [0.55 + wobble(2), -0.40 + wobble(3), -0.20];
        let above_o = [p_o[0], p_o[1], p_o[2] + 0.15];
        let above_f = [p_f[0], p_f[1], p_f[2] + 0.2];
        let orientation = if turn_rad.is_some() {
            "right_qx,right_qy,right_qz,right_qw,"
        } else {
            ""
        };
        let mut text = format!(
            "time,right_x,right_y,right_z,{orientation}right_grip,p_o_x,p_o_y,p_o_z,p_f_x,p_f_y,\
             p_f_z\n"
        );
        let mut t = 0.0;
        let segments = [
            (start, above_o, 150_u32, 0.0),
            (above_o, p_o, 100, 0.0),
            // The operator waits for the fingers to close before lifting.
            (p_o, p_o, 100, 1.0),
            (p_o, above_o, 80, 1.0),
            (above_o, above_f, 150, 1.0),
            (above_f, above_f, 60, 0.0),
        ];
        for (segment, (a, b, n, grip)) in segments.into_iter().enumerate() {
            let n = (f64::from(n) * slowness).round() as usize;
            for i in 0..n {
                let s = i as f64 / (n - 1) as f64;
                let s = s * s * (3.0 - 2.0 * s);
                let p: Vec<f64> = (0..3).map(|k| a[k] + (b[k] - a[k]) * s).collect();
                let quaternion = turn_rad.map(|turn| {
                    let yaw = if segment == 0 { turn * s } else { turn };
                    let q = gripper_pointing_down(yaw).into_inner();
                    [q.i, q.j, q.k, q.w]
                });
                let row: Vec<String> = [t, p[0], p[1], p[2]]
                    .iter()
                    .chain(quaternion.iter().flatten())
                    .chain(&[grip])
                    .chain(&p_o)
                    .chain(&p_f)
                    .map(|v| v.to_string())
                    .collect();
                text += &(row.join(",") + "\n");
                t += 0.01;
            }
        }
        std::fs::write(dir.join(format!("demo{d}.csv")), text).unwrap();
    }
}
