//! The sample record under data/ (synthetic, made by crates/caskdrop/examples/sample_record.rs)
//! runs through `caskdrop accel` and `caskdrop compare` as the README shows; and a record
//! without units gets a hint that fits the column.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caskdrop"))
}

fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/sample_end_drop_quarter_scale.csv")
}

#[test]
fn the_sample_record_is_labelled_synthetic_and_runs_through_accel_and_compare() {
    let text = std::fs::read_to_string(sample()).unwrap();
    assert!(
        text.lines()
            .next()
            .is_some_and(|l| l.starts_with("# SYNTHETIC") && l.contains("NOT A MEASUREMENT")),
        "the header says what it is"
    );
    let o = bin()
        .arg("accel")
        .arg(sample())
        .args(["--filter", "cfc180", "--scale", "0.25", "--height", "9 m"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains("Full size"), "{out}");
    let o = bin()
        .arg("compare")
        .arg(sample())
        .args(["--theta", "90", "--scale", "0.25", "--filter", "cfc180"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        out.contains("peak deceleration") && out.contains("Sprague-Geers"),
        "{out}"
    );
}

#[test]
fn a_column_without_a_unit_gets_a_hint_that_fits_it() {
    let d = std::env::temp_dir().join(format!("caskdrop-hint-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("r.csv");
    let mut csv = String::from("time,A1 [g]\n");
    for i in 0..20 {
        csv.push_str(&format!("{i},0\n"));
    }
    std::fs::write(&f, csv).unwrap();
    let o = bin().arg("accel").arg(&f).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("'time [ms]'") && !err.contains("time [g]"),
        "{err}"
    );
    assert!(err.contains("--time-unit"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
