//! A reader that stops after the first line (`senka info | head -1`): the commands end as
//! they would have (status 0), without the panic `println!` gives on a closed stdout.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

/// Runs senka with `args`, reads one line of its standard output, closes the pipe and
/// returns the exit status and standard error.
fn first_line_only(args: &[&str]) -> (Option<i32>, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_senka"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SENKA_DEVICE", "llvmpipe")
        .env("SENKA_VALIDATION", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run senka");
    let mut first = String::new();
    BufReader::new(child.stdout.take().expect("piped"))
        .read_line(&mut first)
        .expect("read the first line");
    // The reader is dropped here: what senka writes from now on meets a closed pipe.
    let out = child.wait_with_output().expect("wait for senka");
    (
        out.status.code(),
        first,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_closed_stdout_ends_no_command_in_a_panic() {
    // bench prints its first line before timing anything and the table after, so the table
    // surely meets the closed pipe; info prints its lines at once (they may all fit in the
    // pipe before it closes) and is checked as users meet it.
    let bench = [
        "bench",
        "--scene",
        "assets/scenes/default.toml",
        "--backends",
        "reference",
        "--frames",
        "1",
        "--width",
        "64",
        "--height",
        "48",
    ];
    for args in [&bench[..], &["info"]] {
        let (status, first, err) = first_line_only(args);
        assert!(!first.is_empty(), "{args:?}: a first line; stderr: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(status, Some(0), "{args:?}: exit status; stderr: {err}");
    }
}
