//! Which world the simulator's objects live in: the physical one (a rigid-body engine) or the
//! kinematic one it had before, kept for comparison (`--world kinematic`).

use std::fmt;
use std::str::FromStr;

/// The simulator's world: physical by default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SimWorld {
    /// Rigid bodies under gravity and contact (rapier): a grasp is two pads squeezing and
    /// friction carrying; objects tip, slide, bounce and are pushed by the arms.
    #[default]
    Physics,
    /// Grasps by radius: a closing gripper takes an object whose centre lies within the grasp
    /// tolerance and welds it to the hand; a released object drops straight down, upright;
    /// nothing else touches.
    Kinematic,
}

impl SimWorld {
    /// Both, the default first.
    pub const ALL: [Self; 2] = [Self::Physics, Self::Kinematic];

    /// Its name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Physics => "physics",
            Self::Kinematic => "kinematic",
        }
    }
}

impl fmt::Display for SimWorld {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SimWorld {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|w| w.name() == s)
            .ok_or_else(|| format!("no world `{s}`: physics or kinematic"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_go_there_and_back() {
        for world in SimWorld::ALL {
            assert_eq!(world.to_string().parse::<SimWorld>(), Ok(world));
        }
        assert!(
            "rigid"
                .parse::<SimWorld>()
                .unwrap_err()
                .contains("physics or kinematic")
        );
    }
}
