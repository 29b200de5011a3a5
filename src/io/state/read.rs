//! Reading a state file: its header (format name and version) first, then the schema, then the
//! checks of [`super::check`]; loading also rebuilds the lattice ([`super::restore`]).

use std::path::Path;

use serde::Deserialize;

use super::check::validate;
use super::restore::restore;
use super::{FORMAT_NAME, MAX_STATE_BYTES, StateFile, VERSION};
use crate::io::diag::{Diagnostic, Format, line_col, parse, read_text};
use crate::model::Lattice;

/// version is reported as such rather than as unknown fields.
#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<u32>,
}

/// Parses state text and checks its schema (format, version, sizes, ranges, internal
/// consistency). Does not rebuild the lattice; see [`restore`].
pub fn parse_state(
    src: &str,
    format: Format,
    file: Option<&Path>,
) -> Result<StateFile, Diagnostic> {
    if format == Format::Toml {
        return Err(Diagnostic::new("state files are JSON or RON, not TOML")
            .in_file(file)
            .expecting("a .json or .ron file written by `qmep state`"));
    }
    let start = src.len() - src.trim_start().len();
    if start == src.len() {
        return Err(Diagnostic::new("the file is empty")
            .in_file(file)
            .expecting("a state file written by `qmep state`"));
    }
    if format == Format::Json && !src[start..].starts_with('{') {
        let (l, c) = line_col(src, start);
        return Err(
            Diagnostic::new("this is not a qmep state file: it does not start with `{`")
                .in_file(file)
                .expecting("a JSON object written by `qmep state`")
                .at(src, l, c),
        );
    }
    // The header check tolerates any other content, so only a readable header is looked at here.
    let header = match format {
        // `version: 2` must read as Some(2) here, as it does in JSON.
        Format::Ron => ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str::<Header>(src)
            .ok(),
        _ => parse::<Header>(format, src, file).ok(),
    };
    if let Some(h) = header {
        check_header(h.format.as_deref(), h.version, file)?;
    }
    let st: StateFile = parse(format, src, file)?;
    check_header(Some(&st.format), Some(st.version), file)?;
    validate(&st).map_err(|e| Diagnostic::new(e.to_string()).in_file(file))?;
    Ok(st)
}

fn check_header(
    format: Option<&str>,
    version: Option<u32>,
    file: Option<&Path>,
) -> Result<(), Diagnostic> {
    match format {
        Some(FORMAT_NAME) => {}
        Some(other) => {
            return Err(Diagnostic::new(format!(
                "this is not a qmep state file (format = \"{other}\")"
            ))
            .in_file(file)
            .expecting(format!("format = \"{FORMAT_NAME}\"")));
        }
        None => {
            return Err(
                Diagnostic::new("this is not a qmep state file (no `format` field)")
                    .in_file(file)
                    .expecting(format!("format = \"{FORMAT_NAME}\"")),
            );
        }
    }
    match version {
        Some(VERSION) => Ok(()),
        Some(v) if v > VERSION => Err(Diagnostic::new(format!(
            "state file version {v} is newer than this qmep reads (version {VERSION}); \
             upgrade qmep or re-export the state"
        ))
        .in_file(file)
        .expecting(format!("version = {VERSION}"))),
        Some(v) => Err(
            Diagnostic::new(format!("unsupported state file version {v}"))
                .in_file(file)
                .expecting(format!("version = {VERSION}")),
        ),
        None => Err(Diagnostic::new("the state file has no `version` field")
            .in_file(file)
            .expecting(format!("version = {VERSION}"))),
    }
}

/// A loaded state: the file's contents and the rebuilt lattice.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// What the file says.
    pub state: StateFile,
    /// The lattice it describes, identical to the one saved (same hash, same stresses).
    pub lattice: Lattice,
}

/// Loads a state from text: parse, validate, rebuild.
pub fn load_str(src: &str, format: Format, file: Option<&Path>) -> Result<Loaded, Diagnostic> {
    let state = parse_state(src, format, file)?;
    let lattice = restore(&state).map_err(|e| Diagnostic::new(e.to_string()).in_file(file))?;
    Ok(Loaded { state, lattice })
}

/// Loads a state file (`.json` or `.ron`; other names are read as JSON if they start with `{`,
/// otherwise as RON).
pub fn load(path: &Path) -> Result<Loaded, Diagnostic> {
    let src = read_text(path, MAX_STATE_BYTES)?;
    let format = Format::from_path(path).unwrap_or_else(|| {
        if src.trim_start().starts_with('{') {
            Format::Json
        } else {
            Format::Ron
        }
    });
    load_str(&src, format, Some(path))
}
