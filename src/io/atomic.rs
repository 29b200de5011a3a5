//! Saving files so that nothing is lost: write a temporary file next to the target, flush it to
//! disk, then rename it over the target. A crash, a kill or a full disk mid-write leaves the
//! previous file untouched (at worst a stray `.NAME.tmp.*` file stays behind).

use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A save that failed; the previous file (if any) is unchanged.
#[derive(Debug)]
pub struct WriteError {
    /// The file that was being saved.
    pub path: PathBuf,
    /// What was being done when it failed ("creating the temporary file", "writing", …).
    pub stage: &'static str,
    /// The operating system's reason.
    pub source: std::io::Error,
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.stage == "creating the directory" {
            return write!(
                f,
                "could not create the directory {}: {}",
                self.path.display(),
                self.source
            );
        }
        write!(
            f,
            "could not save {}: {} failed: {}; the previous file, if any, is unchanged",
            self.path.display(),
            self.stage,
            self.source
        )
    }
}

impl std::error::Error for WriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// Distinguishes temporary files of concurrent saves within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary file used while saving `path`: hidden, in the same directory (so the rename
/// stays on one file system), unique per process and call, and with the target's extension (for
/// writers that choose the format by it, like plotters' PNG encoder).
fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "qmep".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.tmp.{}.{n}{ext}", std::process::id()))
}

/// The error of one stage of a save.
fn stage_error(path: &Path, stage: &'static str) -> impl FnOnce(std::io::Error) -> WriteError {
    let path = path.to_path_buf();
    move |source| WriteError {
        path,
        stage,
        source,
    }
}

/// Refuses targets that cannot be a file.
fn check_target(path: &Path) -> Result<(), WriteError> {
    let why = if path.file_name().is_none() {
        "the path names no file"
    } else if path.is_dir() {
        "it is a directory"
    } else {
        return Ok(());
    };
    Err(stage_error(path, "checking the file name")(
        std::io::Error::new(std::io::ErrorKind::InvalidInput, why),
    ))
}

/// Puts the finished temporary file in place: rename over the target, then make the rename
/// durable. On failure the temporary file is removed and the target is untouched.
fn put_in_place(tmp: &Path, path: &Path, result: Result<(), WriteError>) -> Result<(), WriteError> {
    let result = result.and_then(|()| {
        fs::rename(tmp, path).map_err(stage_error(path, "renaming the temporary file"))
    });
    if result.is_err() {
        let _ = fs::remove_file(tmp);
        return result;
    }
    sync_parent(path);
    Ok(())
}

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename, fsync of the directory).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Streams the contents of `path` through `fill` (a buffered writer on the temporary file), then
/// puts the file in place atomically. If `fill` fails, the temporary file is removed and the
/// target is not touched.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> Result<(), WriteError>
where
    F: FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
{
    check_target(path)?;
    let tmp = temp_path(path);
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(stage_error(path, "creating the temporary file"))?;
    let result = (|| {
        let mut w = BufWriter::new(file);
        fill(&mut w).map_err(stage_error(path, "writing"))?;
        w.flush().map_err(stage_error(path, "writing"))?;
        let file = w
            .into_inner()
            .map_err(|e| stage_error(path, "writing")(e.into_error()))?;
        file.sync_all()
            .map_err(stage_error(path, "flushing to disk"))
    })();
    put_in_place(&tmp, path, result)
}

/// Lets `produce` write the file itself at a temporary path (same directory, same extension),
/// then flushes it to disk and puts it in place atomically: for writers that want a path rather
/// than a stream (plotters' bitmap backend). If `produce` fails, the temporary file is removed
/// and the target is not touched.
pub fn write_atomic_file<F>(path: &Path, produce: F) -> Result<(), WriteError>
where
    F: FnOnce(&Path) -> std::io::Result<()>,
{
    check_target(path)?;
    let tmp = temp_path(path);
    let result = produce(&tmp)
        .map_err(stage_error(path, "writing"))
        .and_then(|()| {
            File::open(&tmp)
                .and_then(|f| f.sync_all())
                .map_err(stage_error(path, "flushing to disk"))
        });
    put_in_place(&tmp, path, result)
}

/// Makes the rename itself durable (best effort: not every platform can open a directory).
fn sync_parent(path: &Path) {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if let Ok(dir) = File::open(parent) {
        let _ = dir.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_atomic(&p, b"first").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"first");
        write_atomic(&p, b"second, longer").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"second, longer");
        // No temporary file is left behind.
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn failed_fill_keeps_the_previous_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("keep.ron");
        write_atomic(&p, b"old").unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(b"half a new file")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(e.stage, "writing");
        assert!(e.to_string().contains("previous file"), "{e}");
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn missing_directory_is_a_clear_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("no/such/dir/x.json");
        let e = write_atomic(&p, b"x").unwrap_err();
        assert_eq!(e.stage, "creating the temporary file");
        assert!(e.to_string().contains("x.json"), "{e}");
    }

    #[test]
    fn a_directory_is_not_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
        assert!(dir.path().is_dir());
    }

    #[test]
    fn a_file_written_by_path_is_put_in_place_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("plot.png");
        write_atomic_file(&p, |tmp| {
            assert_eq!(tmp.extension().unwrap(), "png", "same extension");
            assert_eq!(tmp.parent(), p.parent(), "same directory");
            fs::write(tmp, b"new")
        })
        .unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"new");
        let e = write_atomic_file(&p, |tmp| {
            fs::write(tmp, b"half")?;
            Err(std::io::Error::other("encoder failed"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("encoder failed"), "{e}");
        assert_eq!(fs::read(&p).unwrap(), b"new");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
