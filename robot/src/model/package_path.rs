//! Resolving `package://` and relative mesh paths the way ROS does.

use std::path::{Path, PathBuf};

/// Where to look for ROS packages named by `package://pkg/...` URIs.
///
/// Roots are searched in order: the ones given explicitly (the CLI's `--package-path`), then
/// `ROS_PACKAGE_PATH`. A root may be a folder holding packages (`root/pkg/...`) or a package
/// itself (a folder named `pkg`).
#[derive(Clone, Debug, Default)]
pub struct PackagePaths {
    roots: Vec<PathBuf>,
}

impl PackagePaths {
    /// Only the given roots, without reading the environment.
    pub fn from_roots(roots: impl IntoIterator<Item = PathBuf>) -> Self {
        Self {
            roots: roots.into_iter().collect(),
        }
    }

    /// The given roots followed by those of `ROS_PACKAGE_PATH`.
    pub fn with_ros_package_path(explicit: impl IntoIterator<Item = PathBuf>) -> Self {
        let mut roots: Vec<PathBuf> = explicit.into_iter().collect();
        if let Some(env) = std::env::var_os("ROS_PACKAGE_PATH") {
            roots.extend(std::env::split_paths(&env).filter(|p| !p.as_os_str().is_empty()));
        }
        Self { roots }
    }

    /// The roots, in search order.
    pub fn roots(&self) -> &[PathBuf] {
        &self.roots
    }

    /// The file a URDF `filename` names, if it exists.
    ///
    /// `package://pkg/rel` is looked up under the roots, `file://abs` is taken as is, and a plain
    /// relative path is taken relative to `base_dir` (the URDF file's folder), when given.
    pub fn resolve(&self, filename: &str, base_dir: Option<&Path>) -> Option<PathBuf> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (package, relative) = rest.split_once('/')?;
            return self.roots.iter().find_map(|root| {
                let inside = root.join(package).join(relative);
                if inside.is_file() {
                    return Some(inside);
                }
                let is_package = root.file_name().is_some_and(|n| n == package);
                let direct = root.join(relative);
                (is_package && direct.is_file()).then_some(direct)
            });
        }
        let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
        let path = match base_dir {
            Some(dir) if path.is_relative() => dir.join(path),
            _ => path.to_path_buf(),
        };
        path.is_file().then_some(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_packages_under_a_root_and_as_a_root() {
        let dir = std::env::temp_dir().join(format!("embody-pkg-{}", std::process::id()));
        let mesh = dir.join("my_pkg/meshes/a.stl");
        std::fs::create_dir_all(mesh.parent().unwrap()).unwrap();
        std::fs::write(&mesh, b"solid").unwrap();

        let under = PackagePaths::from_roots([dir.clone()]);
        assert_eq!(
            under.resolve("package://my_pkg/meshes/a.stl", None),
            Some(mesh.clone())
        );
        let itself = PackagePaths::from_roots([dir.join("my_pkg")]);
        assert_eq!(
            itself.resolve("package://my_pkg/meshes/a.stl", None),
            Some(mesh.clone())
        );
        assert_eq!(under.resolve("package://my_pkg/meshes/b.stl", None), None);
        assert_eq!(under.resolve("package://other/meshes/a.stl", None), None);
        assert_eq!(
            under.resolve("meshes/a.stl", Some(&dir.join("my_pkg"))),
            Some(mesh.clone())
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
