//! Without a runtime the session fails with one line that names the cause (its own binary:
//! the environment is changed before anything reads it).

use embody_xr::{SessionConfig, XrError, XrSession};

#[test]
fn no_runtime_is_one_line_naming_the_cause() {
    let missing = std::env::temp_dir().join("embody-no-such-runtime.json");
    // SAFETY: the only test of this binary, before any thread that reads the environment.
    unsafe { std::env::set_var("XR_RUNTIME_JSON", &missing) };
    let error = match XrSession::new(&SessionConfig::default()) {
        Ok(_) => panic!("a session without a runtime"),
        Err(e) => e,
    };
    let message = error.to_string();
    assert!(!message.contains('\n'), "{message}");
    // A machine without the loader says so instead.
    assert!(
        matches!(error, XrError::NoRuntime { .. } | XrError::NoLoader { .. }),
        "{error:?}"
    );
    eprintln!("{message}");
}
