//! Line segments for overlays, and the common shapes built from them.

use nalgebra::{Isometry3, Point3};

/// A line segment in the world, with a linear RGBA colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSegment {
    /// Start, world frame.
    pub start: Point3<f32>,
    /// End, world frame.
    pub end: Point3<f32>,
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// A frame's x, y, z axes as red, green and blue segments `length_m` long (an IK target).
pub fn axes(world_from_frame: &Isometry3<f32>, length_m: f32) -> [LineSegment; 3] {
    let origin = world_from_frame * Point3::origin();
    let colors = [
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
    ];
    std::array::from_fn(|i| {
        let mut tip = Point3::origin();
        tip[i] = length_m;
        LineSegment {
            start: origin,
            end: world_from_frame * tip,
            color: colors[i],
        }
    })
}

/// The twelve edges of a box of `size` metres centred on `world_from_box` (a workspace box).
pub fn box_wireframe(
    world_from_box: &Isometry3<f32>,
    size: [f32; 3],
    color: [f32; 4],
) -> [LineSegment; 12] {
    let corner = |i: usize| {
        let sign = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
        world_from_box * Point3::new(sign(1) * size[0], sign(2) * size[1], sign(4) * size[2])
    };
    // Corners are numbered by bits (x = 1, y = 2, z = 4); an edge joins corners one bit apart.
    let mut edges = [(0, 0); 12];
    let mut n = 0;
    for i in 0..8 {
        for bit in [1, 2, 4] {
            if i & bit == 0 {
                edges[n] = (i, i | bit);
                n += 1;
            }
        }
    }
    edges.map(|(a, b)| LineSegment {
        start: corner(a),
        end: corner(b),
        color,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_has_twelve_edges_of_the_right_lengths() {
        let edges = box_wireframe(&Isometry3::identity(), [1.0, 2.0, 3.0], [1.0; 4]);
        let mut lengths: Vec<f32> = edges.iter().map(|e| (e.end - e.start).norm()).collect();
        lengths.sort_by(f32::total_cmp);
        assert_eq!(
            lengths,
            [1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 3.0, 3.0]
        );
    }

    #[test]
    fn axes_point_along_the_frame() {
        let pose = Isometry3::new(
            nalgebra::Vector3::new(1.0, 2.0, 3.0),
            nalgebra::Vector3::z() * std::f32::consts::FRAC_PI_2,
        );
        let [x, _, z] = axes(&pose, 0.5);
        assert!((x.end - Point3::new(1.0, 2.5, 3.0)).norm() < 1e-6);
        assert!((z.end - Point3::new(1.0, 2.0, 3.5)).norm() < 1e-6);
    }
}
