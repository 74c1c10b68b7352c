//! Scene files: the simulator's world in TOML (`embody sim --scene FILE`), e.g.
//!
//! ```toml
//! [table]
//! top_center = [0.75, 0.0, -0.2]   # base frame, metres
//! size = [0.7, 1.4, 0.04]          # length (x), width (y), thickness (z)
//!
//! [container]
//! position = [0.55, -0.4]          # (x, y) where it stands on the table
//! outer_size = [0.2, 0.2, 0.1]
//! wall = 0.01
//!
//! [[objects]]
//! name = "cube"
//! size = [0.04, 0.04, 0.05]
//! position = [0.65, -0.2]          # (x, y) where it stands
//! color = "green"                  # green, yellow, purple, cyan or orange
//! mass = 0.05                      # kg (default: wood, 600 kg/m³ times the volume)
//! friction = 0.4                   # Coulomb coefficient (default 0.4, wood on wood)
//! restitution = 0.3                # 0 to 1 (default 0.3)
//! ```
//!
//! `floor_z` (metres, default -0.9) may be given at the top. Unknown keys are errors, and so are
//! values out of range, each naming its line.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use serde::Deserialize;

use super::scene::{Container, Material, ObjectColor, ObjectConfig, SceneConfig, Table};

/// Why a scene file was refused.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneFileError {
    /// It could not be read.
    #[error("reading {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// It is not a scene (the message names the line and column).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's account, with the line.
        message: String,
    },
    /// It parses but describes an impossible scene.
    #[error("{path}: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// Edge lengths, metres: finite and positive (checked as the file is read, so an error names
/// the line).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "[f64; 3]")]
struct Size(Vector3<f64>);

impl TryFrom<[f64; 3]> for Size {
    type Error = String;

    fn try_from(v: [f64; 3]) -> Result<Self, String> {
        if v.iter().all(|s| s.is_finite() && *s > 0.0) {
            Ok(Self(Vector3::from(v)))
        } else {
            Err(format!("sizes must be positive metres, got {v:?}"))
        }
    }
}

/// A point in space, metres: finite.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "[f64; 3]")]
struct Point([f64; 3]);

/// A place on a surface (x, y), metres: finite.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "[f64; 2]")]
struct Place([f64; 2]);

fn finite<const N: usize>(v: [f64; N]) -> Result<[f64; N], String> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(v)
    } else {
        Err(format!("positions must be finite metres, got {v:?}"))
    }
}

/// A mass, kilograms: finite and positive.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "f64")]
struct Mass(f64);

impl TryFrom<f64> for Mass {
    type Error = String;

    fn try_from(v: f64) -> Result<Self, String> {
        if v.is_finite() && v > 0.0 {
            Ok(Self(v))
        } else {
            Err(format!("a mass must be positive kilograms, got {v}"))
        }
    }
}

/// A friction coefficient: finite, not negative.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "f64")]
struct Friction(f64);

impl TryFrom<f64> for Friction {
    type Error = String;

    fn try_from(v: f64) -> Result<Self, String> {
        if v.is_finite() && v >= 0.0 {
            Ok(Self(v))
        } else {
            Err(format!("a friction coefficient must be 0 or more, got {v}"))
        }
    }
}

/// A restitution coefficient, 0 to 1.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(try_from = "f64")]
struct Restitution(f64);

impl TryFrom<f64> for Restitution {
    type Error = String;

    fn try_from(v: f64) -> Result<Self, String> {
        if (0.0..=1.0).contains(&v) {
            Ok(Self(v))
        } else {
            Err(format!("a restitution must lie in 0..1, got {v}"))
        }
    }
}

impl TryFrom<[f64; 3]> for Point {
    type Error = String;

    fn try_from(v: [f64; 3]) -> Result<Self, String> {
        finite(v).map(Self)
    }
}

impl TryFrom<[f64; 2]> for Place {
    type Error = String;

    fn try_from(v: [f64; 2]) -> Result<Self, String> {
        finite(v).map(Self)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    floor_z: Option<f64>,
    table: TableFile,
    container: ContainerFile,
    objects: Vec<ObjectFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TableFile {
    top_center: Point,
    size: Size,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ContainerFile {
    position: Place,
    outer_size: Size,
    wall: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    name: String,
    size: Size,
    position: Place,
    color: ObjectColor,
    mass: Option<Mass>,
    friction: Option<Friction>,
    restitution: Option<Restitution>,
}

impl SceneConfig {
    /// The scene a TOML file describes (the format is in this module's documentation).
    pub fn from_toml_file(path: &Path) -> Result<Self, SceneFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneFileError::Read {
            path: path.to_owned(),
            source,
        })?;
        Self::from_toml_str(&text).map_err(|e| match e {
            ParseError::Syntax(message) => SceneFileError::Parse {
                path: path.to_owned(),
                message,
            },
            ParseError::Invalid(reason) => SceneFileError::Invalid {
                path: path.to_owned(),
                reason,
            },
        })
    }

    fn from_toml_str(text: &str) -> Result<Self, ParseError> {
        let file: SceneFile =
            toml::from_str(text).map_err(|e| ParseError::Syntax(e.to_string()))?;
        let [x, y, z] = file.table.top_center.0;
        let table = Table {
            top_center_in_base: Point3::new(x, y, z),
            size: file.table.size.0,
        };
        let [cx, cy] = file.container.position.0;
        let container = Container {
            bottom_center_in_base: Point3::new(cx, cy, table.top_z()),
            outer_size: file.container.outer_size.0,
            wall_m: file.container.wall,
        };
        let floor_z = file.floor_z.unwrap_or(SceneConfig::default().floor_z);
        let scene = Self {
            table,
            container,
            objects: file
                .objects
                .into_iter()
                .map(|o| ObjectConfig {
                    name: o.name,
                    size: o.size.0,
                    position_xy: o.position.0,
                    color: o.color,
                    material: Material {
                        mass_kg: o.mass.map(|m| m.0),
                        friction: o.friction.map_or(Material::WOOD.friction, |f| f.0),
                        restitution: o.restitution.map_or(Material::WOOD.restitution, |r| r.0),
                    },
                })
                .collect(),
            floor_z,
        };
        scene.check().map_err(ParseError::Invalid)?;
        Ok(scene)
    }

    /// What makes a scene impossible: a container off the table or walls too thick, objects not
    /// over the table, names used twice, a floor above the table.
    fn check(&self) -> Result<(), String> {
        let (table, container) = (&self.table, &self.container);
        let c = container.bottom_center_in_base;
        let half = container.outer_size / 2.0;
        let on_table = |x: f64, y: f64| {
            (x - table.top_center_in_base.x).abs() <= table.size.x / 2.0
                && (y - table.top_center_in_base.y).abs() <= table.size.y / 2.0
        };
        if !(on_table(c.x - half.x, c.y - half.y) && on_table(c.x + half.x, c.y + half.y)) {
            return Err(format!(
                "the container at ({}, {}) does not stand wholly on the table",
                c.x, c.y
            ));
        }
        let wall = container.wall_m;
        if !(wall.is_finite() && wall > 0.0 && wall < half.x.min(half.y) && wall < half.z * 2.0) {
            return Err(format!(
                "the container's wall of {wall} m does not fit its size"
            ));
        }
        if !(self.floor_z.is_finite() && self.floor_z < table.top_z() - table.size.z) {
            return Err(format!(
                "the floor at z = {} is not below the table",
                self.floor_z
            ));
        }
        let mut names = BTreeSet::new();
        for object in &self.objects {
            let [x, y] = object.position_xy;
            if object.name.is_empty() {
                return Err("an object has an empty name".to_owned());
            }
            if !names.insert(object.name.as_str()) {
                return Err(format!("two objects are called `{}`", object.name));
            }
            if !on_table(x, y) {
                return Err(format!(
                    "object `{}` at ({x}, {y}) is not over the table",
                    object.name
                ));
            }
        }
        Ok(())
    }
}

enum ParseError {
    Syntax(String),
    Invalid(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    const CLEAR_TABLE: &str = include_str!("../../../assets/scenes/clear-table.toml");

    #[test]
    fn the_sample_scene_loads() {
        let scene = SceneConfig::from_toml_str(CLEAR_TABLE).map_err(|e| match e {
            ParseError::Syntax(m) | ParseError::Invalid(m) => m,
        });
        let scene = scene.unwrap();
        assert_eq!(scene.objects.len(), 3);
        assert_eq!(scene.table, SceneConfig::default().table);
        assert_eq!(scene.objects[0].material, Material::WOOD);
        let sponge = scene.objects[1].material;
        assert_eq!(
            (sponge.mass_kg, sponge.friction, sponge.restitution),
            (Some(0.02), 0.8, 0.05)
        );
        let state = scene.initial_state();
        assert!(
            state
                .objects
                .iter()
                .all(|o| o.support == super::super::ObjectSupport::Table)
        );
    }

    fn error_of(text: &str) -> String {
        match SceneConfig::from_toml_str(text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(ParseError::Syntax(m) | ParseError::Invalid(m)) => m,
        }
    }

    #[test]
    fn bad_scenes_are_clear_errors() {
        let unknown = CLEAR_TABLE.replace("wall = 0.01", "wall = 0.01\nwalls = 2");
        let e = error_of(&unknown);
        assert!(
            e.contains("unknown field `walls`") && e.contains("line"),
            "{e}"
        );
        let negative =
            CLEAR_TABLE.replacen("size = [0.04, 0.04, 0.05]", "size = [0.04, -0.04, 0.05]", 1);
        let e = error_of(&negative);
        assert!(e.contains("positive") && e.contains("line"), "{e}");
        let colour = CLEAR_TABLE.replacen("\"green\"", "\"mauve\"", 1);
        let e = error_of(&colour);
        assert!(e.contains("mauve") && e.contains("line"), "{e}");
        let off = CLEAR_TABLE.replacen("position = [0.65, -0.2]", "position = [1.65, -0.2]", 1);
        assert!(
            error_of(&off).contains("not over the table"),
            "{}",
            error_of(&off)
        );
        let light = CLEAR_TABLE.replacen("color = \"green\"", "color = \"green\"\nmass = 0", 1);
        let e = error_of(&light);
        assert!(e.contains("mass") && e.contains("line"), "{e}");
        let bouncy = CLEAR_TABLE.replacen(
            "color = \"green\"",
            "color = \"green\"\nrestitution = 1.5",
            1,
        );
        let e = error_of(&bouncy);
        assert!(e.contains("restitution") && e.contains("line"), "{e}");
        let slippery =
            CLEAR_TABLE.replacen("color = \"green\"", "color = \"green\"\nfriction = -1", 1);
        let e = error_of(&slippery);
        assert!(e.contains("friction") && e.contains("line"), "{e}");
        let twice = CLEAR_TABLE.replace("\"sponge\"", "\"cube\"");
        assert!(
            error_of(&twice).contains("two objects"),
            "{}",
            error_of(&twice)
        );
    }

    #[test]
    fn a_missing_file_names_itself() {
        let e = SceneConfig::from_toml_file(Path::new("/no/such/scene.toml")).unwrap_err();
        assert!(e.to_string().contains("/no/such/scene.toml"), "{e}");
    }
}
