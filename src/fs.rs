//! Files written safely. Every output goes through a [`TempFile`]: a temporary file beside the
//! target (`.NAME.tmpPID`), renamed onto the target only when complete, so a reader never sees a
//! half-written file and an old file is replaced only by a complete one.
//!
//! - A target that exists and is not a regular file (a device, a directory, a symbolic link, a
//!   FIFO) is never replaced: the write fails with an error naming it.
//! - A temporary file never outlives the command: the guard removes it on an error or an early
//!   return, and on SIGINT, SIGTERM or SIGHUP the handler of [`install_interrupt_handler`]
//!   removes every live one, prints what was kept (the note of [`set_interrupt_note`]) and exits
//!   with status 130.
//!
//! Reading: [`parse_json`] (and [`StrictValue`] for streamed documents) is every input reader's
//! JSON parser. It is strict: a key repeated in one object is an error naming its path
//! (serde_json alone keeps the last one silently).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary files alive in this process, and whether the interrupt handler is exiting.
struct Live {
    exiting: bool,
    paths: Vec<PathBuf>,
    note: String,
}

static LIVE: Mutex<Live> = Mutex::new(Live {
    exiting: false,
    paths: Vec::new(),
    note: String::new(),
});

/// The registry, locked. Once the handler is exiting, a caller waits for the exit instead of
/// creating or renaming anything more.
fn live() -> std::sync::MutexGuard<'static, Live> {
    let guard = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    if guard.exiting {
        drop(guard);
        loop {
            std::thread::park();
        }
    }
    guard
}

/// What an interruption keeps and how to resume, printed by the interrupt handler (one line,
/// or empty for nothing).
pub fn set_interrupt_note(note: impl Into<String>) {
    live().note = note.into();
}

/// Installs the SIGINT/SIGTERM/SIGHUP handler: it removes the live temporary files, prints
/// "interrupted: ..." with the note, and exits with status 130. Call once, from `main`.
pub fn install_interrupt_handler() -> Result<(), String> {
    ctrlc::set_handler(|| {
        let mut g = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        g.exiting = true;
        let mut removed = 0;
        for p in g.paths.drain(..) {
            if std::fs::remove_file(&p).is_ok() {
                removed += 1;
            }
        }
        let mut msg = format!("interrupted: {removed} temporary file(s) removed");
        if !g.note.is_empty() {
            msg.push_str("; ");
            msg.push_str(&g.note);
        }
        let _ = writeln!(std::io::stderr(), "{msg}");
        std::process::exit(130);
    })
    .map_err(|e| format!("cannot install the interrupt handler: {e}"))
}

/// An error unless `path` is absent or a regular file (not followed if a symbolic link).
pub fn check_replaceable(path: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "exists and is not a regular file: refusing to replace it",
        )),
        _ => Ok(()),
    }
}

/// The temporary file used to write `path`: `.NAME.tmpPID` in the same directory (so the rename
/// stays on one file system).
fn temporary_beside(path: &Path) -> PathBuf {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dir.join(format!(".{name}.tmp{}", std::process::id()))
}

/// A temporary file beside a target, removed unless [`TempFile::commit`] renamed it onto the
/// target.
#[derive(Debug)]
pub struct TempFile {
    tmp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl TempFile {
    /// Creates the temporary file for `target` (which must be absent or a regular file) and
    /// opens it for writing. `extension`: appended to the temporary name (some encoders pick
    /// the format from it).
    pub fn create(target: &Path, extension: Option<&str>) -> std::io::Result<(TempFile, File)> {
        check_replaceable(target)?;
        let mut tmp = temporary_beside(target).into_os_string();
        if let Some(e) = extension {
            tmp.push(".");
            tmp.push(e);
        }
        let tmp = PathBuf::from(tmp);
        let mut g = live();
        let file = File::create(&tmp)?;
        g.paths.push(tmp.clone());
        Ok((
            TempFile {
                tmp,
                target: target.to_path_buf(),
                committed: false,
            },
            file,
        ))
    }

    /// The temporary file's path.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// Renames the temporary file onto the target (checked again: still absent or a regular
    /// file).
    pub fn commit(mut self) -> std::io::Result<()> {
        check_replaceable(&self.target)?;
        let mut g = live();
        std::fs::rename(&self.tmp, &self.target)?;
        g.paths.retain(|p| p != &self.tmp);
        self.committed = true;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.committed {
            let mut g = live();
            let _ = std::fs::remove_file(&self.tmp);
            g.paths.retain(|p| p != &self.tmp);
        }
    }
}

/// Writes `text` to `path` atomically ([`TempFile`]).
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let (tmp, mut f) = TempFile::create(path, None)?;
    f.write_all(text.as_bytes())?;
    f.sync_all()?;
    drop(f);
    tmp.commit()
}

/// Appends `text` to the file at `path` (created if missing; must be a regular file): the CSV
/// rows of a running job.
pub fn append_to(path: &Path, text: &str) -> std::io::Result<()> {
    check_replaceable(path)?;
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    f.write_all(text.as_bytes())
}

/// Rewrites a CSV file for a resumption (atomically): `head`, then the complete rows (ending in a
/// newline: a row cut short by a kill is dropped) whose first column, a step, is <= `step`.
pub fn truncate_rows(path: &Path, head: &str, step: u64) -> std::io::Result<()> {
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let mut out = String::from(head);
    for line in old.split_inclusive('\n').skip(1) {
        let Some(row) = line.strip_suffix('\n') else {
            continue;
        };
        let s: Option<u64> = row.split(',').next().and_then(|x| x.parse().ok());
        if s.is_some_and(|s| s <= step) {
            out.push_str(line);
        }
    }
    write_atomically(path, &out)
}

/// Where a value sits in a document, rendered only for an error message.
#[derive(Clone, Copy)]
enum JsonPath<'a> {
    Root,
    Key(&'a JsonPath<'a>, &'a str),
    Index(&'a JsonPath<'a>, usize),
}

impl std::fmt::Display for JsonPath<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            JsonPath::Root => f.write_str("(top)"),
            JsonPath::Key(JsonPath::Root, k) => f.write_str(k),
            JsonPath::Key(p, k) => write!(f, "{p}.{k}"),
            JsonPath::Index(p, i) => write!(f, "{p}[{i}]"),
        }
    }
}

/// The key under which serde_json (feature `arbitrary_precision`, this crate's configuration)
/// hands a number to a visitor: a one-entry map holding the number's text. The tests pin it.
const NUMBER_TOKEN: &str = "$serde_json::private::Number";

/// A JSON value built as serde_json's own `Value` would be (numbers keep their text), except
/// that an object repeating a key is an error naming the key's path.
pub struct StrictValue<'a>(JsonPath<'a>);

impl StrictValue<'static> {
    /// The seed for a whole document.
    pub fn root() -> Self {
        StrictValue(JsonPath::Root)
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for StrictValue<'_> {
    type Value = serde_json::Value;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<serde_json::Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for StrictValue<'_> {
    type Value = serde_json::Value;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, b: bool) -> Result<serde_json::Value, E> {
        Ok(b.into())
    }
    fn visit_i64<E>(self, x: i64) -> Result<serde_json::Value, E> {
        Ok(x.into())
    }
    fn visit_u64<E>(self, x: u64) -> Result<serde_json::Value, E> {
        Ok(x.into())
    }
    fn visit_f64<E: serde::de::Error>(self, x: f64) -> Result<serde_json::Value, E> {
        serde_json::Number::from_f64(x)
            .map(serde_json::Value::Number)
            .ok_or_else(|| E::custom(format!("{}: not a finite number", self.0)))
    }
    fn visit_str<E>(self, s: &str) -> Result<serde_json::Value, E> {
        Ok(s.into())
    }
    fn visit_string<E>(self, s: String) -> Result<serde_json::Value, E> {
        Ok(s.into())
    }
    fn visit_unit<E>(self) -> Result<serde_json::Value, E> {
        Ok(serde_json::Value::Null)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut a: A,
    ) -> Result<serde_json::Value, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = a.next_element_seed(StrictValue(JsonPath::Index(&self.0, out.len())))? {
            out.push(v);
        }
        Ok(serde_json::Value::Array(out))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut m: A,
    ) -> Result<serde_json::Value, A::Error> {
        use serde::de::Error;
        let mut out = serde_json::Map::new();
        while let Some(k) = m.next_key::<String>()? {
            if k == NUMBER_TOKEN && out.is_empty() {
                let text: String = m.next_value()?;
                return text
                    .parse::<serde_json::Number>()
                    .map(serde_json::Value::Number)
                    .map_err(|e| A::Error::custom(format!("{}: {e}", self.0)));
            }
            let path = JsonPath::Key(&self.0, &k);
            if out.contains_key(&k) {
                return Err(A::Error::custom(format!(
                    "{path}: duplicate key (each key once per object)"
                )));
            }
            let v = m.next_value_seed(StrictValue(path))?;
            out.insert(k, v);
        }
        Ok(serde_json::Value::Object(out))
    }
}

/// Parses JSON input strictly: malformed or truncated text, or an object that repeats a key,
/// is an error (the message names the path of the repeated key, and the line and column).
pub fn parse_json(text: &str) -> Result<serde_json::Value, String> {
    use serde::de::DeserializeSeed;
    let mut d = serde_json::Deserializer::from_str(text);
    let v = StrictValue::root()
        .deserialize(&mut d)
        .and_then(|v| d.end().map(|()| v))
        .map_err(|e| e.to_string())?;
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("polyoracle-fs-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_row_cut_short_is_dropped_and_later_rows_too() {
        let d = scratch("trunc");
        let p = d.join("s.csv");
        // A kill while appending step 1230 left "12" (no newline): it must not pass as step 12.
        std::fs::write(&p, "step,x\n10,a\n20,b\n30,c\n12").unwrap();
        truncate_rows(&p, "step,x\n", 20).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "step,x\n10,a\n20,b\n");
        append_to(&p, "30,d\n").unwrap();
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            "step,x\n10,a\n20,b\n30,d\n"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn only_regular_files_are_replaced_and_no_temporary_file_stays() {
        let d = scratch("targets");
        let file = d.join("f.json");
        write_atomically(&file, "one").unwrap();
        write_atomically(&file, "two").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "two");
        // A directory, a symbolic link and a FIFO-like non-file are refused, and left as they were.
        let dir = d.join("sub");
        std::fs::create_dir_all(&dir).unwrap();
        assert!(write_atomically(&dir, "x").is_err());
        assert!(dir.is_dir());
        let link = d.join("link");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(&file, &link).unwrap();
        let e = write_atomically(&link, "x").unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(append_to(&link, "x").is_err());
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "two");
        // An abandoned temporary file is removed by its guard.
        let (t, _f) = TempFile::create(&d.join("g.json"), None).unwrap();
        let tmp = t.path().to_path_buf();
        assert!(tmp.exists());
        drop(t);
        assert!(!tmp.exists());
        let names: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn repeated_keys_are_refused_with_their_path() {
        assert!(parse_json(r#"{"a": [1, {"b": 2, "c": 1e400}], "d": "x"}"#).is_ok());
        let e = parse_json(r#"{"cases": [{"id": "c", "op": "hull", "op": "clip"}]}"#).unwrap_err();
        assert!(e.starts_with("cases[0].op: duplicate key"), "{e}");
        let e = parse_json(r#"{"a": 1, "a": 1}"#).unwrap_err();
        assert!(e.starts_with("a: duplicate key"), "{e}");
        let e = parse_json(r#"{"a": [1, 2"#).unwrap_err();
        assert!(e.contains("EOF"), "{e}");
        assert!(parse_json(r#"{"a": 1} x"#).is_err());
        // The same values as serde_json's own parser, numbers' text included (this pins the
        // number token of serde_json's arbitrary_precision).
        let text = r#"{"n": [0, -1, 18446744073709551615, 1e400, 0.1, -2.5e-320, 123456789012345678901234567890],
            "s": "\u00e9\n", "t": true, "z": null, "o": {"$x": {}}}"#;
        let ours = parse_json(text).unwrap();
        let theirs: serde_json::Value = serde_json::from_str(text).unwrap();
        assert_eq!(ours, theirs);
        assert_eq!(ours.to_string(), theirs.to_string());
    }
}
