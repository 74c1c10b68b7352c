//! What a recording is an episode of: its task, the operator's note, and, for a reproduction,
//! whether it succeeded. Written as the MCAP metadata record `label` (the last one counts), so
//! that the exports carry it.

use std::collections::BTreeMap;

/// The name of the MCAP metadata record with the label.
pub(crate) const LABEL_METADATA: &str = "label";

/// A recording's label.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EpisodeLabel {
    /// The task, in words (`grab and place`); empty when not known.
    pub task: String,
    /// The operator's note.
    pub note: String,
    /// Whether the task succeeded, where that was judged (a reproduction's outcome).
    pub success: Option<bool>,
}

impl EpisodeLabel {
    /// As the metadata record holds it: `task`, `note`, `success` (`true`, `false` or empty).
    pub(crate) fn to_metadata(&self) -> BTreeMap<String, String> {
        let success = self.success.map_or(String::new(), |s| s.to_string());
        [
            ("task".to_owned(), self.task.clone()),
            ("note".to_owned(), self.note.clone()),
            ("success".to_owned(), success),
        ]
        .into()
    }

    /// Reads what [`Self::to_metadata`] wrote (a key missing reads as empty).
    pub(crate) fn from_metadata(metadata: &BTreeMap<String, String>) -> Self {
        let text = |key: &str| metadata.get(key).cloned().unwrap_or_default();
        Self {
            task: text("task"),
            note: text("note"),
            success: text("success").parse().ok(),
        }
    }
}
