//! Helpers shared by the tests that drive the command line.

use std::process::{Command, Output};

/// Run the built `motordyn` binary with `args` and collect its output.
pub fn motordyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motordyn"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The command fails cleanly as bad input: exit code 2, no panic, and an error that names every
/// `must_name`.
#[allow(dead_code)] // not every test binary that includes this module checks errors
pub fn assert_clean_error(args: &[&str], must_name: &[&str]) {
    assert_fails_with(2, args, must_name);
}

/// The command fails cleanly with exit code `code` (1 I/O, 2 bad input, 4 the solve failed), no
/// panic, and an error that names every `must_name`.
#[allow(dead_code)]
pub fn assert_fails_with(code: i32, args: &[&str], must_name: &[&str]) {
    let o = motordyn(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for name in must_name {
        assert!(
            err.contains(name),
            "{args:?}: the error does not name `{name}`: {err}"
        );
    }
}
