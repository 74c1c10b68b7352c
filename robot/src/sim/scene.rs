//! The simulator's world: a table in front of Baxter, box-shaped objects on it and an open
//! container (the box things go into).

use nalgebra::{Point3, Vector3};

use crate::{Pose, Side};

/// How far an object's bottom may lie from the top it rests on, metres: the kinematic world
/// sets it there exactly; under physics it settles into the contact (a fraction of a
/// millimetre), and one tilted off its support or leaning on it lies centimetres away.
const RESTING_CONTACT_M: f64 = 0.002;

/// A table: a slab whose top surface is centred at `top_center_in_base`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    /// Centre of the top surface, base frame.
    pub top_center_in_base: Point3<f64>,
    /// Length (x), width (y) and thickness (z), metres.
    pub size: Vector3<f64>,
}

impl Table {
    /// The slab's centre as a pose (axis-aligned), for drawing it as a box of [`Self::size`].
    pub fn pose_in_base(&self) -> Pose {
        Pose::translation(
            self.top_center_in_base.x,
            self.top_center_in_base.y,
            self.top_center_in_base.z - self.size.z / 2.0,
        )
    }

    /// Height of the top surface.
    pub fn top_z(&self) -> f64 {
        self.top_center_in_base.z
    }

    fn is_under(&self, x: f64, y: f64) -> bool {
        (x - self.top_center_in_base.x).abs() <= self.size.x / 2.0
            && (y - self.top_center_in_base.y).abs() <= self.size.y / 2.0
    }
}

/// An open box standing on the table: a floor and four walls of thickness `wall_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Container {
    /// Centre of its underside, base frame.
    pub bottom_center_in_base: Point3<f64>,
    /// Outer length (x), width (y) and height (z), metres.
    pub outer_size: Vector3<f64>,
    /// Thickness of floor and walls, metres.
    pub wall_m: f64,
}

impl Container {
    /// The five boxes it is made of (floor, then walls -x, +x, -y, +y): centre pose and size.
    pub fn parts(&self) -> [(Pose, Vector3<f64>); 5] {
        let c = self.bottom_center_in_base;
        let s = self.outer_size;
        let w = self.wall_m;
        let at = |dx: f64, dy: f64, z: f64| Pose::translation(c.x + dx, c.y + dy, c.z + z);
        [
            (at(0.0, 0.0, w / 2.0), Vector3::new(s.x, s.y, w)),
            (
                at(-(s.x - w) / 2.0, 0.0, s.z / 2.0),
                Vector3::new(w, s.y, s.z),
            ),
            (
                at((s.x - w) / 2.0, 0.0, s.z / 2.0),
                Vector3::new(w, s.y, s.z),
            ),
            (
                at(0.0, -(s.y - w) / 2.0, s.z / 2.0),
                Vector3::new(s.x, w, s.z),
            ),
            (
                at(0.0, (s.y - w) / 2.0, s.z / 2.0),
                Vector3::new(s.x, w, s.z),
            ),
        ]
    }

    /// Height of the inside floor.
    pub fn floor_top_z(&self) -> f64 {
        self.bottom_center_in_base.z + self.wall_m
    }

    /// Whether a point at (`x`, `y`) lies over the inside of the container.
    pub fn is_inside_xy(&self, x: f64, y: f64) -> bool {
        let c = self.bottom_center_in_base;
        (x - c.x).abs() <= self.outer_size.x / 2.0 - self.wall_m
            && (y - c.y).abs() <= self.outer_size.y / 2.0 - self.wall_m
    }
}

/// What an object rests on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectSupport {
    /// Lying on the table.
    Table,
    /// Lying inside the container.
    Container,
    /// Fell off the table onto the floor.
    Floor,
    /// Lying on top of another object (stacked).
    OnObject,
    /// Held by a gripper.
    Held(Side),
    /// In the air, falling.
    Falling,
}

/// An object's colour, one of a small palette of hues far from each other, from the table's and
/// from the robot's (the renderer picks the shades).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectColor {
    /// Green.
    Green,
    /// Yellow.
    Yellow,
    /// Purple.
    Purple,
    /// Cyan.
    Cyan,
    /// Orange.
    Orange,
}

/// One box-shaped object.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneObject {
    /// Its name, e.g. `"cube"`.
    pub name: String,
    /// Edge lengths, metres.
    pub size: Vector3<f64>,
    /// Its centre's pose, base frame.
    pub pose_in_base: Pose,
    /// What it rests on.
    pub support: ObjectSupport,
    /// Its colour.
    pub color: ObjectColor,
}

impl SceneObject {
    /// Its centre, base frame.
    pub fn centre(&self) -> Point3<f64> {
        self.pose_in_base.translation.vector.into()
    }

    /// Height of its top face (it stands upright: turned about z only).
    pub fn top_z(&self) -> f64 {
        self.pose_in_base.translation.z + self.size.z / 2.0
    }

    /// Whether (`x`, `y`) lies within its footprint.
    pub fn footprint_holds(&self, x: f64, y: f64) -> bool {
        let p = self.pose_in_base.translation.vector;
        let local = self.pose_in_base.rotation.inverse() * Vector3::new(x - p.x, y - p.y, 0.0);
        local.x.abs() <= self.size.x / 2.0 && local.y.abs() <= self.size.y / 2.0
    }
}

/// The world as the simulator reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneState {
    /// The table.
    pub table: Table,
    /// The container.
    pub container: Container,
    /// The objects.
    pub objects: Vec<SceneObject>,
    /// Height of the floor, base frame.
    pub floor_z: f64,
}

impl SceneState {
    /// The object called `name`.
    pub fn object(&self, name: &str) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// Whether the object called `name` lies in the container (the grab-and-place task's goal):
    /// on its floor, or on an object that lies in it (a second object let go where the first
    /// one already lies).
    pub fn is_in_container(&self, name: &str) -> bool {
        self.object(name).is_some_and(|o| match o.support {
            ObjectSupport::Container => true,
            ObjectSupport::OnObject => self.objects.iter().any(|lower| {
                lower.name != name
                    && self.is_on(name, &lower.name)
                    && self.is_in_container(&lower.name)
            }),
            _ => false,
        })
    }

    /// Whether the object `upper` rests on the object `lower` (the stack task's goal): stacked,
    /// its centre over `lower`'s footprint, its bottom on `lower`'s top (within
    /// [`RESTING_CONTACT_M`]).
    pub fn is_on(&self, upper: &str, lower: &str) -> bool {
        let (Some(u), Some(l)) = (self.object(upper), self.object(lower)) else {
            return false;
        };
        let c = u.pose_in_base.translation.vector;
        u.support == ObjectSupport::OnObject
            && l.footprint_holds(c.x, c.y)
            && (c.z - u.size.z / 2.0 - l.top_z()).abs() < RESTING_CONTACT_M
    }

    /// Where object `falling`, its bottom at `bottom_z` above (`x`, `y`), comes to rest: on the
    /// highest top, below its bottom, of the objects at rest whose footprint holds (`x`, `y`), or
    /// else on the surface below ([`Self::surface_below`]).
    pub(crate) fn support_below(
        &self,
        x: f64,
        y: f64,
        bottom_z: f64,
        falling: usize,
    ) -> (f64, ObjectSupport) {
        let surface = self.surface_below(x, y);
        self.objects
            .iter()
            .enumerate()
            .filter(|(i, o)| {
                *i != falling
                    && !matches!(o.support, ObjectSupport::Held(_) | ObjectSupport::Falling)
                    && o.footprint_holds(x, y)
            })
            .map(|(_, o)| o.top_z())
            .filter(|&top| top <= bottom_z && top > surface.0)
            .fold(surface, |best, top| {
                if top > best.0 {
                    (top, ObjectSupport::OnObject)
                } else {
                    best
                }
            })
    }

    /// Where an object released above (`x`, `y`) comes to rest: the height of the surface and
    /// what it is.
    pub(crate) fn surface_below(&self, x: f64, y: f64) -> (f64, ObjectSupport) {
        if self.container.is_inside_xy(x, y) {
            (self.container.floor_top_z(), ObjectSupport::Container)
        } else if self.table.is_under(x, y) {
            (self.table.top_z(), ObjectSupport::Table)
        } else {
            (self.floor_z, ObjectSupport::Floor)
        }
    }
}

/// What an object is made of, for the physical world ([`crate::SimWorld::Physics`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Its mass, kilograms; `None`: a wooden block's, [`Self::WOOD_DENSITY_KG_M3`] times its
    /// volume.
    pub mass_kg: Option<f64>,
    /// Coulomb friction coefficient. Default 0.4 (wood on wood, dry: 0.25 to 0.5 in the
    /// engineering tables).
    pub friction: f64,
    /// Restitution, 0 (no bounce) to 1. Default 0.3 (a wooden block on a wooden table).
    pub restitution: f64,
}

impl Material {
    /// The density of a light hardwood (beech is about 700, pine 500), kg/m³.
    pub const WOOD_DENSITY_KG_M3: f64 = 600.0;

    /// A wooden block's material; the table and the box are of it too.
    pub const WOOD: Self = Self {
        mass_kg: None,
        friction: 0.4,
        restitution: 0.3,
    };

    /// The mass of a box of `size` (metres) of this material, kilograms.
    pub fn mass_of(&self, size: &Vector3<f64>) -> f64 {
        self.mass_kg
            .unwrap_or(Self::WOOD_DENSITY_KG_M3 * size.x * size.y * size.z)
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::WOOD
    }
}

/// An object as the simulator starts with it: standing on whatever is under it.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectConfig {
    /// Its name, unique in the scene.
    pub name: String,
    /// Edge lengths, metres.
    pub size: Vector3<f64>,
    /// Where its centre stands, base frame (x, y), metres.
    pub position_xy: [f64; 2],
    /// Its colour.
    pub color: ObjectColor,
    /// What it is made of. Default [`Material::WOOD`].
    pub material: Material,
}

/// What the simulator starts with.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneConfig {
    /// The table.
    pub table: Table,
    /// The container, standing on the table.
    pub container: Container,
    /// The objects, in order (the simulated detector numbers them from 1 in this order).
    pub objects: Vec<ObjectConfig>,
    /// Height of the floor, base frame (Baxter's base stands about 0.9 m up on its pedestal).
    pub floor_z: f64,
}

impl Default for SceneConfig {
    /// The thesis's task for the right arm: a table top at z = -0.2 m in front of Baxter, a
    /// green 4 × 4 × 5 cm cube in front and to the right, and a 20 × 20 × 10 cm container
    /// further right, both in easy reach of the right arm and wholly in the Xtion's view at head
    /// pan 0 (the container's right edge 17 px inside the image's).
    fn default() -> Self {
        Self {
            table: Table {
                top_center_in_base: Point3::new(0.75, 0.0, -0.2),
                size: Vector3::new(0.7, 1.4, 0.04),
            },
            container: Container {
                bottom_center_in_base: Point3::new(0.55, -0.4, -0.2),
                outer_size: Vector3::new(0.2, 0.2, 0.1),
                wall_m: 0.01,
            },
            objects: vec![ObjectConfig {
                name: "cube".to_owned(),
                size: Vector3::new(0.04, 0.04, 0.05),
                position_xy: [0.65, -0.2],
                color: ObjectColor::Green,
                material: Material::WOOD,
            }],
            floor_z: -0.9,
        }
    }
}

impl SceneConfig {
    /// The scene at rest: every object standing on the surface under it.
    pub fn initial_state(&self) -> SceneState {
        let mut state = SceneState {
            table: self.table,
            container: self.container,
            objects: Vec::with_capacity(self.objects.len()),
            floor_z: self.floor_z,
        };
        for object in &self.objects {
            let [x, y] = object.position_xy;
            let (z, support) = state.surface_below(x, y);
            state.objects.push(SceneObject {
                name: object.name.clone(),
                size: object.size,
                pose_in_base: Pose::translation(x, y, z + object.size.z / 2.0),
                support,
                color: object.color,
            });
        }
        state
    }
}
