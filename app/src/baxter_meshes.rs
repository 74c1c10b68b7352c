//! Finding Baxter's upstream description with its meshes for drawing: the kinematics stay
//! Embody's own, the look comes from Rethink's meshes when they are on this machine.

use std::path::{Path, PathBuf};

use embody_robot::{Baxter, PackagePaths};

/// The folder Embody's shared data sits in: `$EMBODY_SHARED`, else `../shared`.
pub fn shared_dir() -> PathBuf {
    std::env::var_os("EMBODY_SHARED").map_or_else(|| PathBuf::from("../shared"), PathBuf::from)
}

/// Where an upstream `baxter.urdf` is and how its `package://` meshes resolve.
#[derive(Clone, Debug)]
pub struct UpstreamBaxter {
    /// The URDF.
    pub urdf: PathBuf,
    /// Where its packages are.
    pub packages: PackagePaths,
}

impl UpstreamBaxter {
    /// `dir` holding `baxter.urdf` beside its packages (the layout of `../shared/baxter`), or a
    /// `baxter_description` package (`urdf/baxter.urdf` inside).
    fn in_dir(dir: &Path) -> Option<Self> {
        let beside = dir.join("baxter.urdf");
        if beside.is_file() {
            return Some(Self {
                urdf: beside,
                packages: PackagePaths::with_ros_package_path([dir.to_owned()]),
            });
        }
        let inside = dir.join("urdf").join("baxter.urdf");
        inside.is_file().then(|| Self {
            urdf: inside,
            packages: PackagePaths::with_ros_package_path(dir.parent().map(Path::to_owned)),
        })
    }

    /// The first of: `explicit` (`--baxter-meshes DIR`), `ROS_PACKAGE_PATH`'s
    /// `baxter_description`, the shared folder's `baxter`.
    pub fn find(explicit: Option<&Path>) -> Option<Self> {
        if let Some(dir) = explicit {
            return Self::in_dir(dir);
        }
        let from_ros = PackagePaths::with_ros_package_path([])
            .roots()
            .iter()
            .find_map(|root| Self::in_dir(&root.join("baxter_description")));
        from_ros.or_else(|| Self::in_dir(&shared_dir().join("baxter")))
    }
}

/// The Baxter to draw and where it came from: the upstream meshes when found, else
/// `primitives` (Embody's own description) with the reason, for the panel.
pub fn drawing_baxter(explicit: Option<&Path>, primitives: &Baxter) -> (Baxter, String) {
    let fallback = |why: String| (primitives.clone(), format!("Embody's primitives ({why})"));
    let Some(upstream) = UpstreamBaxter::find(explicit) else {
        return fallback(explicit.map_or_else(
            || "no baxter_description on ROS_PACKAGE_PATH or in ../shared/baxter".to_owned(),
            |dir| format!("no baxter.urdf in {}", dir.display()),
        ));
    };
    match Baxter::from_urdf_file(&upstream.urdf, &upstream.packages) {
        Ok(baxter) => (baxter, format!("meshes of {}", upstream.urdf.display())),
        Err(e) => fallback(format!("{}: {e}", upstream.urdf.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_without_a_urdf_is_not_taken_and_the_reason_names_it() {
        let dir = tempfile::tempdir().unwrap();
        assert!(UpstreamBaxter::find(Some(dir.path())).is_none());
        let (_, source) = drawing_baxter(Some(dir.path()), &Baxter::embedded().unwrap());
        assert!(source.contains("no baxter.urdf in"), "{source}");
    }
}
