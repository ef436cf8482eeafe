//! `caskdrop size` end to end on a flat-punch end pad (one zone, an end drop): the sized deck is
//! written with its header and comments, passes `caskdrop design`, and says it was sized; a pad
//! too thin gets the explanation and no deck; the input is never overwritten; a declaration
//! error names its flag.

use std::path::PathBuf;
use std::process::{Command, Output};
#[path = "../../caskdrop/tests/support/mod.rs"]
mod support;
use support::TestDeck;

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

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caskdrop-size-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An end pad of thickness `thick` m at 10 MPa (see crates/caskdrop/tests/sizing.rs), limit 100 g.
fn pad(dir: &std::path::Path, thick: f64) -> PathBuf {
    let d = TestDeck {
        extra: support::ONE_CASE.into(),
        ..TestDeck::end_pad(
            "2 m",
            &format!("{} m", 2.0 + thick),
            "0.45 m",
            "10 MPa",
            100.0,
        )
    };
    // comments at the top and on the strength's line, which the sized deck must keep
    let deck = format!("# an end pad\n{}", d.text()).replace(
        "crush_strength = \"10 MPa\"",
        "crush_strength = \"10 MPa\"   # the pad's honeycomb",
    );
    let p = dir.join("pad.toml");
    std::fs::write(&p, deck).unwrap();
    p
}

#[test]
fn a_sized_deck_is_written_and_passes_design() {
    let d = tmp("ok");
    let deck = pad(&d, 0.2);
    let out = d.join("sized.toml");
    let args = [
        "size",
        deck.to_str().unwrap(),
        "--vary",
        "zone.P",
        "--theta-step",
        "90",
        "--angles",
        "90",
        "--objective",
        "max-crush-margin",
        "--units",
        "si",
        "--out",
        out.to_str().unwrap(),
    ];
    let o = run(&args);
    let (so, se) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{so}\n{se}");
    assert!(so.contains("SIZING: FEASIBLE"), "{so}");
    let sized = std::fs::read_to_string(&out).expect("the sized deck");
    assert!(sized.starts_with("# Sized by: caskdrop size "), "{sized}");
    assert!(sized.contains("# the pad's honeycomb"), "comment kept");
    assert!(sized.contains("crush_strength = \"19."), "{sized}");
    // and design agrees at that angle (the whole sweep of an end pad bottoms in a side drop)
    let r = run(&[
        "report",
        out.to_str().unwrap(),
        "--theta-step",
        "90",
        "--out",
        d.join("rep").to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(d.join("rep/report.html")).expect("report");
    assert!(html.contains("Sized deck."), "{}", text(&r.stderr));
    assert!(html.contains("Strength window"));
    assert!(d.join("rep/strength_window.csv").exists());
    // never over the input
    let o = run(&[
        "size",
        deck.to_str().unwrap(),
        "--out",
        deck.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("refusing to overwrite an input"));
}

#[test]
fn an_infeasible_deck_gets_the_explanation_and_no_deck() {
    let d = tmp("thin");
    let deck = pad(&d, 0.02);
    let out = d.join("sized.toml");
    let o = run(&[
        "size",
        deck.to_str().unwrap(),
        "--theta-step",
        "90",
        "--angles",
        "90",
        "--units",
        "si",
        "--out",
        out.to_str().unwrap(),
    ]);
    let so = text(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{so}");
    assert!(so.contains("INFEASIBLE"), "{so}");
    assert!(so.contains("at 90 deg"), "{so}");
    assert!(so.contains("more crush than the 20.0 mm it has"), "{so}");
    assert!(!out.exists(), "no deck for an infeasible sizing");
}

#[test]
fn a_declaration_error_names_its_flag() {
    let d = tmp("flag");
    let deck = pad(&d, 0.2);
    let o = run(&[
        "size",
        deck.to_str().unwrap(),
        "--vary",
        "Q",
        "--theta-step",
        "90",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(e.contains("--vary") && e.contains("no such zone"), "{e}");
    let o = run(&["size", deck.to_str().unwrap(), "--bounds", "P=5..1MPa"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--bounds"));
}
