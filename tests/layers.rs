//! One direction of imports: every module of the library may use only modules of lower layers
//! (README, "Modules and layers"). This test reads the sources and fails on any path
//! `crate::X` (outside comments) that points at a module of the same or a higher layer.

use std::path::Path;

/// The layers, bottom first. A module may use only modules of earlier rows.
const LAYERS: &[&[&str]] = &[
    &["test_support"],
    &["math"],
    &["geometry", "digest", "interrupt", "scratch"],
    &["model"],
    &["world", "dynamics"],
    &["sensing"],
    &["planner"],
    &["baselines"],
    &["scenario"],
    &["sim"],
    &["output", "frame"],
    &["bench"],
    &["progress"],
    &["video"],
    &["render"],
    &["paper"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|row| row.contains(&module))
}

/// The code of a Rust source without its comments (line comments and block comments; string
/// literals are kept, which is harmless here: none spells `crate::`).
fn without_comments(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let b = src.as_bytes();
    let mut i = 0;
    let mut depth = 0;
    while i < b.len() {
        if depth == 0 && b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            depth += 1;
            i += 2;
        } else if depth > 0 && b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
            depth -= 1;
            i += 2;
        } else {
            if depth == 0 {
                out.push(b[i] as char);
            }
            i += 1;
        }
    }
    out
}

/// Every `crate::NAME` in `code`.
fn crate_paths(code: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = code;
    while let Some(k) = rest.find("crate::") {
        let after = &rest[k + "crate::".len()..];
        let name: String = after.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
        let before_ok = k == 0 || !rest.as_bytes()[k - 1].is_ascii_alphanumeric() && rest.as_bytes()[k - 1] != b'_';
        if before_ok && !name.is_empty() {
            found.push(name);
        }
        rest = after;
    }
    found
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src is readable").flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_imports_one_of_its_layer_or_above() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    files.sort();
    // The command's own modules (`mod NAME;` in main.rs, e.g. the viewer) belong to the binary,
    // where `crate::` is the binary, not the library: they are outside the library's layers.
    let main = std::fs::read_to_string(src.join("main.rs")).expect("main.rs is readable");
    let binary_modules: Vec<String> = without_comments(&main)
        .lines()
        .filter_map(|l| l.trim().strip_prefix("mod ")?.strip_suffix(';').map(str::to_string))
        .collect();
    let mut violations = Vec::new();
    let mut checked = 0;
    for f in &files {
        let rel = f.strip_prefix(&src).expect("under src");
        let top = rel.components().next().and_then(|c| c.as_os_str().to_str()).unwrap_or_default();
        let module = top.trim_end_matches(".rs");
        if module == "lib" || module == "main" || binary_modules.iter().any(|m| m == module) {
            continue;
        }
        let own = layer_of(module)
            .unwrap_or_else(|| panic!("module `{module}` ({}) is in no layer of LAYERS", rel.display()));
        let code = without_comments(&std::fs::read_to_string(f).expect("readable"));
        for used in crate_paths(&code) {
            if used == module || used == "Vec2" {
                continue;
            }
            checked += 1;
            match layer_of(&used) {
                Some(l) if l < own => {}
                Some(l) => violations
                    .push(format!("{}: `{module}` (layer {own}) uses `crate::{used}` (layer {l})", rel.display())),
                None => violations.push(format!("{}: `crate::{used}` is in no layer", rel.display())),
            }
        }
    }
    assert!(checked > 100, "the scan found the crate's paths ({checked})");
    assert!(violations.is_empty(), "imports against the layers:\n{}", violations.join("\n"));
}

#[test]
fn the_scan_sees_through_comments_and_catches_an_upward_import() {
    let code = without_comments("// crate::render in a comment\nuse crate::planner::decide; /* crate::paper */\n");
    assert_eq!(crate_paths(&code), vec!["planner".to_string()], "only the code's path");
    assert!(layer_of("planner") > layer_of("sensing"), "so sensing using the planner would be caught");
}
