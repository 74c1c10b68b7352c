//! Where a task's frames are for a recording or a reproduction: the positions given by name, the
//! grab-and-place aliases (an object for `p_o`, a box for `p_f`), and what the caller finds for
//! the rest (a robot's detection, say). One resolver, so the session, the panel and the command
//! line read the same frames from the same request.

use std::fmt;

use nalgebra::Point3;

use super::Task;
use super::spec::{FrameSource, FrameSpec};

/// The frame an object's position stands for when it is not given by name: grab-and-place's
/// object.
pub const OBJECT_FRAME: &str = "p_o";

/// The frame a box's position stands for when it is not given by name: grab-and-place's box.
pub const BOX_FRAME: &str = "p_f";

/// Positions given for a task's frames, base frame, metres.
#[derive(Clone, Copy, Debug, Default)]
pub struct GivenFrames<'a> {
    /// By frame name; a name given twice takes the last.
    pub named: &'a [(String, Point3<f64>)],
    /// The object: the frame [`OBJECT_FRAME`] when it is not named.
    pub object: Option<Point3<f64>>,
    /// The box: the frame [`BOX_FRAME`] when it is not named.
    pub goal: Option<Point3<f64>>,
}

/// A frame whose position cannot be told, named by the frame (a front end adds how it is given).
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FrameError {
    /// A position was given for a frame the task does not have.
    Unknown {
        /// The task's name.
        task: String,
        /// The name given.
        name: String,
        /// The task's frames, comma-separated.
        known: String,
    },
    /// Nothing gave a frame's position.
    Missing {
        /// The frame.
        name: String,
        /// Where its position comes from, which says why none was found.
        from: FrameSource,
    },
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown { task, name, known } => write!(
                f,
                "the task `{task}` has no frame `{name}` (its frames: {known})"
            ),
            Self::Missing { name, from } => match from {
                FrameSource::Detected => write!(
                    f,
                    "no object was detected for the frame `{name}`: give its position"
                ),
                FrameSource::Typed => write!(
                    f,
                    "the position of the frame `{name}` is not known: give it"
                ),
                FrameSource::Column => write!(
                    f,
                    "the frame `{name}` comes from the files only: give its position"
                ),
            },
        }
    }
}

impl std::error::Error for FrameError {}

impl Task {
    /// Each frame's position, in the task's order: the one `given` by its name, else the object
    /// for [`OBJECT_FRAME`] and the box for [`BOX_FRAME`], else what `find` finds for it (`find`
    /// is asked in the task's order, for those frames only). A frame nothing gives is a
    /// [`FrameError::Missing`]; a name given that the task lacks, a [`FrameError::Unknown`].
    pub fn frame_positions<E: From<FrameError>>(
        &self,
        given: &GivenFrames<'_>,
        mut find: impl FnMut(&FrameSpec) -> Result<Option<Point3<f64>>, E>,
    ) -> Result<Vec<Point3<f64>>, E> {
        if let Some((unknown, _)) = given
            .named
            .iter()
            .find(|(n, _)| self.frame_index(n).is_none())
        {
            let known: Vec<&str> = self.frames().iter().map(|f| f.name.as_str()).collect();
            return Err(FrameError::Unknown {
                task: self.name().to_owned(),
                name: unknown.clone(),
                known: known.join(", "),
            }
            .into());
        }
        self.frames()
            .iter()
            .map(|frame| {
                let named = given.named.iter().rev().find(|(n, _)| *n == frame.name);
                let alias = match frame.name.as_str() {
                    OBJECT_FRAME => given.object,
                    BOX_FRAME => given.goal,
                    _ => None,
                };
                match named.map(|(_, p)| *p).or(alias) {
                    Some(p) => Ok(p),
                    None => find(frame)?.ok_or_else(|| {
                        FrameError::Missing {
                            name: frame.name.clone(),
                            from: frame.source,
                        }
                        .into()
                    }),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FOUND: Point3<f64> = Point3::new(9.0, 9.0, 9.0);

    fn p(x: f64) -> Point3<f64> {
        Point3::new(x, 0.0, 0.0)
    }

    #[test]
    fn a_name_comes_before_its_alias_and_the_last_name_wins() {
        let task = Task::grab_and_place();
        let named = [("p_f".to_owned(), p(1.0)), ("p_f".to_owned(), p(2.0))];
        let given = GivenFrames {
            named: &named,
            object: Some(p(3.0)),
            goal: Some(p(4.0)),
        };
        let found = task.frame_positions(&given, |_| Ok::<_, FrameError>(Some(FOUND)));
        assert_eq!(found, Ok(vec![p(3.0), p(2.0)]));
    }

    #[test]
    fn what_is_not_given_is_found_in_the_task_order() {
        let task = Task::grab_and_place();
        let mut asked = Vec::new();
        let found = task.frame_positions(&GivenFrames::default(), |frame| {
            asked.push(frame.name.clone());
            Ok::<_, FrameError>(Some(FOUND))
        });
        assert_eq!(found, Ok(vec![FOUND, FOUND]));
        assert_eq!(asked, ["p_o", "p_f"]);
    }

    #[test]
    fn errors_name_the_frame_not_a_flag() {
        let task = Task::grab_and_place();
        let named = [("p_x".to_owned(), p(1.0))];
        let unknown = GivenFrames {
            named: &named,
            ..GivenFrames::default()
        };
        let e = task
            .frame_positions(&unknown, |_| Ok::<_, FrameError>(None))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "the task `grab-and-place` has no frame `p_x` (its frames: p_o, p_f)"
        );
        let object_only = GivenFrames {
            object: Some(p(1.0)),
            ..GivenFrames::default()
        };
        let e = task
            .frame_positions(&object_only, |_| Ok::<_, FrameError>(None))
            .unwrap_err();
        assert_eq!(
            e,
            FrameError::Missing {
                name: "p_f".to_owned(),
                from: FrameSource::Typed
            }
        );
        assert_eq!(
            e.to_string(),
            "the position of the frame `p_f` is not known: give it"
        );
        assert!(!e.to_string().contains("--"));
    }

    #[test]
    fn a_finder_error_is_returned_as_it_is() {
        let task = Task::grab_and_place();
        let found = task.frame_positions(&GivenFrames::default(), |_| {
            Err::<Option<Point3<f64>>, Box<dyn std::error::Error>>("no detector".into())
        });
        assert_eq!(found.unwrap_err().to_string(), "no detector");
    }
}
