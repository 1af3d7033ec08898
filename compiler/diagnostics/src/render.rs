//! Rendering diagnostics for people (codespan-reporting) and for tools (JSON lines).

use crate::diagnostic::{Diagnostic, Severity};
use crate::source::{FileId, SourceMap};
use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::{Error as FilesError, Files};
use codespan_reporting::term;
use serde_json::{Value, json};

/// Adapter so codespan-reporting reads files straight from a [`SourceMap`].
struct MapFiles<'a>(&'a SourceMap);

impl<'a> Files<'a> for MapFiles<'a> {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.0
            .get(id)
            .map(|f| f.name())
            .ok_or(FilesError::FileMissing)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.0
            .get(id)
            .map(|f| f.text())
            .ok_or(FilesError::FileMissing)
    }

    fn line_index(&'a self, id: FileId, byte_index: usize) -> Result<usize, FilesError> {
        let f = self.0.get(id).ok_or(FilesError::FileMissing)?;
        Ok(f.line_index(byte_index))
    }

    fn line_range(
        &'a self,
        id: FileId,
        line_index: usize,
    ) -> Result<std::ops::Range<usize>, FilesError> {
        let f = self.0.get(id).ok_or(FilesError::FileMissing)?;
        let starts = f.line_starts();
        let start = *starts.get(line_index).ok_or(FilesError::LineTooLarge {
            given: line_index,
            max: starts.len().saturating_sub(1),
        })?;
        let end = starts
            .get(line_index + 1)
            .copied()
            .unwrap_or(f.text().len());
        Ok(start..end)
    }
}

fn to_codespan(map: &SourceMap, d: &Diagnostic) -> cs::Diagnostic<FileId> {
    let severity = match d.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
        Severity::Note => cs::Severity::Note,
    };
    let labels = d
        .labels
        .iter()
        .filter_map(|l| {
            let f = map.get(l.span.file)?;
            let s = f.clamp(l.span.start as usize);
            let e = f.clamp(l.span.end as usize).max(s);
            let style = if l.primary {
                cs::LabelStyle::Primary
            } else {
                cs::LabelStyle::Secondary
            };
            Some(cs::Label::new(style, l.span.file, s..e).with_message(l.message.clone()))
        })
        .collect();
    let mut notes = d.notes.clone();
    // The fix itself is data for tools (JSON, the language server); people read the help.
    if let Some(help) = &d.help {
        notes.push(format!("help: {help}"));
    }
    cs::Diagnostic::new(severity)
        .with_code(d.code.as_str())
        .with_message(d.message.clone())
        .with_labels(labels)
        .with_notes(notes)
}

/// Render diagnostics as a human reads them, with ANSI colour when `color` is true.
pub fn human(map: &SourceMap, diags: &[Diagnostic], color: bool) -> String {
    let config = term::Config::default();
    let files = MapFiles(map);
    let mut out = String::new();
    for d in diags {
        let c = to_codespan(map, d);
        if color {
            let mut buf = term::termcolor::Buffer::ansi();
            if term::emit_to_write_style(&mut buf, &config, &files, &c).is_ok() {
                out.push_str(&String::from_utf8_lossy(buf.as_slice()));
            }
        } else if let Ok(s) = term::emit_into_string(&config, &files, &c) {
            out.push_str(&s);
        }
    }
    out
}

/// A short summary line such as `2 errors, 1 warning`.
pub fn summary(diags: &[Diagnostic]) -> String {
    let e = diags
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .count();
    let w = diags
        .iter()
        .filter(|d| d.severity == Severity::Warning)
        .count();
    let plural = |n: usize, s: &str| {
        if n == 1 {
            format!("{n} {s}")
        } else {
            format!("{n} {s}s")
        }
    };
    format!("{}, {}", plural(e, "error"), plural(w, "warning"))
}

fn position(map: &SourceMap, span: crate::Span) -> Value {
    match map.get(span.file) {
        Some(f) => {
            let lc = f.line_col(span.start as usize);
            let end = f.line_col(span.end as usize);
            json!({
                "file": f.name(),
                "line": lc.line,
                "column": lc.column,
                "end_line": end.line,
                "end_column": end.column,
                "span": { "start": span.start, "end": span.end },
            })
        }
        None => Value::Null,
    }
}

/// The JSON object of one diagnostic.
///
/// Fields: `code`, `severity`, `message`, `file`, `line`, `column` (1-based, of the
/// primary label), `span` {`start`, `end`} (byte offsets), `labels` (each with `file`,
/// `line`, `column`, `span`, `message`, `primary`), `notes`, `help`, `fix`.
/// A diagnostic without labels has `file`, `line`, `column` and `span` null.
pub fn json_value(map: &SourceMap, d: &Diagnostic) -> Value {
    let primary = d.primary_span().map(|s| position(map, s));
    let get = |k: &str| {
        primary
            .as_ref()
            .and_then(|p| p.get(k).cloned())
            .unwrap_or(Value::Null)
    };
    let labels: Vec<Value> = d
        .labels
        .iter()
        .map(|l| {
            let mut v = position(map, l.span);
            if let Value::Object(o) = &mut v {
                o.insert("message".into(), json!(l.message));
                o.insert("primary".into(), json!(l.primary));
            }
            v
        })
        .collect();
    let fix = d.fix.as_ref().map(|f| {
        json!({
            "span": { "start": f.span.start, "end": f.span.end },
            "replacement": f.replacement,
        })
    });
    json!({
        "code": d.code.as_str(),
        "severity": d.severity.as_str(),
        "message": d.message,
        "file": get("file"),
        "line": get("line"),
        "column": get("column"),
        "span": get("span"),
        "labels": labels,
        "notes": d.notes,
        "help": d.help,
        "fix": fix,
    })
}

/// One JSON line (no trailing newline) for a diagnostic.
pub fn json_line(map: &SourceMap, d: &Diagnostic) -> String {
    json_value(map, d).to_string()
}

/// JSON lines for all diagnostics, each ended by `\n`.
pub fn json_lines(map: &SourceMap, diags: &[Diagnostic]) -> String {
    let mut out = String::new();
    for d in diags {
        out.push_str(&json_line(map, d));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Code, Span};

    fn sample() -> (SourceMap, Diagnostic) {
        let mut map = SourceMap::new();
        let f = map.add("p.irl", "PROGRAM p;\nBEGIN\n  x : = 1;\nENDPROGRAM\n");
        let d = Diagnostic::warning(Code("W0001"), "`: =` written with a space")
            .with_primary(Span::new(f, 21, 24), "read as `:=`")
            .with_fix("write `:=`", Span::new(f, 21, 24), ":=");
        (map, d)
    }

    #[test]
    fn human_rendering_has_code_location_and_help() {
        let (map, d) = sample();
        insta::assert_snapshot!(human(&map, &[d], false));
    }

    #[test]
    fn json_has_one_based_line_and_column() {
        let (map, d) = sample();
        let v = json_value(&map, &d);
        assert_eq!(v["code"], "W0001");
        assert_eq!(v["line"], 3);
        assert_eq!(v["column"], 5);
        assert_eq!(v["span"]["start"], 21);
        assert_eq!(v["fix"]["replacement"], ":=");
        assert!(!json_line(&map, &d).contains('\n'));
    }

    #[test]
    fn spans_out_of_range_do_not_panic() {
        let mut map = SourceMap::new();
        let f = map.add("e", "");
        let d = Diagnostic::error(Code("E0000"), "x")
            .with_primary(Span::new(f, 10, 90), "here")
            .with_secondary(Span::new(crate::FileId(7), 0, 1), "nowhere");
        let _ = human(&map, std::slice::from_ref(&d), true);
        let _ = json_line(&map, &d);
    }

    #[test]
    fn summary_counts() {
        let (_, d) = sample();
        assert_eq!(summary(&[d]), "0 errors, 1 warning");
    }
}
