//! Writers for results: long-format CSV panels with a PNG plot each and JSON summaries, all saved
//! atomically through [`crate::io::atomic`], and the figure definitions of the paper
//! ([`figures`]).

pub mod calibration;
pub mod figures;
pub mod live;
pub mod plot;
pub mod run;
pub mod shards;

use std::fs;
use std::path::Path;

use serde::Serialize;

pub use plot::{Panel, Series};

pub use crate::io::{WriteError, write_atomic};

/// An encoding failure of `path`'s contents, as a save error.
fn encoding(path: &Path, e: impl std::fmt::Display) -> WriteError {
    WriteError {
        path: path.to_path_buf(),
        stage: "encoding",
        source: std::io::Error::other(e.to_string()),
    }
}

/// Writes a value as pretty JSON, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), WriteError> {
    let txt = serde_json::to_string_pretty(value).map_err(|e| encoding(path, e))?;
    write_atomic(path, txt.as_bytes())
}

/// Writes a CSV with a header and rows of numbers/strings, atomically.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<(), WriteError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(|e| encoding(path, e))?;
    for r in rows {
        w.write_record(r).map_err(|e| encoding(path, e))?;
    }
    let bytes = w.into_inner().map_err(|e| encoding(path, e))?;
    write_atomic(path, &bytes)
}

/// Creates `dir` (and parents) if needed.
pub fn ensure_dir(dir: &Path) -> Result<(), WriteError> {
    fs::create_dir_all(dir).map_err(|source| WriteError {
        path: dir.to_path_buf(),
        stage: "creating the directory",
        source,
    })
}

/// Writes a panel as `NAME.csv` (long format: series, x, y, err) and `NAME.png`.
pub fn write_panel(dir: &Path, panel: &Panel) -> Result<(), WriteError> {
    let mut rows = Vec::new();
    for s in &panel.series {
        for (k, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
            let e = s.err.as_ref().map(|e| e[k]).unwrap_or(f64::NAN);
            rows.push(vec![s.name.clone(), fmt(x), fmt(y), fmt(e)]);
        }
    }
    let csv = dir.join(format!("{}.csv", panel.name));
    write_csv(
        &csv,
        &["series", &panel.xlabel, &panel.ylabel, "err"],
        &rows,
    )?;
    let png = dir.join(format!("{}.png", panel.name));
    plot::draw_png(&png, panel)
}

/// A number as CSV text ("" for NaN).
pub fn fmt(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_temp_file() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.json");
        write_json(&p, &vec![1, 2, 3]).unwrap();
        assert_eq!(
            fs::read_to_string(&p).unwrap().replace([' ', '\n'], ""),
            "[1,2,3]"
        );
        let names: Vec<_> = fs::read_dir(d.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn panel_writes_csv_and_png() {
        let d = tempfile::tempdir().unwrap();
        let panel = Panel {
            name: "p".into(),
            title: "test".into(),
            xlabel: "x".into(),
            ylabel: "y".into(),
            series: vec![Series::line("a", vec![0.0, 1.0], vec![1.0, 2.0])],
            log_y: false,
            ..Default::default()
        };
        write_panel(d.path(), &panel).unwrap();
        let csv = fs::read_to_string(d.path().join("p.csv")).unwrap();
        assert!(csv.starts_with("series,x,y,err\na,0,1,"), "{csv}");
        let png = fs::read(d.path().join("p.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn unwritable_path_is_a_clear_error() {
        let e = write_atomic(Path::new("/nonexistent-dir/x.json"), b"1").unwrap_err();
        assert!(e.to_string().contains("/nonexistent-dir"), "{e}");
    }
}
