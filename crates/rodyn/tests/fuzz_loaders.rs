//! A fuzzing campaign for the URDF and DH TOML readers (proptest, runs with `cargo test`):
//! the bundled model files mutated by truncation, character flips, slice duplication and
//! deletion, deep nesting and extreme numbers. Whatever the input, a loader must return — never
//! panic or abort — with either a sane model or an error that names the source.
//!
//! A longer campaign: `PROPTEST_CASES=20000 cargo test -p rodyn --test fuzz_loaders`.

use proptest::prelude::*;
use rodyn::Model;
use std::path::PathBuf;

/// The bundled model files (found where the crate keeps them, or at the workspace root).
fn model_files(ext: &str) -> Vec<String> {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dirs = [manifest.join("models"), manifest.join("../../models")];
    let dir = dirs.iter().find(|d| d.is_dir()).expect("the models directory");
    let mut out = Vec::new();
    let mut pending = vec![dir.clone()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                pending.push(p);
            } else if p.extension().is_some_and(|e| e == ext) {
                out.push(std::fs::read_to_string(&p).unwrap());
            }
        }
    }
    out.sort();
    assert!(out.len() >= 2, "no .{ext} seeds in {}", dir.display());
    out
}

/// One edit of a text; positions are fractions of its length.
#[derive(Clone, Debug)]
enum Mutation {
    Truncate(f64),
    Replace(f64, &'static str),
    Duplicate(f64, usize),
    Delete(f64, usize),
    Nest(f64, usize, bool),
    Number(f64, &'static str),
}

const PIECES: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "'",
    "=",
    "&",
    "&amp;",
    "&#0;",
    "]]>",
    "<!--",
    "-->",
    " ",
    "\n",
    "0",
    "-",
    "e",
    "[",
    "]",
    "{",
    "}",
    ",",
    "#",
    "\\",
    "\u{0}",
    "\u{feff}",
    "é",
    "<robot>",
    "</robot>",
    "<link name=\"x\"/>",
    "[[links]]",
    "joint = \"fixed\"",
    "name = \"joint1\"",
    "inf",
    "nan",
];

const NUMBERS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e999",
    "1e-320",
    "nan",
    "-inf",
    "inf",
    "-0",
    "0",
    "1e200 1e200 0",
    "0 0 0 0",
    "abc",
    "1 2",
    "1 2 3 4",
    "",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = 0.0..1.0f64;
    prop_oneof![
        at.clone().prop_map(Mutation::Truncate),
        (at.clone(), proptest::sample::select(PIECES)).prop_map(|(a, p)| Mutation::Replace(a, p)),
        (at.clone(), 1..400usize).prop_map(|(a, n)| Mutation::Duplicate(a, n)),
        (at.clone(), 1..200usize).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (at.clone(), 1..3000usize, any::<bool>()).prop_map(|(a, n, xml)| Mutation::Nest(a, n, xml)),
        (at, proptest::sample::select(NUMBERS)).prop_map(|(a, n)| Mutation::Number(a, n)),
    ]
}

/// The char boundary at fraction `f` of `s`.
fn position(s: &str, f: f64) -> usize {
    let mut i = ((s.len() as f64) * f) as usize;
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(mut s: String, m: &Mutation) -> String {
    match *m {
        Mutation::Truncate(f) => s.truncate(position(&s, f)),
        Mutation::Replace(f, piece) => {
            let i = position(&s, f);
            let end = s[i..].chars().next().map_or(i, |c| i + c.len_utf8());
            s.replace_range(i..end, piece);
        }
        Mutation::Duplicate(f, n) => {
            // Prefer duplicating from an element or table start, to repeat whole elements.
            let i = position(&s, f);
            let i = s[..i].rfind(['<', '[']).unwrap_or(i);
            let end = position(&s, ((i + n).min(s.len())) as f64 / s.len().max(1) as f64);
            let copy = s[i..end].to_string();
            s.insert_str(end, &copy);
        }
        Mutation::Delete(f, n) => {
            let i = position(&s, f);
            let end = position(&s, ((i + n).min(s.len())) as f64 / s.len().max(1) as f64).max(i);
            s.replace_range(i..end, "");
        }
        Mutation::Nest(f, n, xml) => {
            let i = position(&s, f);
            let (open, close) = if xml { ("<x>", "</x>") } else { ("[", "]") };
            s.insert_str(i, &format!("{}{}", open.repeat(n), close.repeat(n)));
        }
        Mutation::Number(f, number) => {
            // Replace the first number token after the position.
            let i = position(&s, f);
            if let Some(start) = s[i..].find(|c: char| c.is_ascii_digit()).map(|k| i + k) {
                let len = s[start..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                    .unwrap_or(s.len() - start);
                s.replace_range(start..start + len, number);
            }
        }
    }
    s
}

/// What a loaded model must be, whatever the file: every number finite, axes unit vectors,
/// masses ≥ 0, inertias valid.
fn assert_sane(m: &Model) {
    for (j, b) in m.joints().iter().zip(m.bodies()) {
        assert!((j.axis.norm() - 1.0).abs() < 1e-12, "axis {:?}", j.axis);
        let p = &j.placement;
        assert!(p.rot.iter().chain(p.trans.iter()).all(|v| v.is_finite()), "{p:?}");
        assert!((p.rot.transpose() * p.rot - nalgebra::Matrix3::identity()).abs().max() < 1e-9);
        if let Some((lo, hi)) = j.limits {
            assert!(lo <= hi);
        }
        assert!(b.validate("fuzz").is_ok(), "{b:?}");
    }
    assert!(m.gravity().iter().all(|g| g.is_finite()));
}

/// Loaded or refused; panics (through the asserts) on anything else.
fn check(result: rodyn::Result<Model>, max_message: Option<usize>) -> bool {
    match result {
        Ok(m) => {
            assert_sane(&m);
            true
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.starts_with("fuzz"), "{msg}");
            if let Some(max) = max_message {
                assert!(msg.len() <= max, "{} bytes: {}", msg.len(), &msg[..max]);
            }
            false
        }
    }
}

/// Runs `load` on mutated seeds (`PROPTEST_CASES` cases, 256 by default) and prints how many
/// loaded and how many were refused (`--nocapture` shows it).
fn campaign(name: &str, seeds: Vec<String>, load: impl Fn(String) -> rodyn::Result<Model>, max_message: Option<usize>) {
    let config = ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let cases = config.cases;
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let loaded = std::cell::Cell::new(0usize);
    let strategy = (0..seeds.len(), proptest::collection::vec(mutation(), 1..5));
    let outcome = runner.run(&strategy, |(seed, edits)| {
        let text = edits.iter().fold(seeds[seed].clone(), apply);
        if check(load(text), max_message) {
            loaded.set(loaded.get() + 1);
        }
        Ok(())
    });
    if let Err(e) = outcome {
        panic!("{name}: {e}");
    }
    eprintln!(
        "{name}: {cases} cases: {} loaded, the rest refused with an error",
        loaded.get()
    );
}

#[test]
fn mutated_urdfs_load_or_fail_cleanly() {
    // Names and values are cut in messages too: a couple of KB at most.
    campaign(
        "URDF",
        model_files("urdf"),
        |t| rodyn::urdf::load_urdf_str(&t, "fuzz"),
        Some(2000),
    );
}

#[test]
fn mutated_dh_tables_load_or_fail_cleanly() {
    // Messages cut long values and source lines: a few hundred bytes at most.
    campaign(
        "DH TOML",
        model_files("toml"),
        |t| rodyn::dh::load_dh_str(&t, "fuzz", "m"),
        Some(1000),
    );
}

/// The seeds themselves load (so the campaign starts from valid files).
#[test]
fn seeds_load() {
    for text in model_files("urdf") {
        assert_sane(&rodyn::urdf::load_urdf_str(&text, "seed").unwrap());
    }
    for text in model_files("toml") {
        assert_sane(&rodyn::dh::load_dh_str(&text, "seed", "m").unwrap());
    }
}
