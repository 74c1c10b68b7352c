//! Triangle meshes on the CPU: loaded from STL or COLLADA files, or generated primitives.

use std::path::Path;

use crate::RenderError;

/// An indexed triangle mesh with per-vertex normals, in the mesh's own frame, metres.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    /// A name for labels and errors (the file, or the primitive).
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Three indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl TriangleMesh {
    /// An axis-aligned box centred on the origin, `size` metres along x, y, z (URDF `<box size>`).
    pub fn cuboid(size: [f32; 3]) -> Self {
        let h = size.map(|s| s / 2.0);
        let mut mesh = Self::empty("box");
        // Each face: its normal axis and sign, and two in-face axes ordered so (u × v) = normal.
        for (axis, sign) in [
            (0, 1.0),
            (0, -1.0),
            (1, 1.0),
            (1, -1.0),
            (2, 1.0),
            (2, -1.0),
        ] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = mesh.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let mut p = [0.0; 3];
                p[axis] = sign * h[axis];
                // Mirror one in-face axis on the negative face so the winding stays outward.
                p[u] = su * sign * h[u];
                p[v] = sv * h[v];
                let mut n = [0.0; 3];
                n[axis] = sign;
                mesh.positions.push(p);
                mesh.normals.push(n);
            }
            mesh.indices
                .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        mesh
    }

    /// A cylinder along z centred on the origin (URDF `<cylinder>`), `segments` around (at least 3).
    pub fn cylinder(radius_m: f32, length_m: f32, segments: u32) -> Self {
        let segments = segments.max(3);
        let mut mesh = Self::empty("cylinder");
        let half = length_m / 2.0;
        let angle = |i: u32| i as f32 / segments as f32 * std::f32::consts::TAU;
        // Side: a ring of vertex pairs with radial normals.
        for i in 0..=segments {
            let (s, c) = angle(i).sin_cos();
            for z in [-half, half] {
                mesh.positions.push([radius_m * c, radius_m * s, z]);
                mesh.normals.push([c, s, 0.0]);
            }
        }
        for i in 0..segments {
            let b = 2 * i;
            mesh.indices
                .extend_from_slice(&[b, b + 2, b + 3, b, b + 3, b + 1]);
        }
        // Caps: a centre vertex and a ring with axial normals.
        for (z, nz) in [(half, 1.0), (-half, -1.0)] {
            let centre = mesh.positions.len() as u32;
            mesh.positions.push([0.0, 0.0, z]);
            mesh.normals.push([0.0, 0.0, nz]);
            for i in 0..segments {
                let (s, c) = angle(i).sin_cos();
                mesh.positions.push([radius_m * c, radius_m * s, z]);
                mesh.normals.push([0.0, 0.0, nz]);
            }
            for i in 0..segments {
                let (a, b) = (centre + 1 + i, centre + 1 + (i + 1) % segments);
                let tri = if nz > 0.0 {
                    [centre, a, b]
                } else {
                    [centre, b, a]
                };
                mesh.indices.extend_from_slice(&tri);
            }
        }
        mesh
    }

    /// A UV sphere centred on the origin (URDF `<sphere>`), `rings` from pole to pole (at least 2).
    pub fn sphere(radius_m: f32, rings: u32) -> Self {
        let rings = rings.max(2);
        let sectors = 2 * rings;
        let mut mesh = Self::empty("sphere");
        for r in 0..=rings {
            let polar = r as f32 / rings as f32 * std::f32::consts::PI;
            for s in 0..=sectors {
                let azimuth = s as f32 / sectors as f32 * std::f32::consts::TAU;
                let n = [
                    polar.sin() * azimuth.cos(),
                    polar.sin() * azimuth.sin(),
                    polar.cos(),
                ];
                mesh.positions.push(n.map(|c| c * radius_m));
                mesh.normals.push(n);
            }
        }
        let row = sectors + 1;
        for r in 0..rings {
            for s in 0..sectors {
                let (a, b) = (r * row + s, (r + 1) * row + s);
                mesh.indices
                    .extend_from_slice(&[a, b, b + 1, a, b + 1, a + 1]);
            }
        }
        mesh
    }

    /// Loads an STL or COLLADA (`.dae`) file, all its meshes merged, scaled by `scale` (URDF
    /// `<mesh scale>`). COLLADA files are read in their own unit (mesh-loader applies `<unit>`).
    pub fn load(path: &Path, scale: [f32; 3]) -> Result<Self, RenderError> {
        let load_error = |reason: String| RenderError::MeshLoad {
            path: path.display().to_string(),
            reason,
        };
        let scene = mesh_loader::Loader::default()
            .merge_meshes(true)
            .load(path)
            .map_err(|e| load_error(e.to_string()))?;
        let mut mesh = Self::empty(&path.display().to_string());
        for part in &scene.meshes {
            let base = mesh.positions.len() as u32;
            mesh.positions.extend(
                part.vertices
                    .iter()
                    .map(|v| [v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]]),
            );
            mesh.indices
                .extend(part.faces.iter().flat_map(|f| f.map(|i| base + i)));
        }
        // Face normals averaged per vertex: files disagree on whether (and how) they carry
        // normals, and scaling would bend them anyway.
        mesh.normals = mesh.vertex_normals();
        mesh.validated()
    }

    fn empty(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            positions: Vec::new(),
            normals: Vec::new(),
            indices: Vec::new(),
        }
    }

    /// Area-weighted face normals summed at each vertex.
    fn vertex_normals(&self) -> Vec<[f32; 3]> {
        let mut normals = vec![nalgebra::Vector3::zeros(); self.positions.len()];
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| {
                self.positions
                    .get(i as usize)
                    .map_or(nalgebra::Vector3::zeros(), |p| nalgebra::Vector3::from(*p))
            });
            let face = (b - a).cross(&(c - a));
            for i in tri {
                if let Some(n) = normals.get_mut(*i as usize) {
                    *n += face;
                }
            }
        }
        normals
            .iter()
            .map(|n| {
                nalgebra::Unit::try_new(*n, 1e-12).map_or([0.0, 0.0, 1.0], |u| [u.x, u.y, u.z])
            })
            .collect()
    }

    /// Checks the mesh has triangles, every index is in range and every position is finite.
    pub fn validated(self) -> Result<Self, RenderError> {
        let invalid = |reason: String| RenderError::InvalidMesh {
            name: self.name.clone(),
            reason,
        };
        if self.indices.is_empty() || !self.indices.len().is_multiple_of(3) {
            return Err(invalid(format!(
                "{} indices is not a whole number of triangles (or none)",
                self.indices.len()
            )));
        }
        if self.normals.len() != self.positions.len() {
            return Err(invalid(format!(
                "{} normals for {} positions",
                self.normals.len(),
                self.positions.len()
            )));
        }
        if let Some(i) = self
            .indices
            .iter()
            .find(|&&i| i as usize >= self.positions.len())
        {
            return Err(invalid(format!(
                "index {i} past {} vertices",
                self.positions.len()
            )));
        }
        if self.positions.iter().flatten().any(|c| !c.is_finite()) {
            return Err(invalid("non-finite vertex position".to_owned()));
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    /// Every triangle's winding agrees with its vertices' normals (counter-clockwise outside).
    fn assert_outward(mesh: &TriangleMesh) {
        for tri in mesh.indices.chunks_exact(3) {
            let [a, b, c] =
                [tri[0], tri[1], tri[2]].map(|i| Vector3::from(mesh.positions[i as usize]));
            let face = (b - a).cross(&(c - a));
            let n = Vector3::from(mesh.normals[tri[0] as usize]);
            assert!(face.dot(&n) > 0.0, "{}: inward triangle {tri:?}", mesh.name);
        }
    }

    #[test]
    fn primitives_are_closed_outward_and_sized() {
        let cuboid = TriangleMesh::cuboid([1.0, 2.0, 3.0]);
        assert_eq!(cuboid.indices.len(), 36);
        assert_outward(&cuboid);
        let max_z = cuboid
            .positions
            .iter()
            .map(|p| p[2])
            .fold(f32::MIN, f32::max);
        assert_eq!(max_z, 1.5);
        let cylinder = TriangleMesh::cylinder(0.5, 2.0, 16);
        assert_outward(&cylinder);
        assert!(
            cylinder
                .positions
                .iter()
                .all(|p| (p[0].hypot(p[1]) - 0.5).abs() < 1e-6 || p[0].hypot(p[1]) < 1e-6)
        );
        let sphere = TriangleMesh::sphere(0.25, 8);
        assert!(
            sphere
                .positions
                .iter()
                .all(|p| (Vector3::from(*p).norm() - 0.25).abs() < 1e-6)
        );
        for mesh in [cuboid, cylinder, sphere] {
            assert!(mesh.validated().is_ok());
        }
    }

    #[test]
    fn bad_meshes_are_errors() {
        let mut mesh = TriangleMesh::cuboid([1.0; 3]);
        mesh.indices[5] = 1000;
        assert!(matches!(
            mesh.validated(),
            Err(RenderError::InvalidMesh { .. })
        ));
        let missing = TriangleMesh::load(Path::new("/nonexistent/mesh.stl"), [1.0; 3]);
        assert!(matches!(missing, Err(RenderError::MeshLoad { .. })));
    }
}
