//! Task files: a [`Task`] in TOML (`assets/tasks/*.toml`), read with the place of every part kept,
//! so that a broken rule names its line.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::Task;
use super::spec::{
    ArmName, ArmSpec, ArmVariable, EventSpec, FrameSource, FrameSpec, Place, TaskError, TaskSpec,
};
use crate::align::AlignmentMethod;

/// A task file that could not be read or breaks a rule, with the line where it applies.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TaskFileError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file is not TOML of a task (a missing or unknown key, a wrong type).
    #[error("{}:{line}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Line in the file, from 1.
        line: usize,
        /// What the parser said.
        message: String,
    },
    /// The task breaks a rule of tasks.
    #[error("{}:{line}: {source}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Line of the part that breaks it, from 1.
        line: usize,
        /// The rule.
        source: TaskError,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    name: String,
    #[serde(default)]
    frames: Vec<Spanned<FrameFile>>,
    arms: Vec<Spanned<ArmFile>>,
    alignment: Option<AlignmentMethod>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameFile {
    name: String,
    label: Option<String>,
    source: FrameSource,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmFile {
    name: ArmName,
    variables: Vec<Spanned<ArmVariable>>,
    relations: Vec<Spanned<String>>,
    #[serde(default)]
    events: Vec<Spanned<EventSpec>>,
}

/// Byte ranges of the parts of a task file, by [`Place`].
struct Spans {
    whole: Range<usize>,
    frames: Vec<Range<usize>>,
    arms: Vec<ArmSpans>,
}

struct ArmSpans {
    arm: Range<usize>,
    variables: Vec<Range<usize>>,
    relations: Vec<Range<usize>>,
    events: Vec<Range<usize>>,
}

impl Spans {
    fn of(&self, place: Place) -> Range<usize> {
        let arm = |i: usize| self.arms.get(i);
        let found = match place {
            Place::Task => None,
            Place::Frame(i) => self.frames.get(i).cloned(),
            Place::Arm(i) => arm(i).map(|a| a.arm.clone()),
            Place::Variable(i, j) => arm(i).and_then(|a| a.variables.get(j).cloned()),
            Place::Relation(i, j) => arm(i).and_then(|a| a.relations.get(j).cloned()),
            Place::Event(i, j) => arm(i).and_then(|a| a.events.get(j).cloned()),
        };
        found.unwrap_or_else(|| self.whole.clone())
    }
}

fn split<T>(items: Vec<Spanned<T>>) -> (Vec<T>, Vec<Range<usize>>) {
    items
        .into_iter()
        .map(|s| {
            let span = s.span();
            (s.into_inner(), span)
        })
        .unzip()
}

/// The line (from 1) of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    1 + text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

impl Task {
    /// Reads and checks a task file.
    pub fn read(path: &Path) -> Result<Self, TaskFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| TaskFileError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_toml(&text).map_err(|(line, e)| match e {
            Unplaced::Malformed(message) => TaskFileError::Malformed {
                path: path.to_owned(),
                line,
                message,
            },
            Unplaced::Invalid(source) => TaskFileError::Invalid {
                path: path.to_owned(),
                line,
                source,
            },
        })
    }

    /// Parses and checks a task's TOML text; on failure, the line and what is wrong.
    fn from_toml(text: &str) -> Result<Self, (usize, Unplaced)> {
        let file: TaskFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(1, |span| line_of(text, span.start));
            (line, Unplaced::Malformed(e.message().to_owned()))
        })?;
        let (frames, frame_spans) = split(file.frames);
        let mut arms = Vec::with_capacity(file.arms.len());
        let mut arm_spans = Vec::with_capacity(file.arms.len());
        for arm in file.arms {
            let span = arm.span();
            let arm = arm.into_inner();
            let (variables, variable_spans) = split(arm.variables);
            let (relations, relation_spans) = split(arm.relations);
            let (events, event_spans) = split(arm.events);
            arms.push(ArmSpec {
                name: arm.name,
                variables,
                relations,
                events,
            });
            arm_spans.push(ArmSpans {
                arm: span,
                variables: variable_spans,
                relations: relation_spans,
                events: event_spans,
            });
        }
        let spans = Spans {
            whole: 0..0,
            frames: frame_spans,
            arms: arm_spans,
        };
        let spec = TaskSpec {
            name: file.name,
            frames: frames
                .into_iter()
                .map(|f| FrameSpec {
                    label: f.label.unwrap_or_else(|| f.name.clone()),
                    name: f.name,
                    source: f.source,
                })
                .collect(),
            arms,
            alignment: file.alignment,
        };
        Task::new(spec).map_err(|e| {
            let line = line_of(text, spans.of(e.place).start);
            (line, Unplaced::Invalid(e))
        })
    }
}

/// A task file error before the path is attached.
enum Unplaced {
    Malformed(String),
    Invalid(TaskError),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::TaskRule;

    fn assets() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks")
    }

    const GOOD: &str = r#"
name = "two objects"

[[frames]]
name = "a"
source = "detected"

[[frames]]
name = "b"
source = "typed"

[[arms]]
name = "right"
variables = ["position", "gripper"]
relations = ["base", "a", "b"]
events = [{ grip = "close", at = "a" }, { grip = "open", at = "b" }]
"#;

    /// The line and message of reading `text`.
    fn error_of(text: &str) -> (usize, String) {
        match Task::from_toml(text) {
            Ok(_) => panic!("accepted"),
            Err((line, Unplaced::Malformed(m))) => (line, m),
            Err((line, Unplaced::Invalid(e))) => (line, e.to_string()),
        }
    }

    #[test]
    fn the_default_asset_is_the_default_task() {
        let read = Task::read(&assets().join("grab-and-place.toml")).unwrap();
        assert_eq!(read, Task::grab_and_place());
    }

    #[test]
    fn every_task_asset_loads() {
        for entry in std::fs::read_dir(assets()).unwrap() {
            let path = entry.unwrap().path();
            if let Err(e) = Task::read(&path) {
                panic!("{e}");
            }
        }
    }

    #[test]
    fn a_task_may_say_how_its_demonstrations_align() {
        let good = Task::from_toml(GOOD).map_err(|_| ()).unwrap();
        assert_eq!(good.alignment(), AlignmentMethod::Dtw { band: None });
        let said = GOOD.replace(
            "name = \"two objects\"\n",
            "name = \"two objects\"\nalignment = { method = \"dtw_to_next_event\", band = 0.1 }\n",
        );
        let task = Task::from_toml(&said).map_err(|_| ()).unwrap();
        assert_eq!(
            task.alignment(),
            AlignmentMethod::DtwToNextEvent { band: Some(0.1) }
        );
        let stack = Task::read(&assets().join("stack.toml")).unwrap();
        assert_eq!(
            stack.alignment(),
            AlignmentMethod::DtwToNextEvent { band: None }
        );
        let unknown = said.replace("dtw_to_next_event", "warp");
        let (line, message) = error_of(&unknown);
        assert_eq!(line, 3, "{message}");
        assert!(message.contains("unknown variant `warp`"), "{message}");
    }

    #[test]
    fn a_label_defaults_to_the_name() {
        let task = Task::from_toml(GOOD).map_err(|_| ()).unwrap();
        assert_eq!(task.frames()[0].label, "a");
        assert_eq!(
            task.columns(),
            [
                "right_x",
                "right_y",
                "right_z",
                "right_grip",
                "a_x",
                "a_y",
                "a_z",
                "b_x",
                "b_y",
                "b_z"
            ]
        );
    }

    #[test]
    fn broken_rules_name_their_line() {
        let unknown = GOOD.replace("at = \"b\"", "at = \"c\"");
        assert_eq!(
            error_of(&unknown),
            (
                16,
                "arms[0].events[1]: unknown frame `c` (frames: a, b)".to_owned()
            )
        );
        let missing = GOOD.replace("\"base\", \"a\", \"b\"", "\"base\", \"a\", \"d\"");
        assert_eq!(
            error_of(&missing),
            (
                15,
                "arms[0].relations[2]: a relation to `d`, which is not a frame of the task \
                 (frames: a, b)"
                    .to_owned()
            )
        );
        let twice = format!("{GOOD}\n[[arms]]\nname = \"right\"\nvariables = []\nrelations = []\n");
        assert_eq!(
            error_of(&twice),
            (18, "arms[1]: the arm `right` is named twice".to_owned())
        );
        let frame_twice = GOOD.replace("name = \"b\"", "name = \"a\"");
        assert_eq!(
            error_of(&frame_twice),
            (8, "frames[1]: the frame `a` is defined twice".to_owned())
        );
        let order = GOOD.replace("grip = \"open\"", "grip = \"close\"");
        assert!(error_of(&order).1.contains("expected `open` here"));
        let no_grip = GOOD.replace("\"position\", \"gripper\"", "\"position\"");
        assert_eq!(
            error_of(&no_grip).1,
            "arms[0]: `variables` must include `gripper`: the learning needs it"
        );
        let unknown_key = GOOD.replace("source = \"typed\"", "source = \"typed\"\ncolour = 1");
        let (line, message) = error_of(&unknown_key);
        assert_eq!(line, 11);
        assert!(message.contains("unknown field `colour`"), "{message}");
        let e = Task::read(Path::new("/nonexistent/task.toml")).unwrap_err();
        assert!(matches!(e, TaskFileError::Io { .. }));
    }

    const TWO_ARMS: &str = r#"
name = "handover"

[[frames]]
name = "p_o"
source = "detected"

[[frames]]
name = "p_h"
source = "typed"

[[arms]]
name = "right"
variables = ["position", "gripper"]
relations = ["base", "p_o", "p_h"]
events = [{ grip = "close", at = "p_o" }, { grip = "open", at = "p_h" }]

[[arms]]
name = "left"
variables = ["position", "gripper"]
relations = ["base", "p_h"]
events = [{ grip = "close", at = "p_h" }, { grip = "open", at = "p_h" }]
"#;

    #[test]
    fn a_task_of_two_arms_has_both_arms_columns_and_events() {
        let task = Task::from_toml(TWO_ARMS).map_err(|_| ()).unwrap();
        assert_eq!(task.arms().len(), 2);
        assert_eq!(
            &task.columns()[..8],
            [
                "right_x",
                "right_y",
                "right_z",
                "right_grip",
                "left_x",
                "left_y",
                "left_z",
                "left_grip"
            ]
        );
        assert_eq!(task.relation_frames(1), [1]);
        assert_eq!(task.event_frames(1), [1, 1]);
        assert_eq!(task.event_count(), 4);
        let handover = Task::read(&assets().join("handover.toml")).unwrap();
        assert_eq!(handover.arms().len(), 2);
        assert_eq!(handover.relation_frames(0), [0, 1]);
        assert_eq!(handover.relation_frames(1), [1, 2]);
    }

    #[test]
    fn broken_rules_of_a_second_arm_name_their_line() {
        let twice = TWO_ARMS.replace("name = \"left\"", "name = \"right\"");
        assert_eq!(
            error_of(&twice),
            (18, "arms[1]: the arm `right` is named twice".to_owned())
        );
        // Each arm's events alternate on their own: the left starts open whatever the right did.
        let order = TWO_ARMS.replace(
            "[{ grip = \"close\", at = \"p_h\" }, { grip = \"open\", at = \"p_h\" }]",
            "[{ grip = \"open\", at = \"p_h\" }]",
        );
        assert_eq!(
            error_of(&order),
            (
                22,
                "arms[1].events[0]: expected `close` here: an arm starts open and its events \
                 alternate"
                    .to_owned()
            )
        );
        let missing = TWO_ARMS.replace("[\"base\", \"p_h\"]", "[\"base\", \"p_f\"]");
        assert_eq!(
            error_of(&missing),
            (
                21,
                "arms[1].relations[1]: a relation to `p_f`, which is not a frame of the task \
                 (frames: p_o, p_h)"
                    .to_owned()
            )
        );
        // The left's release, the last event of the file.
        let last = TWO_ARMS.rfind("\"p_h\" }]").unwrap();
        let unknown = format!("{}\"p_x\"{}", &TWO_ARMS[..last], &TWO_ARMS[last + 5..]);
        assert_eq!(
            error_of(&unknown),
            (
                22,
                "arms[1].events[1]: unknown frame `p_x` (frames: p_o, p_h)".to_owned()
            )
        );
    }

    #[test]
    fn an_orientation_adds_its_columns_in_one_form() {
        let quaternion = GOOD.replace(
            "\"position\", \"gripper\"",
            "\"position\", \"quaternion\", \"gripper\"",
        );
        let task = Task::from_toml(&quaternion).map_err(|_| ()).unwrap();
        assert_eq!(
            task.columns()[..8],
            [
                "right_x",
                "right_y",
                "right_z",
                "right_qx",
                "right_qy",
                "right_qz",
                "right_qw",
                "right_grip"
            ]
        );
        let vector = GOOD.replace(
            "\"position\", \"gripper\"",
            "\"rotation_vector\", \"position\", \"gripper\"",
        );
        let task = Task::from_toml(&vector).map_err(|_| ()).unwrap();
        assert_eq!(
            task.orientation_columns(0),
            ["right_rx", "right_ry", "right_rz"]
        );
        let both = GOOD.replace(
            "\"position\", \"gripper\"",
            "\"position\", \"quaternion\", \"gripper\", \"rotation_vector\"",
        );
        assert_eq!(
            error_of(&both),
            (
                14,
                "arms[0].variables[3]: the orientation is already recorded as a quaternion: an \
                 arm records it in one form"
                    .to_owned()
            )
        );
    }

    #[test]
    fn rules_have_a_place() {
        let mut spec = Task::grab_and_place().spec().clone();
        spec.frames[1].name = "base".into();
        assert_eq!(
            Task::new(spec).unwrap_err(),
            TaskError {
                place: Place::Frame(1),
                rule: TaskRule::BadFrameName("base".into())
            }
        );
    }
}
