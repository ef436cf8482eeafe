//! The library's architecture, read from its source: the module graph of the top-level modules
//! (from the `crate::` paths in `src/`) has no cycle; geometry knows nothing of materials; the
//! renderer (`report/`) runs no simulation; and the library names no command-line flag (the CLI
//! adds the flag to an error, see the CLI's `flags.rs`).
//!
//! Comments and `#[cfg(test)]` modules are left out: a doc link or a unit test is not a
//! dependency of the library.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read src") {
            let p = e.expect("dir entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The top-level module a file belongs to (`design` for src/design/study.rs, `deck` for
/// src/deck/zones.rs); None for lib.rs.
fn top_module(file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src_dir()).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib").then_some(name)
}

/// The code of a file without comments, string contents kept, and without what follows a
/// `#[cfg(test)]` line (the unit tests sit at the end of a file here).
fn code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("#[cfg(test)]") {
            break;
        }
        out.push_str(strip_comment(line));
        out.push('\n');
    }
    out
}

/// A line up to its `//` comment (one outside a string literal).
fn strip_comment(line: &str) -> &str {
    let b = line.as_bytes();
    let mut in_str = false;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'\\' if in_str => i += 1,
            b'"' => in_str = !in_str,
            b'/' if !in_str && b.get(i + 1) == Some(&b'/') => return &line[..i],
            _ => {}
        }
        i += 1;
    }
    line
}

/// The top-level modules a piece of code names by `crate::NAME` (also inside
/// `use crate::{a::x, b}` groups).
fn used_modules(code: &str) -> BTreeSet<String> {
    names_after(code, "crate::")
}

/// For each file of a top-level module, the other top-level modules it uses.
fn file_edges() -> Vec<(String, PathBuf, BTreeSet<String>)> {
    let mut out = Vec::new();
    for f in rust_files(&src_dir()) {
        let Some(top) = top_module(&f) else { continue };
        let text = std::fs::read_to_string(&f).expect("read source");
        let mut used = used_modules(&code(&text));
        used.remove(&top);
        out.push((top, f, used));
    }
    out
}

/// The module graph: top-level module -> the modules it uses.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (top, _, used) in file_edges() {
        g.entry(top).or_default().extend(used);
    }
    g
}

/// A cycle of the graph, if any (depth-first search).
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        path.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = path.iter().position(|x| x == m).unwrap_or(0);
                    let mut c = path[at..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(m, g, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            let mut path = Vec::new();
            if let Some(c) = visit(n, g, &mut state, &mut path) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_reader_finds_grouped_and_inline_paths() {
    let c = code(
        "use crate::{a::X, b::{c, d}, e};\nlet x = crate::f::g(); // crate::h\nmy_crate::i;\n\
         #[cfg(test)]\nuse crate::j;",
    );
    let got: Vec<String> = used_modules(&c).into_iter().collect();
    assert_eq!(got, ["a", "b", "e", "f"]);
    // and the cycle search finds a cycle when there is one
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.entry("x".into()).or_default().insert("y".into());
    g.entry("y".into()).or_default().insert("z".into());
    assert_eq!(find_cycle(&g), None);
    g.entry("z".into()).or_default().insert("x".into());
    assert_eq!(
        find_cycle(&g).map(|c| c.join(" -> ")),
        Some("x -> y -> z -> x".into())
    );
}

#[test]
fn no_import_cycle_among_the_top_level_modules() {
    let g = graph();
    // the graph is read: the stages are there and the pipeline's edges are found
    for m in [
        "deck", "package", "geometry", "material", "crush", "dynamics", "pipeline", "design",
        "report", "table",
    ] {
        assert!(g.contains_key(m), "module {m} not found in src/");
    }
    assert!(g["pipeline"].contains("dynamics") && g["crush"].contains("geometry"));
    if let Some(c) = find_cycle(&g) {
        let who: Vec<String> = file_edges()
            .into_iter()
            .filter(|(top, _, used)| {
                c.windows(2)
                    .any(|w| &w[0] == top && used.contains(w[1].as_str()))
            })
            .map(|(top, f, _)| format!("{top}: {}", f.display()))
            .collect();
        panic!(
            "import cycle among the library's top-level modules: {}\nfiles on it:\n{}\n\
             (tables of typed cells are crate::table, not crate::report::table; the inferred-\
             geometry note is crate::package::inferred_note)",
            c.join(" -> "),
            who.join("\n")
        );
    }
}

#[test]
fn geometry_knows_nothing_of_materials_and_dynamics_uses_only_units() {
    let g = graph();
    assert!(
        !g["geometry"].contains("material"),
        "geometry uses {:?}",
        g["geometry"]
    );
    // the simulation uses units and the material's rate law (material/rate.rs), nothing else
    let dynamics: Vec<&String> = g["dynamics"]
        .iter()
        .filter(|m| *m != "units" && *m != "material")
        .collect();
    assert!(dynamics.is_empty(), "dynamics uses {dynamics:?}");
    for (top, f, used) in file_edges() {
        if top == "dynamics" && used.contains("material") {
            let text = std::fs::read_to_string(&f).expect("source file");
            assert!(
                code(&text)
                    .match_indices("crate::material::")
                    .all(|(i, _)| code(&text)[i..].starts_with("crate::material::rate::")),
                "{} uses more of material than its rate law",
                f.display()
            );
        }
    }
    // and no input stage depends on the simulation
    assert!(
        !g["material"].contains("dynamics"),
        "material uses {:?}",
        g["material"]
    );
}

/// What a renderer must not call: the simulation and the static model's computations.
const SIMULATING_CALLS: &[&str] = &[
    "simulate(",
    "run_drop(",
    "CrushCurve::compute(",
    "CurveAreas::compute(",
    "Study::new(",
    ".envelope(",
    ".monte_carlo(",
    ".run(",
    "interpenetration(",
    "governing_attachment(",
];

#[test]
fn report_renders_and_never_simulates() {
    let dir = src_dir().join("report");
    let mut found = Vec::new();
    for f in rust_files(&dir) {
        let c = code(&std::fs::read_to_string(&f).expect("read"));
        for call in SIMULATING_CALLS {
            if c.contains(call) {
                found.push(format!("{}: {call}", f.display()));
            }
        }
    }
    assert!(found.is_empty(), "report/ simulates:\n{}", found.join("\n"));
    // report/ names dynamics and crush only for the types of the results it renders (the F-d
    // curve and a drop's response, with its warning text and history column names, and the
    // model setting they were run with), listed here; any other use of those modules is an error
    let allowed: &[(&str, &[&str])] = &[
        ("crush", &["CrushCurve", "CrushSite"]),
        (
            "dynamics",
            &[
                "Response",
                "EndReason",
                "ImpactKind",
                "Outcome",
                "Warning",
                "RESTITUTION_WARNING",
                "HISTORY_COLUMNS",
                "Model",
                "Friction",
            ],
        ),
    ];
    for f in rust_files(&dir) {
        let c = code(&std::fs::read_to_string(&f).expect("read"));
        for (module, types) in allowed {
            let needle = format!("crate::{module}::");
            for (i, _) in c.match_indices(&needle) {
                let rest = &c[i + needle.len()..];
                let names: Vec<&str> = match rest.strip_prefix('{') {
                    Some(g) => g[..g.find('}').unwrap_or(g.len())]
                        .split(',')
                        .map(str::trim)
                        .filter(|s| !s.is_empty())
                        .collect(),
                    None => vec![rest
                        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .next()
                        .unwrap_or("")],
                };
                for n in names {
                    assert!(
                        types.contains(&n),
                        "{} uses crate::{module}::{n}: report/ may name only the results {types:?}",
                        f.display()
                    );
                }
            }
        }
    }
}

/// `--` then a lower-case letter, not after a letter, digit or `-` (not `---|`, not `a--b`): how
/// a flag looks in a message.
fn flag_names(line: &str) -> Vec<String> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    for (i, _) in line.match_indices("--") {
        let before = i.checked_sub(1).map(|k| b[k]);
        let after = b.get(i + 2).copied();
        let word_before = before.is_some_and(|c| c == b'-' || c.is_ascii_alphanumeric());
        if !word_before && after.is_some_and(|c| c.is_ascii_lowercase()) {
            let name: String = line[i..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                .collect();
            out.push(name);
        }
    }
    out
}

#[test]
fn the_library_names_no_command_line_flag() {
    assert_eq!(
        flag_names("\"--theta-step {step}: x\" ---| a--b"),
        ["--theta-step"]
    );
    let mut found = Vec::new();
    for f in rust_files(&src_dir()) {
        let text = std::fs::read_to_string(&f).expect("read");
        for (n, line) in code(&text).lines().enumerate() {
            for flag in flag_names(line) {
                found.push(format!("{}:{}: {flag}", f.display(), n + 1));
            }
        }
    }
    assert!(
        found.is_empty(),
        "the library names command-line flags (name the quantity; the CLI adds its flag):\n{}",
        found.join("\n")
    );
}

/// The names a piece of code reaches through `PREFIX` (`caskdrop::commands::x` gives
/// `commands`; `caskdrop::{A, b::C}` gives `A` and `b`), not after an identifier character.
fn names_after(code: &str, prefix: &str) -> BTreeSet<String> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices(prefix) {
        if code[..i]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':')
        {
            continue;
        }
        let rest = code[i + prefix.len()..].trim_start();
        match rest.strip_prefix('{') {
            Some(group) => {
                let mut depth = 0usize;
                let mut start = true;
                for (k, c) in group.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        ',' if depth == 0 => start = true,
                        c if start && !c.is_whitespace() => {
                            out.insert(ident(&group[k..]));
                            start = false;
                        }
                        _ => {}
                    }
                }
            }
            None => {
                out.insert(ident(rest));
            }
        }
    }
    out.retain(|m| !m.is_empty());
    out
}

/// The facade: the names `lib.rs` re-exports (`pub use` items, the last segment of each path or
/// its group's names) and the two modules of the front door, `commands` and `report`.
fn facade() -> BTreeSet<String> {
    let lib = code(&std::fs::read_to_string(src_dir().join("lib.rs")).expect("lib.rs"));
    let mut out: BTreeSet<String> = ["commands", "report"].map(String::from).into();
    for stmt in lib.split(';') {
        let Some(body) = stmt.trim().strip_prefix("pub use ") else {
            continue;
        };
        let names = match (body.find('{'), body.rfind('}')) {
            (Some(a), Some(b)) => body[a + 1..b].split(',').map(str::trim).collect(),
            _ => vec![body.rsplit("::").next().unwrap_or("").trim()],
        };
        for n in names {
            // `x as y` re-exports y
            let n = n.rsplit(" as ").next().unwrap_or(n).trim();
            if !n.is_empty() {
                out.insert(n.to_string());
            }
        }
    }
    out
}

#[test]
fn the_cli_imports_only_the_facade() {
    let g = names_after(
        "use caskdrop::{a::B, C};\nlet x = caskdrop::d::e(); my_caskdrop::f;",
        "caskdrop::",
    );
    assert_eq!(g.into_iter().collect::<Vec<_>>(), ["C", "a", "d"]);
    let facade = facade();
    for must in [
        "commands",
        "report",
        "Package",
        "UnitSystem",
        "DropOptions",
        "SizeSpec",
    ] {
        assert!(
            facade.contains(must),
            "lib.rs does not re-export {must}: {facade:?}"
        );
    }
    let cli = Path::new(env!("CARGO_MANIFEST_DIR")).join("../caskdrop-cli/src");
    let mut found = Vec::new();
    let mut seen = 0;
    for f in rust_files(&cli) {
        let text = std::fs::read_to_string(&f).expect("read CLI source");
        for n in names_after(&code(&text), "caskdrop::") {
            seen += 1;
            if !facade.contains(&n) {
                found.push(format!("{}: caskdrop::{n}", f.display()));
            }
        }
    }
    assert!(seen > 10, "the CLI's imports were not read ({seen})");
    assert!(
        found.is_empty(),
        "the CLI reaches past the facade (lib.rs's re-exports, commands, report):\n{}",
        found.join("\n")
    );
}

#[test]
fn only_the_deck_module_reads_or_writes_the_deck_text() {
    // the deck's layout (its TOML keys and tables) is known to deck/ alone: the reader
    // (deck/raw.rs and the section readers) and the writer (deck/edit.rs, which calibration and
    // sizing call); no other file parses or edits TOML
    let deck = src_dir().join("deck");
    let mut found = Vec::new();
    for f in rust_files(&src_dir()) {
        if f.starts_with(&deck) {
            continue;
        }
        let c = code(&std::fs::read_to_string(&f).expect("read"));
        for needle in ["toml::", "toml_edit", "DocumentMut"] {
            if c.contains(needle) {
                found.push(format!("{}: {needle}", f.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "the deck text is read or written outside deck/ (use crate::deck::DeckEdit):\n{}",
        found.join("\n")
    );
    // and the check reads what it should: the writer is where it is said to be
    let edit = code(&std::fs::read_to_string(deck.join("edit.rs")).expect("deck/edit.rs"));
    assert!(edit.contains("toml_edit::") && edit.contains("\"crush_strength\""));
}

#[test]
fn the_stages_keep_their_files_private() {
    // every stage folder's mod.rs declares its files private (`mod x;`) and re-exports what it
    // offers; report/ is the renderers' namespace (one public module per command's output)
    let mut found = Vec::new();
    let mut stages = 0;
    for e in std::fs::read_dir(src_dir()).expect("read src") {
        let dir = e.expect("dir entry").path();
        let name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("")
            .to_string();
        if !dir.is_dir() || name == "report" {
            continue;
        }
        stages += 1;
        let text = std::fs::read_to_string(dir.join("mod.rs")).expect("mod.rs");
        for line in code(&text).lines() {
            if line.trim_start().starts_with("pub mod ") {
                found.push(format!("{name}/mod.rs: {}", line.trim()));
            }
        }
    }
    assert!(stages >= 8, "only {stages} stage folders found");
    assert!(
        found.is_empty(),
        "stage files made public (re-export their items instead):\n{}",
        found.join("\n")
    );
}
