//! Every CSV and JSON file the commands write loads in Python (`csv`, `json`, and pandas when
//! installed) with numbers where numbers belong: tests/tidy_check.py on the folders of `report`,
//! `design`, `drop` and `validate`, in both unit systems. And the drop's accelerogram is a
//! record `caskdrop accel` reads.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caskdrop"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caskdrop-tidy-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str], out: &Path) -> i32 {
    let o = bin().args(args).arg(out).output().unwrap();
    let code = o.status.code().unwrap_or(-1);
    assert!(
        code == 0 || code == 1,
        "{args:?}: exit {code}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    code
}

fn python() -> bool {
    Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn every_file_loads_in_python_with_numbers_where_numbers_belong() {
    let dirs = [
        (tmp("report"), vec!["report", "--theta-step", "15", "--out"]),
        (
            tmp("design-si"),
            vec![
                "--units",
                "si",
                "design",
                "--theta-step",
                "30",
                "--samples",
                "20",
                "--out",
            ],
        ),
        (
            tmp("design-paper"),
            vec!["design", "--model", "paper", "--theta-step", "15", "--out"],
        ),
        (tmp("drop"), vec!["drop", "--theta", "15", "--out"]),
        (
            tmp("drop-paper"),
            vec!["drop", "--theta", "15", "--model", "paper", "--out"],
        ),
        (tmp("validate"), vec!["validate", "--similitude", "--out"]),
    ];
    for (d, args) in &dirs {
        run(args, d);
    }
    // the record analyses' JSON, beside the drop that made the record
    let d = &dirs[3].0;
    let rec = d.join("accelerogram.csv");
    for (cmd, extra) in [
        ("accel", vec!["--filter", "cfc180"]),
        ("compare", vec!["--theta", "15", "--filter", "cfc180"]),
    ] {
        let o = bin()
            .arg(cmd)
            .arg(&rec)
            .args(extra)
            .arg("--json")
            .arg(d.join(format!("{cmd}.json")))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{cmd}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // the drop's files: no NaN in the history (the paper model does not track the far limiter)
    for d in [&dirs[3].0, &dirs[4].0] {
        let h = std::fs::read_to_string(d.join("history.csv")).unwrap();
        assert!(!h.to_lowercase().contains("nan"), "NaN in {}", d.display());
        assert!(d.join("accelerogram.csv").is_file());
    }
    if !python() {
        eprintln!("python3 not installed: tests/tidy_check.py skipped");
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tidy_check.py");
    let o = Command::new("python3")
        .arg(script)
        .args(dirs.iter().map(|(d, _)| d))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(text.contains("tidy:"), "{text}");
    for (d, _) in &dirs {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn the_drop_accelerogram_is_a_record_accel_reads() {
    let d = tmp("accel");
    run(&["drop", "--theta", "90", "--out"], &d);
    let rec = d.join("accelerogram.csv");
    let o = bin()
        .arg("accel")
        .arg(&rec)
        .args(["--filter", "cfc180", "--height", "9 m"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // the end drop's CG reading: the record's peak is the drop's printed CG peak
    let drop = bin().args(["drop", "--theta", "90"]).output().unwrap();
    let dtext = String::from_utf8_lossy(&drop.stdout);
    let peak_drop: f64 = dtext
        .lines()
        .find(|l| {
            let l = l.trim_start();
            l.starts_with("single") || l.starts_with("primary")
        })
        .and_then(|l| l.split_whitespace().nth(3))
        .and_then(|v| v.parse().ok())
        .expect("the drop's peak g");
    let peak_rec: f64 = out
        .lines()
        .find(|l| l.trim_start().starts_with("CG "))
        .and_then(|l| l.split_whitespace().nth(2))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no CG row in\n{out}"));
    assert!(
        (peak_rec - peak_drop).abs() < 0.05 * peak_drop,
        "record {peak_rec} g, drop {peak_drop} g\n{out}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
