//! Scene render tests: the pinhole projection of the offscreen camera, and golden images of the
//! primitives and of a real Baxter mesh.

// Helpers outside `#[test]` fns unwrap too: in a test, a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use embody_render::{
    CameraIntrinsics, Lighting, MeshInstance, OffscreenTarget, OrbitCamera, Scene, SceneCamera,
    SceneRenderer, TriangleMesh, axes, box_wireframe,
};
use nalgebra::{
    Isometry3, Matrix3, Matrix4, Point3, Rotation3, Translation3, UnitQuaternion, Vector3,
};

use common::{Tolerance, assert_snapshot};

const BOX_COLOR: [f32; 4] = [0.9, 0.6, 0.1, 1.0];

/// The optical frame of a camera at `position` looking along world +x, world z up in the image:
/// written out by hand (x right = world -y, y down = world -z, z forward = world +x) rather than
/// through `look_at`, so the test checks the convention.
fn camera_looking_along_x(position: Point3<f32>) -> Isometry3<f32> {
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        -Vector3::y(),
        -Vector3::z(),
        Vector3::x(),
    ]));
    Isometry3::from_parts(
        Translation3::from(position.coords),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

#[test]
fn a_box_lands_where_the_pinhole_puts_it() {
    let Some(gpu) = common::device("projection") else {
        return;
    };
    let (device, queue) = (&gpu.device, &gpu.queue);
    let mut renderer = SceneRenderer::new(device, OffscreenTarget::COLOR_FORMAT);
    let cube = renderer.add_mesh(device, &TriangleMesh::cuboid([0.04; 3]));
    let intrinsics = CameraIntrinsics::baxter_head_camera();
    let mut camera = SceneCamera::new(device, &renderer, "head camera", intrinsics);
    let eye = Point3::new(0.1, 0.05, 0.6);
    let world_from_optical = camera_looking_along_x(eye);
    // The box sits to the camera's right (world -y) and below it (world -z).
    let centre = Point3::new(1.6, -0.25, 0.35);
    let scene = Scene {
        instances: vec![MeshInstance {
            mesh: cube,
            world_from_mesh: Matrix4::new_translation(&centre.coords),
            color: BOX_COLOR,
        }],
        ..Default::default()
    };
    let image = camera
        .render_rgba(device, queue, &renderer, &world_from_optical, &scene)
        .unwrap();
    assert_eq!(image.dimensions(), (640, 400));

    // Pinhole math by hand: in the optical frame the box is at (0.30, 0.25, 1.50) m.
    let (x, y, z) = (-(centre.y - eye.y), -(centre.z - eye.z), centre.x - eye.x);
    let p = &intrinsics.pinhole;
    let expected = (p.fx * x / z + p.cx, p.fy * y / z + p.cy);
    assert!(
        expected.0 > p.cx && expected.1 > p.cy,
        "right of and below the centre"
    );

    // Centroid of the box's pixels (red channel well above the background's 63).
    let (mut sum_u, mut sum_v, mut count) = (0.0, 0.0, 0.0);
    for (u, v, px) in image.enumerate_pixels() {
        if px[0] > 110 {
            sum_u += u as f32;
            sum_v += v as f32;
            count += 1.0;
        }
    }
    assert!(count > 50.0, "box not visible ({count} pixels)");
    let found = (sum_u / count, sum_v / count);
    // The centroid of a small cube seen slightly off-axis sits within a few tenths of a pixel of
    // its centre's projection (perspective shifts it by about size² / distance² of its size);
    // 0.75 px still rejects a half-pixel convention error plus any sign or axis error.
    let error = ((found.0 - expected.0).powi(2) + (found.1 - expected.1).powi(2)).sqrt();
    assert!(
        error < 0.75,
        "box centroid at {found:?}, pinhole says {expected:?}"
    );

    let jpeg = camera
        .render_jpeg(device, queue, &renderer, &world_from_optical, &scene, 90)
        .unwrap();
    let decoded = image::load_from_memory(&jpeg).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (640, 400));
}

/// Renders `scene` with an orbit camera into a small image.
fn render_orbit(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    renderer: &SceneRenderer,
    orbit: &OrbitCamera,
    scene: &Scene,
    size: (u32, u32),
) -> image::RgbaImage {
    let view = orbit.view_camera(size.0, size.1, 0.8);
    let p = view.pinhole;
    let intrinsics = CameraIntrinsics::new(p.fx, p.fy, p.cx, p.cy, p.width, p.height).unwrap();
    let mut camera = SceneCamera::new(device, renderer, "orbit", intrinsics);
    camera
        .render_rgba(device, queue, renderer, &view.world_from_view, scene)
        .unwrap()
}

/// Golden images (made on lavapipe). llvmpipe through GL and lavapipe are both Mesa's LLVM
/// rasterizer: triangles come out identical (worst channel difference 0 measured), but GL
/// rasterizes 1-pixel lines slightly differently (19 of 19,200 pixels of `primitives`
/// measured). So: a channel difference of 8 for rounding, and 0.25% of the pixels beyond it,
/// about twice what was measured. A moved, missing or wrongly lit shape changes far more.
fn golden_tolerance(size: (u32, u32)) -> Tolerance {
    Tolerance {
        channel: 8,
        max_differing_pixels: (size.0 * size.1 / 400) as usize,
    }
}

#[test]
fn primitives_match_their_golden_image() {
    let Some(gpu) = common::device("primitives") else {
        return;
    };
    let (device, queue) = (&gpu.device, &gpu.queue);
    let mut renderer = SceneRenderer::new(device, OffscreenTarget::COLOR_FORMAT);
    let table = renderer.add_mesh(device, &TriangleMesh::cuboid([0.8, 1.2, 0.05]));
    let cylinder = renderer.add_mesh(device, &TriangleMesh::cylinder(0.08, 0.3, 24));
    let sphere = renderer.add_mesh(device, &TriangleMesh::sphere(0.1, 12));
    let at = |x: f32, y: f32, z: f32| Matrix4::new_translation(&Vector3::new(x, y, z));
    let target = Isometry3::translation(0.1, 0.3, 0.35);
    let mut lines = axes(&target, 0.15).to_vec();
    lines.extend(box_wireframe(
        &Isometry3::translation(0.0, 0.0, 0.3),
        [0.6, 1.0, 0.5],
        [0.2, 0.8, 1.0, 1.0],
    ));
    let scene = Scene {
        instances: vec![
            MeshInstance {
                mesh: table,
                world_from_mesh: at(0.0, 0.0, 0.0),
                color: [0.5, 0.35, 0.2, 1.0],
            },
            MeshInstance {
                mesh: cylinder,
                world_from_mesh: at(0.1, -0.3, 0.175),
                color: [0.1, 0.4, 0.9, 1.0],
            },
            // Non-uniform scale: an ellipsoid, lit through the inverse-transpose normals.
            MeshInstance {
                mesh: sphere,
                world_from_mesh: at(-0.15, 0.2, 0.125)
                    * Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, 1.5, 0.8)),
                color: [0.9, 0.2, 0.2, 1.0],
            },
            MeshInstance {
                mesh: sphere,
                world_from_mesh: at(0.25, 0.25, 0.1),
                color: [0.2, 0.8, 0.3, 1.0],
            },
        ],
        translucent: Vec::new(),
        lines,
        lighting: Lighting::default(),
    };
    let orbit = OrbitCamera {
        target: Point3::new(0.0, 0.0, 0.15),
        distance_m: 2.2,
        azimuth_rad: 0.5,
        elevation_rad: 0.5,
    };
    let size = (160, 120);
    let image = render_orbit(device, queue, &renderer, &orbit, &scene, size);
    assert_snapshot("primitives", &image, golden_tolerance(size));
}

/// Frames a mesh from its bounding box, whatever unit it came in.
fn framing(mesh: &TriangleMesh) -> OrbitCamera {
    let (lo, hi) = mesh.positions.iter().fold(
        (Vector3::repeat(f32::MAX), Vector3::repeat(f32::MIN)),
        |(lo, hi), p| (lo.inf(&Vector3::from(*p)), hi.sup(&Vector3::from(*p))),
    );
    OrbitCamera {
        target: Point3::from((lo + hi) / 2.0),
        distance_m: (hi - lo).norm() * 1.4,
        azimuth_rad: 0.7,
        elevation_rad: 0.4,
    }
}

#[test]
fn baxter_meshes_match_their_golden_images() {
    let Some(baxter) = embody_render::testing::shared_baxter_dir("baxter_meshes") else {
        return;
    };
    let Some(gpu) = common::device("baxter_meshes") else {
        return;
    };
    let (device, queue) = (&gpu.device, &gpu.queue);
    let mut renderer = SceneRenderer::new(device, OffscreenTarget::COLOR_FORMAT);
    // The head's COLLADA and an elbow's STL: both loaders of mesh-loader.
    for (name, file) in [
        (
            "baxter_head_h0_dae",
            "baxter_description/meshes/head/H0.DAE",
        ),
        (
            "baxter_elbow_e1_stl",
            "baxter_description/meshes/lower_elbow/E1.STL",
        ),
    ] {
        let mesh = TriangleMesh::load(&baxter.join(file), [1.0; 3]).unwrap();
        let orbit = framing(&mesh);
        let handle = renderer.add_mesh(device, &mesh);
        let scene = Scene {
            instances: vec![MeshInstance {
                mesh: handle,
                world_from_mesh: Matrix4::identity(),
                color: [0.75, 0.1, 0.1, 1.0],
            }],
            ..Default::default()
        };
        let size = (128, 128);
        let image = render_orbit(device, queue, &renderer, &orbit, &scene, size);
        assert_snapshot(name, &image, golden_tolerance(size));
    }
}

/// A translucent box in front of an opaque one shows both, blended by its alpha in linear
/// light; one behind an opaque box is hidden by it.
#[test]
fn translucent_meshes_blend_in_front_and_hide_behind() {
    let Some(gpu) = common::device("translucent") else {
        return;
    };
    let (device, queue) = (&gpu.device, &gpu.queue);
    let mut renderer = SceneRenderer::new(device, OffscreenTarget::COLOR_FORMAT);
    let cube = renderer.add_mesh(device, &TriangleMesh::cuboid([0.2; 3]));
    let mut camera = SceneCamera::new(
        device,
        &renderer,
        "translucent",
        CameraIntrinsics::baxter_head_camera(),
    );
    let eye = camera_looking_along_x(Point3::origin());
    let at = |x: f32, y: f32| Matrix4::new_translation(&Vector3::new(x, y, 0.0));
    let opaque = MeshInstance {
        mesh: cube,
        world_from_mesh: at(2.0, 0.0),
        color: BOX_COLOR,
    };
    const ALPHA: f32 = 0.4;
    let ghost_color = [0.1, 0.4, 0.9, ALPHA];
    // In front of the opaque box and to its left (world +y), overlapping half of it; and
    // straight behind it.
    let in_front = MeshInstance {
        mesh: cube,
        world_from_mesh: at(1.5, 0.08),
        color: ghost_color,
    };
    let behind = MeshInstance {
        mesh: cube,
        world_from_mesh: at(3.0, 0.0),
        color: ghost_color,
    };
    let mut render = |instances: Vec<MeshInstance>, translucent: Vec<MeshInstance>| {
        let scene = Scene {
            instances,
            translucent,
            ..Default::default()
        };
        camera
            .render_rgba(device, queue, &renderer, &eye, &scene)
            .unwrap()
    };
    let opaque_only = render(vec![opaque], vec![]);
    let ghost_solid = render(
        vec![MeshInstance {
            color: [0.1, 0.4, 0.9, 1.0],
            ..in_front
        }],
        vec![],
    );
    let both = render(vec![opaque], vec![in_front, behind]);
    let p = CameraIntrinsics::baxter_head_camera().pinhole;
    // Along the centre row, by the tangent of the angle right of the axis: the opaque box spans
    // ±0.05, the ghost in front -0.12 to 0.013, the one behind ±0.033.
    let at_tangent = |t: f32| ((p.cx + p.fx * t) as u32, p.cy as u32);
    let (u, v) = at_tangent(-0.025);
    let linear =
        |image: &image::RgbaImage, u, v, c: usize| common::srgb_to_linear(image.get_pixel(u, v)[c]);
    for c in 0..3 {
        let expected =
            ALPHA * linear(&ghost_solid, u, v, c) + (1.0 - ALPHA) * linear(&opaque_only, u, v, c);
        let got = linear(&both, u, v, c);
        // 8-bit sRGB steps near these values are under 0.01 in linear light.
        assert!(
            (got - expected).abs() < 0.01,
            "channel {c}: {got}, blend says {expected}"
        );
    }
    assert_ne!(both.get_pixel(u, v), opaque_only.get_pixel(u, v));
    // Right of the ghost in front, only the ghost behind the opaque box could change a pixel:
    // it does not.
    let (u, v) = at_tangent(0.025);
    assert_eq!(
        ghost_solid.get_pixel(u, v),
        ghost_solid.get_pixel(0, 0),
        "no ghost in front here"
    );
    assert_eq!(both.get_pixel(u, v), opaque_only.get_pixel(u, v));
}
