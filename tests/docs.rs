//! The documentation points only where a user can look: no reference to an issue tracker, and
//! every repository path it names exists.
//!
//! Scanned: README.md, ARCHITECTURE.md, every `*.md` under docs/ and golden/ (recursively), and
//! the `--help` text of `polyoracle` and of every subcommand that `polyoracle --help` lists.
//!
//! Checked:
//! - issue-tracker references: "issue 7", "issues 3", "issue #7", a bare "#7", "see `issues`",
//!   "issue note(s)", an `issues/` path;
//! - repository paths: every word (in prose, code spans and code blocks alike) whose first
//!   component is one of the repository folders (`src/`, `tests/`, `scripts/`, `docs/`, `golden/`,
//!   `.ci/`), taken from the repository root, must exist; `FILE::item` must also name an item the
//!   file has;
//! - relative links: in a markdown file, every link target `[text](path)` (images too), taken from
//!   that file's folder, must exist; http(s) links and bare anchors are not paths.
//!
//! A trailing `:LINE` or `#anchor` is stripped first. A path holding a placeholder (an uppercase
//! word such as NAME, STEP or OUTDIR, except the name of a markdown file such as README.md; a single
//! `X`; or `<`, `*`, `...`, `{`, `$`) is an example of what a user writes, not a repository path,
//! and is skipped; so are outputs a user creates (`out/...`, OUTDIR), which start with no
//! repository folder.

mod common;

use std::path::{Path, PathBuf};

/// The folders whose paths are repository paths.
const REPO_FOLDERS: [&str; 6] = ["src", "tests", "scripts", "docs", "golden", ".ci"];

/// One problem: where (file or help text, and line) and what.
#[derive(Debug)]
struct Finding {
    place: String,
    line: usize,
    what: String,
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.place, self.line, self.what)
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every issue-tracker reference in `line`, as a description.
fn issue_references(line: &str) -> Vec<String> {
    let lower = line.to_ascii_lowercase(); // the same byte offsets as `line`
    let b = lower.as_bytes();
    let mut out = Vec::new();
    // "issue N", "issues N", "issue #N", "issue note(s)".
    let mut from = 0;
    while let Some(k) = lower[from..].find("issue") {
        let start = from + k;
        from = start + 5;
        if start > 0 && (b[start - 1].is_ascii_alphanumeric() || b[start - 1] == b'_') {
            continue;
        }
        let mut end = start + 5;
        if b.get(end) == Some(&b's') {
            end += 1;
        }
        let word_end = end;
        while matches!(b.get(end), Some(b' ' | b'\t' | b'`')) {
            end += 1;
        }
        let spaced = end > word_end;
        if b.get(end) == Some(&b'#') {
            end += 1;
        }
        let digits = b[end..].iter().take_while(|c| c.is_ascii_digit()).count();
        if digits > 0 {
            out.push(format!(
                "issue-tracker reference {:?}",
                &line[start..end + digits]
            ));
        } else if spaced && lower[end..].starts_with("note") {
            out.push("issue-tracker reference \"issue note\"".to_string());
        } else if b.get(word_end) == Some(&b'/') {
            out.push("issue-tracker path \"issues/\"".to_string());
        }
    }
    // "see `issues`" (and "see issues" on its own).
    for pat in ["see `issues`", "see the `issues`", "see issues"] {
        if lower.contains(pat) {
            out.push(format!("issue-tracker reference {pat:?}"));
        }
    }
    // A bare "#N" issue number: '#' after a start, a space or an opening bracket, then digits,
    // then no letter (so neither a markdown heading "# 2" nor a colour "#0a0a0a").
    for (i, _) in lower.match_indices('#') {
        let before_ok = i == 0 || matches!(b[i - 1], b' ' | b'\t' | b'(' | b'[' | b',' | b'`');
        let digits = lower[i + 1..]
            .bytes()
            .take_while(|c| c.is_ascii_digit())
            .count();
        let next = b.get(i + 1 + digits);
        let end_ok = next.is_none_or(|c| !c.is_ascii_alphanumeric() && *c != b'_');
        if before_ok && digits > 0 && end_ok {
            out.push(format!(
                "issue-tracker number {:?}",
                &line[i..i + 1 + digits]
            ));
        }
    }
    out
}

/// `path` holds a placeholder: it is an example of what a user writes, not a repository path.
fn has_placeholder(path: &str) -> bool {
    if ["<", ">", "*", "...", "{", "}", "$", "…"]
        .iter()
        .any(|p| path.contains(p))
    {
        return true;
    }
    path.split('/').any(|component| {
        let (stem, ext) = match component.rsplit_once('.') {
            Some((s, e)) if !s.is_empty() => (s, Some(e)),
            _ => (component, None),
        };
        let upper = stem.chars().any(|c| c.is_ascii_uppercase())
            && stem
                .chars()
                .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_' || c == '-');
        // README.md, REPORT.md, SCENES.md: the names of documents, not placeholders.
        upper && ext != Some("md")
    })
}

/// `target` with a trailing `#anchor`, `?query` or `:LINE` (`:LINE-LINE`, `:LINE:COL`) removed.
fn strip_location(target: &str) -> &str {
    let mut t = target.split(['#', '?']).next().unwrap_or("");
    while let Some((head, tail)) = t.rsplit_once(':') {
        if !tail.is_empty() && tail.chars().all(|c| c.is_ascii_digit() || c == '-') {
            t = head;
        } else {
            break;
        }
    }
    t
}

/// The words of `line` that may be paths: maximal runs between separators, with trailing
/// sentence punctuation removed.
fn words(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| {
        c.is_whitespace()
            || matches!(
                c,
                '`' | '(' | ')' | '[' | ']' | '"' | '\'' | ',' | ';' | '|' | '=' | '’' | '“' | '”'
            )
    })
    .map(|w| w.trim_end_matches(['.', ':', '!', '?']))
    .filter(|w| !w.is_empty())
}

/// Does `rel` (relative to `base`) exist?
fn exists(base: &Path, rel: &str) -> bool {
    base.join(rel).exists()
}

/// Every repository path in `line` that does not exist, taken from the repository root `root`.
fn missing_repo_paths(root: &Path, line: &str) -> Vec<String> {
    let mut out = Vec::new();
    for w in words(line) {
        let w = w.strip_prefix("./").unwrap_or(w);
        let Some(first) = w.split('/').next() else {
            continue;
        };
        if !w.contains('/') || !REPO_FOLDERS.contains(&first) {
            continue;
        }
        // `src/dem/file.rs::critical_time_step`: a file and an item it defines.
        let (w, item) = match w.split_once("::") {
            Some((file, item)) => (file, Some(item.rsplit("::").next().unwrap_or(item))),
            None => (w, None),
        };
        let path = strip_location(w);
        if path.is_empty() || has_placeholder(path) {
            continue;
        }
        if !exists(root, path) {
            out.push(format!("repository path `{path}` does not exist"));
        } else if let Some(item) = item {
            let text = std::fs::read_to_string(root.join(path)).unwrap_or_default();
            if !text.contains(&format!(" {item}")) {
                out.push(format!("`{path}` names no `{item}`"));
            }
        }
    }
    out
}

/// The targets of the markdown links in `line`: `[text](target)`, `![alt](target)` and a
/// reference definition `[label]: target`.
fn link_targets(line: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = line[from..].find("](") {
        let start = from + k + 2;
        let end = line[start..]
            .find([')', ' '])
            .map_or(line.len(), |e| start + e);
        out.push(
            line[start..end]
                .trim_start_matches('<')
                .trim_end_matches('>'),
        );
        from = end;
    }
    let t = line.trim_start();
    if t.starts_with('[') && !t.starts_with("[^") {
        if let Some(k) = t.find("]: ") {
            if let Some(target) = t[k + 3..].split_whitespace().next() {
                out.push(target);
            }
        }
    }
    out
}

/// Every relative link of `line` that does not exist, taken from the markdown file's folder
/// `dir`.
fn missing_links(dir: &Path, line: &str) -> Vec<String> {
    let mut out = Vec::new();
    for target in link_targets(line) {
        let scheme = target
            .split_once(':')
            .is_some_and(|(s, _)| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphabetic()));
        if target.is_empty() || target.starts_with('#') || scheme || target.starts_with("//") {
            continue;
        }
        let path = strip_location(target);
        if path.is_empty() || has_placeholder(path) {
            continue;
        }
        if !exists(dir, path) {
            out.push(format!("link target `{target}` does not exist"));
        }
    }
    out
}

/// Every problem of `text`, named `place`. `link_dir` is the folder a markdown file's relative
/// links start from (None for a help text, which has no links).
fn check_text(root: &Path, place: &str, text: &str, link_dir: Option<&Path>) -> Vec<Finding> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut whats = issue_references(line);
        whats.extend(missing_repo_paths(root, line));
        if let Some(dir) = link_dir {
            whats.extend(missing_links(dir, line));
        }
        out.extend(whats.into_iter().map(|what| Finding {
            place: place.to_string(),
            line: i + 1,
            what,
        }));
    }
    out
}

/// Every `*.md` under `dir`, recursively, sorted.
fn markdown_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The markdown files the documentation is made of.
fn markdown_files(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md"), root.join("ARCHITECTURE.md")];
    files.extend(markdown_under(&root.join("docs")));
    files.extend(markdown_under(&root.join("golden")));
    files
}

/// The standard output of `polyoracle ARGS`, which must succeed.
fn help(args: &[&str]) -> String {
    let o = common::bin().args(args).output().unwrap();
    assert!(
        o.status.success(),
        "polyoracle {}: exit status {:?}",
        args.join(" "),
        o.status.code()
    );
    String::from_utf8(o.stdout).unwrap()
}

/// The subcommands that `polyoracle --help` lists under "Commands:" (without `help`).
fn subcommands(top: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in top.lines() {
        if line.trim_end() == "Commands:" {
            inside = true;
        } else if inside {
            if !line.starts_with("  ") {
                break;
            }
            let name = line.split_whitespace().next().unwrap_or("");
            if !name.is_empty() && name != "help" {
                out.push(name.to_string());
            }
        }
    }
    out
}

#[test]
fn the_checker_flags_planted_references() {
    let root = root();
    let dir = root.join("docs");
    let planted = "As issue 7 says, see [the notes](missing-notes.md) and `golden/no-such-file.json`.\n\
                   Fixed in #12; see `issues`; the issue notes have it; `src/dem/file.rs::no_such_fn`.\n";
    let found = check_text(&root, "planted.md", planted, Some(&dir));
    let text: Vec<String> = found.iter().map(ToString::to_string).collect();
    for expect in [
        "planted.md:1: issue-tracker reference \"issue 7\"",
        "planted.md:1: link target `missing-notes.md` does not exist",
        "planted.md:1: repository path `golden/no-such-file.json` does not exist",
        "planted.md:2: issue-tracker number \"#12\"",
        "planted.md:2: issue-tracker reference \"see `issues`\"",
        "planted.md:2: issue-tracker reference \"issue note\"",
        "planted.md:2: `src/dem/file.rs` names no `no_such_fn`",
    ] {
        assert!(
            text.iter().any(|t| t.starts_with(expect)),
            "not flagged: {expect}\nfound:\n{}",
            text.join("\n")
        );
    }
    assert_eq!(found.len(), 7, "found:\n{}", text.join("\n"));

    // What is not a problem: paths that exist, placeholders, outputs a user creates, web links,
    // anchors, line numbers, headings and colours.
    let fine = "Run `scripts/setup`, then read [ParaView](paraview.md#top), \
                [the README](../README.md), `src/main.rs:12`, `src/dem/file.rs::critical_time_step`, golden/README.md, \"Oedometer\".\n\
                Outputs: `out/smoke/summary.json`, `OUTDIR/f0-<MPa>/section.png`, \
                `golden/exact/*.json`, `docs/audit/yade-step-*/`, `golden/cases/NAME.json`, \
                `docs/X/...`, [web](https://example.org/a/b#x), [here](#layout).\n\
                # 2 grains, colour #0a0a0a, step 12,000; `tests/oracle_*.rs`; scripts/test.\n";
    let found = check_text(&root, "fine.md", fine, Some(&dir));
    assert!(
        found.is_empty(),
        "false alarms:\n{}",
        found
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn docs_and_help_point_only_to_what_exists() {
    let root = root();
    let mut findings = Vec::new();

    let files = markdown_files(&root);
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let place = f.strip_prefix(&root).unwrap().display().to_string();
        findings.extend(check_text(&root, &place, &text, Some(f.parent().unwrap())));
    }

    let top = help(&["--help"]);
    findings.extend(check_text(&root, "polyoracle --help", &top, None));
    let subs = subcommands(&top);
    let mut helped = Vec::new();
    for s in &subs {
        let text = help(&[s, "--help"]);
        assert!(
            text.contains(&format!("Usage: polyoracle {s}")),
            "polyoracle {s} --help has no usage line:\n{text}"
        );
        findings.extend(check_text(
            &root,
            &format!("polyoracle {s} --help"),
            &text,
            None,
        ));
        helped.push(s.clone());
    }

    // The scan cannot pass by scanning nothing.
    assert!(
        files.len() >= 20,
        "only {} markdown files scanned: {files:?}",
        files.len()
    );
    for must in [
        "README.md",
        "ARCHITECTURE.md",
        "docs/benchmarks.md",
        "golden/README.md",
    ] {
        assert!(
            files.iter().any(|f| f.ends_with(must)),
            "{must} was not scanned"
        );
    }
    for must in ["eval", "golden", "run", "oedometer", "audit", "demo"] {
        assert!(
            subs.iter().any(|s| s == must),
            "`polyoracle --help` lists no `{must}`: the subcommands were not read ({subs:?})"
        );
    }
    assert_eq!(helped, subs, "not every subcommand's help was scanned");

    assert!(
        findings.is_empty(),
        "{} problems in the documentation ({} markdown files, {} help texts):\n{}",
        findings.len(),
        files.len(),
        subs.len() + 1,
        findings
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n")
    );
}
