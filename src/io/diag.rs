//! Diagnostics for input files: every RON, TOML or JSON error becomes a [`Diagnostic`] naming the
//! file, line and column, what went wrong, what was expected, and, for a misspelled field or
//! variant, the nearest valid name ("did you mean …").

use std::fmt;
use std::path::Path;

use serde::de::DeserializeOwned;

/// The text formats qmep reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Rusty Object Notation (scenarios).
    Ron,
    /// TOML (configuration).
    Toml,
    /// JSON (state files, data).
    Json,
}

impl Format {
    /// Lower-case name, as in messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::Ron => "RON",
            Format::Toml => "TOML",
            Format::Json => "JSON",
        }
    }

    /// Guesses the format from a file extension (`.ron`, `.toml`, `.json`).
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "ron" => Some(Format::Ron),
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            _ => None,
        }
    }
}

/// One problem with an input, worded for the person who wrote it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file, when the input came from one.
    pub file: Option<Box<Path>>,
    /// 1-based line, when known.
    pub line: Option<u32>,
    /// 1-based column (in characters), when known.
    pub column: Option<u32>,
    /// What went wrong.
    pub message: String,
    /// What would have been accepted, when known.
    pub expected: Option<String>,
    /// The nearest valid name for a misspelled field or variant.
    pub suggestion: Option<String>,
    /// The offending source line, for context.
    pub snippet: Option<Box<str>>,
}

impl Diagnostic {
    /// A diagnostic with only a message (no position).
    pub fn new(message: impl Into<String>) -> Self {
        Diagnostic {
            file: None,
            line: None,
            column: None,
            message: message.into(),
            expected: None,
            suggestion: None,
            snippet: None,
        }
    }

    /// Attaches the file name.
    pub fn in_file(mut self, file: Option<&Path>) -> Self {
        self.file = file.map(Box::from);
        self
    }

    /// Attaches what was expected.
    pub fn expecting(mut self, expected: impl Into<String>) -> Self {
        self.expected = Some(expected.into());
        self
    }

    /// Attaches a position (1-based line and column) and the source line it points at.
    pub fn at(mut self, src: &str, line: usize, column: usize) -> Self {
        if line > 0 {
            self.line = Some(u32::try_from(line).unwrap_or(u32::MAX));
            self.column = (column > 0).then(|| u32::try_from(column).unwrap_or(u32::MAX));
            self.snippet = src
                .lines()
                .nth(line - 1)
                .map(|l| l.chars().take(160).collect::<String>().into_boxed_str());
        }
        self
    }

    /// The `file:line:column` prefix (as much of it as is known).
    pub fn location(&self) -> String {
        let mut s = match &self.file {
            Some(f) => f.display().to_string(),
            None => "<input>".to_string(),
        };
        if let Some(l) = self.line {
            s.push_str(&format!(":{l}"));
            if let Some(c) = self.column {
                s.push_str(&format!(":{c}"));
            }
        }
        s
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location(), self.message)?;
        if let Some(e) = &self.expected {
            write!(f, "\n  expected: {e}")?;
        }
        if let Some(s) = &self.suggestion {
            write!(f, "\n  did you mean `{s}`?")?;
        }
        if let Some(snip) = &self.snippet {
            write!(f, "\n  | {snip}")?;
            if let Some(c) = self.column {
                let pad: String = snip
                    .chars()
                    .take((c as usize).saturating_sub(1))
                    .map(|ch| if ch == '\t' { '\t' } else { ' ' })
                    .collect();
                write!(f, "\n  | {pad}^")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostic {}

/// Edit distance between two strings, in characters: insertions, deletions, substitutions and
/// transpositions of neighbours each count 1 (optimal string alignment), so "sede" is one edit
/// from "seed".
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let w = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * w];
    for (j, v) in d.iter_mut().take(w).enumerate() {
        *v = j;
    }
    for i in 1..=a.len() {
        d[i * w] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[(i - 1) * w + j - 1] + cost)
                .min(d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = v;
        }
    }
    d[a.len() * w + b.len()]
}

/// The candidate nearest to `word` by edit distance (case-insensitive), if it is close enough to
/// be a plausible misspelling: at most a third of the word's length (and at least 1) edits away.
/// Ties go to the earlier candidate.
pub fn did_you_mean<'a, I, S>(word: &str, candidates: I) -> Option<String>
where
    I: IntoIterator<Item = &'a S>,
    S: AsRef<str> + 'a + ?Sized,
{
    let w = word.to_lowercase();
    let limit = (w.chars().count() / 3).max(1);
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let c = c.as_ref();
        let d = edit_distance(&w, &c.to_lowercase());
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c.to_string())
}

/// Reads serde's wording of an unknown field or variant ("unknown field `sise`, expected one of
/// `size`, `kappa`") into (kind, found, candidates).
fn parse_unknown(msg: &str) -> Option<(&'static str, String, Vec<String>)> {
    let (kind, rest) = if let Some(i) = msg.find("unknown field `") {
        ("field", &msg[i + "unknown field `".len()..])
    } else if let Some(i) = msg.find("unknown variant `") {
        ("variant", &msg[i + "unknown variant `".len()..])
    } else {
        return None;
    };
    let end = rest.find('`')?;
    let found = rest[..end].to_string();
    let tail = &rest[end + 1..];
    let candidates = tail
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    Some((kind, found, candidates))
}

/// Fills `expected` and `suggestion` from a serde-style message, splitting "…, expected X" off
/// the message when it is there.
fn with_serde_hints(mut d: Diagnostic) -> Diagnostic {
    if let Some((kind, found, candidates)) = parse_unknown(&d.message) {
        d.suggestion = did_you_mean(&found, &candidates);
        d.message = format!("unknown {kind} `{found}`");
        d.expected = Some(if candidates.is_empty() {
            format!("no {kind}s here")
        } else {
            format!("one of {}", quote_list(&candidates))
        });
        return d;
    }
    if d.expected.is_none()
        && let Some(i) = d.message.find(", expected ")
    {
        let exp = d.message[i + ", expected ".len()..].to_string();
        d.message.truncate(i);
        d.expected = Some(exp);
    }
    d
}

/// "`a`, `b`, `c`".
fn quote_list<S: AsRef<str>>(items: &[S]) -> String {
    items
        .iter()
        .map(|s| format!("`{}`", s.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A number for a message: plain when of ordinary size, in exponent form when huge or tiny
/// (`1e300` rather than three hundred digits).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Converts a byte offset in `src` to a 1-based (line, column in characters).
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let mut off = offset.min(src.len());
    while !src.is_char_boundary(off) {
        off -= 1;
    }
    let before = &src[..off];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A RON error as a diagnostic.
pub fn from_ron(err: &ron::error::SpannedError, file: Option<&Path>, src: &str) -> Diagnostic {
    use ron::error::Error as E;
    let pos = &err.span.start;
    let base = Diagnostic::new(String::new())
        .in_file(file)
        .at(src, pos.line, pos.col);
    let unknown = |kind: &str, found: &str, expected: &[&str], outer: &Option<String>| {
        let within = outer
            .as_ref()
            .map(|o| format!(" in `{o}`"))
            .unwrap_or_default();
        Diagnostic {
            message: format!("unknown {kind} `{found}`{within}"),
            expected: Some(if expected.is_empty() {
                format!("no {kind}s here")
            } else {
                format!("one of {}", quote_list(expected))
            }),
            suggestion: did_you_mean(found, expected),
            ..base.clone()
        }
    };
    match &err.code {
        E::NoSuchStructField {
            expected,
            found,
            outer,
        } => unknown("field", found, expected, outer),
        E::NoSuchEnumVariant {
            expected,
            found,
            outer,
        } => unknown("variant", found, expected, outer),
        E::Eof => Diagnostic {
            message: "the file ends too early (truncated?)".into(),
            ..base
        },
        E::Utf8Error(_) => Diagnostic {
            message: "the file is not UTF-8 text".into(),
            ..base
        },
        other => with_serde_hints(Diagnostic {
            message: format!("not valid {}: {other}", Format::Ron.name()),
            ..base
        }),
    }
}

/// A TOML error as a diagnostic.
pub fn from_toml(err: &toml::de::Error, file: Option<&Path>, src: &str) -> Diagnostic {
    let mut d = Diagnostic::new(err.message().trim().to_string()).in_file(file);
    if let Some(span) = err.span() {
        let (l, c) = line_col(src, span.start);
        d = d.at(src, l, c);
    }
    with_serde_hints(d)
}

/// A JSON error as a diagnostic.
pub fn from_json(err: &serde_json::Error, file: Option<&Path>, src: &str) -> Diagnostic {
    let full = err.to_string();
    let suffix = format!(" at line {} column {}", err.line(), err.column());
    let msg = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    let msg = if err.is_eof() {
        format!("the file ends too early (truncated?): {msg}")
    } else {
        msg
    };
    let d = Diagnostic::new(msg)
        .in_file(file)
        .at(src, err.line(), err.column());
    with_serde_hints(d)
}

/// Parses RON text into `T`, with a diagnostic on failure.
pub fn parse_ron<T: DeserializeOwned>(src: &str, file: Option<&Path>) -> Result<T, Diagnostic> {
    ron::Options::default()
        .from_str(src)
        .map_err(|e| from_ron(&e, file, src))
}

/// Parses TOML text into `T`, with a diagnostic on failure.
pub fn parse_toml<T: DeserializeOwned>(src: &str, file: Option<&Path>) -> Result<T, Diagnostic> {
    toml::from_str(src).map_err(|e| from_toml(&e, file, src))
}

/// Parses JSON text into `T`, with a diagnostic on failure.
pub fn parse_json<T: DeserializeOwned>(src: &str, file: Option<&Path>) -> Result<T, Diagnostic> {
    serde_json::from_str(src).map_err(|e| from_json(&e, file, src))
}

/// Parses `src` in `format`.
pub fn parse<T: DeserializeOwned>(
    format: Format,
    src: &str,
    file: Option<&Path>,
) -> Result<T, Diagnostic> {
    match format {
        Format::Ron => parse_ron(src, file),
        Format::Toml => parse_toml(src, file),
        Format::Json => parse_json(src, file),
    }
}

/// Reads a text file for parsing, refusing (with a diagnostic, never a panic) a missing file, a
/// file larger than `max_bytes`, and binary or non-UTF-8 content (the position of the first bad
/// byte is reported).
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, Diagnostic> {
    let here = || Diagnostic::new(String::new()).in_file(Some(path));
    let meta = std::fs::metadata(path).map_err(|e| Diagnostic {
        message: format!("cannot read the file: {e}"),
        ..here()
    })?;
    if meta.is_dir() {
        return Err(Diagnostic {
            message: "is a directory, not a file".into(),
            ..here()
        });
    }
    if meta.len() > max_bytes {
        return Err(Diagnostic {
            message: format!(
                "the file is {} bytes, over the limit of {max_bytes} bytes",
                meta.len()
            ),
            ..here()
        });
    }
    let bytes = std::fs::read(path).map_err(|e| Diagnostic {
        message: format!("cannot read the file: {e}"),
        ..here()
    })?;
    text_from_bytes(bytes, Some(path))
}

/// Checks that `bytes` are text (UTF-8, no NUL bytes) and returns them as a string.
pub fn text_from_bytes(bytes: Vec<u8>, file: Option<&Path>) -> Result<String, Diagnostic> {
    let binary = |src: &str, at: usize, what: &str| {
        let (l, c) = line_col(src, at);
        Diagnostic::new(format!(
            "{what} at byte {at}: this is binary data, not a text file"
        ))
        .in_file(file)
        .expecting("a UTF-8 text file (RON, TOML or JSON)")
        .at(src, l, c)
    };
    match String::from_utf8(bytes) {
        Ok(s) => match s.find('\0') {
            Some(at) => Err(binary(&s, at, "a NUL byte")),
            None => Ok(s),
        },
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let valid = String::from_utf8_lossy(&e.as_bytes()[..at]).into_owned();
            Err(binary(&valid, at, "an invalid UTF-8 sequence"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Demo {
        size: usize,
        lambda: f64,
        #[serde(default)]
        rule: Option<Rule>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(rename_all = "lowercase")]
    enum Rule {
        Sequential,
        Synchronous,
    }

    #[test]
    fn diagnostic_stays_small() {
        // Small enough to return by value (clippy's result_large_err bound).
        assert!(std::mem::size_of::<Diagnostic>() < 128);
    }

    #[test]
    fn edit_distance_basics() {
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("sise", "size"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("same", "same"), 0);
        assert_eq!(edit_distance("sede", "seed"), 1);
        assert_eq!(edit_distance("jsno", "json"), 1);
    }

    #[test]
    fn suggests_only_plausible_names() {
        let c = ["size", "kappa", "lambda", "eta"];
        assert_eq!(did_you_mean("sise", &c).as_deref(), Some("size"));
        assert_eq!(did_you_mean("Lamda", &c).as_deref(), Some("lambda"));
        assert_eq!(did_you_mean("temperature", &c), None);
    }

    #[test]
    fn ron_unknown_field_has_position_and_suggestion() {
        let src = "(\n  size: 8,\n  lamda: 0.1,\n)";
        let d = parse_ron::<Demo>(src, Some(Path::new("s.ron"))).unwrap_err();
        assert_eq!(d.suggestion.as_deref(), Some("lambda"));
        assert_eq!(d.line, Some(3));
        assert!(d.message.contains("unknown field `lamda`"), "{d}");
        assert!(d.to_string().starts_with("s.ron:3:"), "{d}");
    }

    #[test]
    fn ron_unknown_variant_is_suggested() {
        let src = "(size: 8, lambda: 0.1, rule: Some(sequental))";
        let d = parse_ron::<Demo>(src, None).unwrap_err();
        assert_eq!(d.suggestion.as_deref(), Some("sequential"), "{d}");
    }

    #[test]
    fn toml_unknown_field_and_wrong_type() {
        let src = "size = 8\nlambda = 0.1\nsizee = 3\n";
        let d = parse_toml::<Demo>(src, Some(Path::new("c.toml"))).unwrap_err();
        assert_eq!(d.suggestion.as_deref(), Some("size"), "{d}");
        assert_eq!(d.line, Some(3), "{d}");
        let d = parse_toml::<Demo>("size = \"eight\"\nlambda = 0.1\n", None).unwrap_err();
        assert_eq!(d.line, Some(1), "{d}");
        assert!(d.expected.is_some(), "{d}");
    }

    #[test]
    fn json_truncated_and_unknown() {
        let d = parse_json::<Demo>("{\"size\": 8, \"lambda\"", None).unwrap_err();
        assert!(d.message.contains("truncated"), "{d}");
        let d = parse_json::<Demo>("{\"size\": 8,\n \"lambada\": 0.1}", None).unwrap_err();
        assert_eq!(d.suggestion.as_deref(), Some("lambda"), "{d}");
        assert_eq!(d.line, Some(2));
    }

    #[test]
    fn binary_input_is_refused_with_position() {
        let d = text_from_bytes(b"(size: 8,\n\xff\xfe)".to_vec(), None).unwrap_err();
        assert_eq!(d.line, Some(2));
        assert!(d.message.contains("binary"), "{d}");
        let d = text_from_bytes(b"ab\0cd".to_vec(), None).unwrap_err();
        assert!(d.message.contains("NUL"), "{d}");
    }

    #[test]
    fn line_col_counts_characters() {
        let s = "ab\nçd\nef";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 3), (2, 1));
        assert_eq!(line_col(s, 5), (2, 2));
        assert_eq!(line_col(s, 100), (3, 3));
    }
}
