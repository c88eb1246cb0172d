//! Helpers shared by the tests that drive the command line.

use std::process::{Command, Output};

/// Run the built `motordyn` binary with `args` and collect its output.
pub fn motordyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motordyn"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The command fails cleanly: exit code 2, no panic, and an error that names every `must_name`.
#[allow(dead_code)] // not every test binary that includes this module checks errors
pub fn assert_clean_error(args: &[&str], must_name: &[&str]) {
    let o = motordyn(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for name in must_name {
        assert!(
            err.contains(name),
            "{args:?}: the error does not name `{name}`: {err}"
        );
    }
}
