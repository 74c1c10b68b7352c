//! What can go wrong while loading a robot description.

/// A robot description that could not be loaded or does not fit what was asked of it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The URDF text or file could not be parsed (the message is urdf-rs's, kept as text so no
    /// dependency type leaks into this API).
    #[error("cannot read URDF {source_name}: {message}")]
    Parse {
        /// The file path, or `"text"` for a string.
        source_name: String,
        /// What the parser said.
        message: String,
    },
    /// No link, or more than one, is without a parent.
    #[error("URDF must have exactly one root link, found {count}: {names:?}")]
    Root {
        /// How many parentless links there are.
        count: usize,
        /// Their names (at most a few).
        names: Vec<String>,
    },
    /// A joint names a link that the file does not define.
    #[error("joint {joint} refers to unknown link {link}")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link has two parent joints, or the joints form a loop.
    #[error("link {link} has more than one parent or lies on a loop")]
    NotATree {
        /// The offending link.
        link: String,
    },
    /// A mimic joint names a joint that does not exist.
    #[error("joint {joint} mimics unknown joint {mimicked}")]
    UnknownMimic {
        /// The mimicking joint.
        joint: String,
        /// The joint it names.
        mimicked: String,
    },
    /// A kinematic chain was asked for between links that are not connected that way.
    #[error("no chain from {base} down to {tip}")]
    NoChain {
        /// The base link asked for.
        base: String,
        /// The tip link asked for.
        tip: String,
    },
    /// A chain has a different number of moving joints than its type holds.
    #[error("chain {base} -> {tip} has {found} moving joints, expected {expected}")]
    ChainDof {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
        /// Moving joints found on the way.
        found: usize,
        /// Moving joints the chain type holds.
        expected: usize,
    },
    /// A chain contains a joint kind it cannot drive on its own (a mimic joint).
    #[error("joint {joint} in chain {base} -> {tip} is a mimic joint, which a chain cannot drive")]
    MimicInChain {
        /// The joint.
        joint: String,
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A joint Baxter needs is missing or not what Baxter has.
    #[error("not a Baxter description: {what}")]
    NotBaxter {
        /// What is missing.
        what: String,
    },
}
