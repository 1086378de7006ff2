//! The library's layers import downward only (ARCHITECTURE.md): a parse of every `crate::X` path
//! in the code (comments skipped) of `src/`, each module against its layer's rank. Inside the
//! engine (`src/dem/`), the leaf modules (vectors, parameters, bodies, the contact law, the
//! integrator, the crushing check) import no module that steps the scene: the scene calls them and
//! applies what they return.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Layer ranks, bottom first (a module may use its own rank and those below).
const LAYERS: [(&str, u32); 10] = [
    ("error", 0),
    ("fs", 0),
    ("progress", 0),
    ("exact", 1),
    ("geometry", 2),
    ("io", 3),
    ("dem", 4),
    ("report", 5),
    ("audit", 6),
    ("scenario", 7),
];

/// Inside `src/dem/`: modules that may not be imported by the listed leaves.
const DEM_LEAVES: [&str; 6] = ["vec", "params", "body", "law", "integrator", "crush"];
const DEM_STEPPING: [&str; 4] = ["scene", "file", "stage", "run"];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The identifiers following `prefix` in the code of `text` (lines that are comments skipped,
/// and the rest of a line after `//`).
fn paths_after(text: &str, prefix: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find(prefix) {
            rest = &rest[i + prefix.len()..];
            let id: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !id.is_empty() {
                out.push((n + 1, id));
            }
        }
    }
    out
}

#[test]
fn imports_flow_down_the_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let rank: BTreeMap<&str, u32> = LAYERS.iter().copied().collect();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut upward = Vec::new();
    let mut checked = 0;
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_str()
            .unwrap()
            .trim_end_matches(".rs")
            .to_string();
        // The crate root and the binary (src/main.rs and its modules in src/cli/, which use the
        // library as `polyoracle::`) stand above every layer.
        if top == "main" || top == "lib" || top == "cli" {
            continue;
        }
        let own = *rank
            .get(top.as_str())
            .unwrap_or_else(|| panic!("{}: a module of no layer: add it to LAYERS", rel.display()));
        let text = std::fs::read_to_string(f).unwrap();
        for (line, used) in paths_after(&text, "crate::") {
            let Some(&r) = rank.get(used.as_str()) else {
                continue; // a re-exported item (crate::ConvexPolyhedron)
            };
            checked += 1;
            if r > own {
                upward.push(format!(
                    "src/{}:{line}: {top} uses crate::{used}",
                    rel.display()
                ));
            }
        }
        if top == "dem" {
            let module = rel.file_stem().unwrap().to_str().unwrap();
            if DEM_LEAVES.contains(&module) {
                for (line, used) in paths_after(&text, "super::") {
                    let forbidden = DEM_STEPPING.contains(&used.as_str())
                        || (module != "integrator" && used == "integrator");
                    if forbidden {
                        upward.push(format!(
                            "src/{}:{line}: dem::{module} uses super::{used}",
                            rel.display()
                        ));
                    }
                }
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} crate paths found: the parse is broken"
    );
    assert!(
        upward.is_empty(),
        "imports against the layers:\n  {}",
        upward.join("\n  ")
    );
}

/// The parse finds paths in code and skips comments, so the check above can fail.
#[test]
fn the_parse_sees_code_and_skips_comments() {
    let text = "//! see crate::scenario\nuse crate::dem::scene::Scene; // crate::io\n    let x = crate::geometry::f(crate::exact::g());\n/// [`crate::audit`]\n";
    assert_eq!(
        paths_after(text, "crate::"),
        [
            (2, "dem".to_string()),
            (3, "geometry".to_string()),
            (3, "exact".to_string())
        ]
    );
}
