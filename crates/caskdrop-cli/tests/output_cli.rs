//! The CLI's contract with scripts: exit codes, a closed pipe or a full disk answered without a
//! panic, data on stdout and status on stderr.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_caskdrop");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("caskdrop runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The exit code, asserting the run did not panic.
fn code(o: &Output) -> i32 {
    let err = text(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    o.status.code().unwrap_or_else(|| panic!("killed: {err}"))
}

/// A fresh, empty folder for one test.
fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caskdrop-output-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

/// A copy of the example deck and a 50 g half-sine record in `dir`.
fn inputs(dir: &Path) -> (PathBuf, PathBuf) {
    let deck = dir.join("deck.toml");
    std::fs::write(&deck, caskdrop::deck::HISTAR100_TOML).unwrap();
    let rec = dir.join("x.csv");
    let mut csv = String::from("time [ms], A1 [g]\n");
    for i in 0..400 {
        let t = i as f64 * 0.1;
        let a = if (5.0..=15.0).contains(&t) {
            50.0 * (std::f64::consts::PI * (t - 5.0) / 10.0).sin()
        } else {
            0.0
        };
        csv.push_str(&format!("{t:.1}, {a:.6}\n"));
    }
    std::fs::write(&rec, csv).unwrap();
    (deck, rec)
}

#[test]
fn exit_codes_pass_fail_and_input_error() {
    // ran, no verdict
    assert_eq!(code(&run(&["check"])), 0);
    // the built-in example fails its design envelope
    let o = run(&["design", "--theta-step", "30"]);
    assert_eq!(code(&o), 1);
    let out = text(&o.stdout);
    assert!(out.contains("VERDICT: FAIL (162 design points; "), "{out}");
    // a bad deck is an input error
    let d = tmp("codes");
    let bad = d.join("bad.toml");
    std::fs::write(
        &bad,
        caskdrop::deck::HISTAR100_TOML.replace("cg = \"0 in\"", "cg = \"12 psi\""),
    )
    .unwrap();
    for cmd in ["check", "design"] {
        let o = run(&[cmd, s(&bad)]);
        assert_eq!(code(&o), 2, "{cmd}");
        assert!(text(&o.stderr).contains("is not a length"));
        assert!(o.stdout.is_empty(), "{cmd}");
    }
    // so is an unknown option (clap)
    assert_eq!(code(&run(&["check", "--no-such-option"])), 2);
}

#[test]
fn a_closed_pipe_ends_quietly_and_the_files_are_written() {
    // over 1 MB of table: far more than a pipe holds, so caskdrop writes into the closed pipe
    let d = tmp("pipe");
    let csv = d.join("fd.csv");
    let mut child = Command::new(BIN)
        .args(["fd", "--theta", "0", "--every", "1", "--steps", "5000"])
        .args(["--csv", s(&csv)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    assert!(lines.next().is_some() && lines.next().is_some());
    drop(lines); // like `| head -2`
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(rows.lines().filter(|l| !l.starts_with('#')).count(), 5002);
}

#[cfg(unix)]
#[test]
fn a_stdout_closed_before_the_first_line_keeps_the_verdict_and_the_files() {
    // a socket whose peer is closed: the first write already fails with a broken pipe
    use std::os::fd::OwnedFd;
    use std::os::unix::net::UnixStream;
    let d = tmp("closed");
    let out = d.join("design");
    let (ours, peer) = UnixStream::pair().unwrap();
    drop(peer);
    let o = Command::new(BIN)
        .args(["design", "--theta-step", "30", "--out", s(&out)])
        .stdout(Stdio::from(OwnedFd::from(ours)))
        .output()
        .unwrap();
    assert_eq!(code(&o), 1, "{}", text(&o.stderr));
    assert!(out.join("governing.csv").is_file());
    assert!(text(&o.stderr).contains("wrote"));
}

#[test]
fn a_full_stdout_is_an_error_with_its_own_exit_code() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        eprintln!("no /dev/full: skipped");
        return;
    }
    for args in [vec!["check"], vec!["fd", "--theta", "10"]] {
        let f = std::fs::OpenOptions::new().write(true).open(full).unwrap();
        let o = Command::new(BIN)
            .args(&args)
            .stdout(f)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(code(&o), 3, "{args:?}");
        let err = text(&o.stderr);
        assert!(
            err.contains("error: cannot write to stdout") && err.contains("No space left"),
            "{err}"
        );
    }
}

#[test]
fn status_lines_go_to_stderr() {
    let d = tmp("status");
    let (_, rec) = inputs(&d);
    let svg = d.join("x.svg");
    let o = run(&["accel", s(&rec), "--svg", s(&svg)]);
    assert_eq!(code(&o), 0);
    assert!(text(&o.stderr).contains(&format!("SVG written to {}", svg.display())));
    assert!(!text(&o.stdout).contains("written"));
    let o = run(&["drop", "--theta", "90", "--out", s(&d.join("drop"))]);
    assert_eq!(code(&o), 0);
    assert!(text(&o.stderr).contains("wrote"));
    assert!(!text(&o.stdout).contains("wrote"));
}
