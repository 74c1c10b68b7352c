//! The robot and the simulator's world as a [`Scene`] for the renderer: Baxter's URDF visuals at
//! the link poses of a state, and the simulator's world: the Xtion on his head, the room, the
//! table, the box and the objects.

use embody_render::{MeshHandle, MeshInstance, Scene, SceneRenderer, TriangleMesh};
use embody_robot::{
    Baxter, BaxterCamera, HeadMountedCamera, JointPositions, Pose, RobotState, SceneState, Side,
    VisualGeometry,
};
use nalgebra::{Isometry3, Matrix4, Vector3};

use crate::{sim_room, theme};

/// The Xtion's body, in its optical frame's axes (x right, y down, z forward), metres: ASUS's
/// 18 x 3.5 x 5 cm (width, depth, height), the lens at the middle of its front face.
const XTION_BODY_M: [f64; 3] = [0.18, 0.05, 0.035];

/// Segments around a cylinder and rings of a sphere: smooth enough at 640x400.
const ROUND_SEGMENTS: u32 = 24;

/// Where a scene is seen from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Viewpoint {
    /// From outside the robot: everything is drawn.
    Outside,
    /// From Baxter's head camera, which sits inside the head: the head's links are not drawn.
    HeadCamera,
}

/// The Xtion's optical frame (z forward, x right, y down) in Baxter's base frame at head pan
/// `pan`, for rendering its images.
pub fn xtion_optical_in_base(
    xtion: &HeadMountedCamera,
    baxter: &Baxter,
    pan: f64,
) -> Isometry3<f32> {
    xtion.optical_in_base(baxter, pan).cast::<f32>()
}

/// The links around the head camera, hidden from its own view.
const HEAD_LINKS: [&str; 3] = ["head", "screen", "display"];

/// The arm a link of Baxter's URDF belongs to, by its name: `right_…` and the gripper's
/// `r_gripper_…` are the right arm's.
fn arm_of_link(link: &str) -> Option<Side> {
    let arm = link.split('_').next()?;
    match arm {
        "left" | "l" => Some(Side::Left),
        "right" | "r" => Some(Side::Right),
        _ => None,
    }
}

/// One drawable piece of a link: a mesh and where it sits on the link, scale included.
struct LinkPart {
    link_index: usize,
    on_head: bool,
    /// The arm whose joints move it (its links, hand and gripper), if any.
    on_arm: Option<Side>,
    mesh: MeshHandle,
    link_from_mesh: Matrix4<f32>,
    color: [f32; 4],
}

/// Baxter's visuals uploaded to a [`SceneRenderer`], ready to be posed by a state.
pub struct RobotScene {
    parts: Vec<LinkPart>,
    /// A 1 m cube, scaled per box (the table, the box's walls, objects, the room, the Xtion).
    unit_cube: MeshHandle,
    xtion: HeadMountedCamera,
}

fn to_matrix(pose: &Pose) -> Matrix4<f32> {
    pose.cast::<f32>().to_homogeneous()
}

impl RobotScene {
    /// Uploads every visual of `baxter`'s model. A mesh file that does not load is logged and drawn
    /// as a small sphere, so a broken mesh never hides the rest of the robot.
    pub fn new(device: &wgpu::Device, renderer: &mut SceneRenderer, baxter: &Baxter) -> Self {
        let unit_cube = renderer.add_mesh(device, &TriangleMesh::cuboid([1.0, 1.0, 1.0]));
        let mut parts = Vec::new();
        for visual in baxter.model().visuals() {
            let link_from_visual = to_matrix(&visual.visual_in_link);
            let mut add = |mesh: &TriangleMesh, visual_from_mesh: Matrix4<f32>| {
                parts.push(LinkPart {
                    link_index: visual.link_index,
                    on_head: HEAD_LINKS.contains(&visual.link.as_str()),
                    on_arm: arm_of_link(&visual.link),
                    mesh: renderer.add_mesh(device, mesh),
                    link_from_mesh: link_from_visual * visual_from_mesh,
                    color: visual.rgba,
                });
            };
            match &visual.geometry {
                VisualGeometry::Box { size } => {
                    let s = size.cast::<f32>();
                    add(&TriangleMesh::cuboid([s.x, s.y, s.z]), Matrix4::identity());
                }
                VisualGeometry::Cylinder { radius, length } => add(
                    &TriangleMesh::cylinder(*radius as f32, *length as f32, ROUND_SEGMENTS),
                    Matrix4::identity(),
                ),
                VisualGeometry::Capsule { radius, length } => {
                    let (r, l) = (*radius as f32, *length as f32);
                    add(
                        &TriangleMesh::cylinder(r, l, ROUND_SEGMENTS),
                        Matrix4::identity(),
                    );
                    let cap = TriangleMesh::sphere(r, ROUND_SEGMENTS / 2);
                    for end in [-0.5, 0.5] {
                        add(
                            &cap,
                            Matrix4::new_translation(&Vector3::new(0.0, 0.0, end * l)),
                        );
                    }
                }
                VisualGeometry::Sphere { radius } => add(
                    &TriangleMesh::sphere(*radius as f32, ROUND_SEGMENTS / 2),
                    Matrix4::identity(),
                ),
                VisualGeometry::Mesh { path, scale } => {
                    let s = scale.cast::<f32>();
                    match TriangleMesh::load(path, [s.x, s.y, s.z]) {
                        Ok(mesh) => add(&mesh, Matrix4::identity()),
                        Err(e) => {
                            tracing::warn!("{}: {e}; drawn as a sphere", path.display());
                            add(&TriangleMesh::sphere(0.03, 8), Matrix4::identity());
                        }
                    }
                }
            }
        }
        Self {
            parts,
            unit_cube,
            xtion: HeadMountedCamera::xtion(),
        }
    }

    /// The robot at `state`, and the world the simulator reports, if any, with the sim's Xtion on
    /// the robot's head, as seen from `viewpoint`. (The Xtion's own view needs nothing hidden:
    /// its body lies behind its lens.)
    pub fn scene(
        &self,
        baxter: &Baxter,
        state: &RobotState,
        world: Option<&SceneState>,
        viewpoint: Viewpoint,
    ) -> Scene {
        let link_poses = baxter.link_poses(state);
        let mut instances: Vec<MeshInstance> = self
            .parts
            .iter()
            .filter(|part| !(part.on_head && viewpoint == Viewpoint::HeadCamera))
            .filter_map(|part| {
                let base_from_link = link_poses.get(part.link_index)?;
                Some(MeshInstance {
                    mesh: part.mesh,
                    world_from_mesh: to_matrix(base_from_link) * part.link_from_mesh,
                    color: part.color,
                })
            })
            .collect();
        let mut cuboid = |pose: &Pose, size: &Vector3<f64>, color| {
            instances.push(MeshInstance {
                mesh: self.unit_cube,
                world_from_mesh: to_matrix(pose)
                    * Matrix4::new_nonuniform_scaling(&size.cast::<f32>()),
                color,
            });
        };
        if let Some(world) = world {
            // The sim's Xtion (a real Baxter's camera mount is its own).
            let body_in_optical = Pose::translation(0.0, 0.0, -XTION_BODY_M[2] / 2.0);
            cuboid(
                &(self.xtion.optical_in_base(baxter, state.head.pan) * body_in_optical),
                &Vector3::from(XTION_BODY_M),
                theme::XTION,
            );
            for room in sim_room::room_boxes(world.floor_z) {
                cuboid(&room.pose_in_base, &room.size, room.color);
            }
            cuboid(&world.table.pose_in_base(), &world.table.size, theme::TABLE);
            for (pose, size) in world.container.parts() {
                cuboid(&pose, &size, theme::CONTAINER);
            }
            for object in &world.objects {
                cuboid(
                    &object.pose_in_base,
                    &object.size,
                    theme::object(object.color),
                );
            }
        }
        Scene {
            instances,
            ..Scene::default()
        }
    }
}

impl RobotScene {
    /// `side`'s arm, in `color` (translucent), at `joints` with the rest of the robot at
    /// `state`: a posture shown before the arm moves there.
    pub fn arm_at(
        &self,
        baxter: &Baxter,
        state: &RobotState,
        side: Side,
        joints: &JointPositions,
        color: [f32; 4],
    ) -> Vec<MeshInstance> {
        let mut posed = *state;
        posed.arm_mut(side).joints = *joints;
        let link_poses = baxter.link_poses(&posed);
        self.parts
            .iter()
            .filter(|part| part.on_arm == Some(side))
            .filter_map(|part| {
                Some(MeshInstance {
                    mesh: part.mesh,
                    world_from_mesh: to_matrix(link_poses.get(part.link_index)?)
                        * part.link_from_mesh,
                    color,
                })
            })
            .collect()
    }
}

/// Baxter's `camera`'s optical frame (z forward, x right, y down) in Baxter's base frame at
/// `state`: its URDF link's pose, and the optical frame on it.
pub fn camera_optical_in_base(
    baxter: &Baxter,
    state: &RobotState,
    camera: BaxterCamera,
) -> Option<Isometry3<f32>> {
    let link = baxter
        .link_poses_by_name(state)
        .get(camera.name())
        .copied()?;
    Some((link * camera.optical_in_link()).cast::<f32>())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_arm_s_links_and_gripper_belong_to_it_and_the_rest_to_neither() {
        let baxter = Baxter::embedded().unwrap();
        let mut arms = [0, 0];
        for visual in baxter.model().visuals() {
            match arm_of_link(&visual.link) {
                Some(side) => arms[side as usize] += 1,
                None => assert!(
                    !visual.link.contains("gripper") && !visual.link.contains("elbow"),
                    "{}",
                    visual.link
                ),
            }
        }
        assert!(arms[0] > 5 && arms[0] == arms[1], "{arms:?}");
    }
}
