//! Nothing lost: a `qmep state --out FILE` killed (SIGKILL) in the middle of writing leaves the
//! previous FILE intact and loadable.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::common::command;

/// The temporary file of a save in progress, if there is one with some bytes in it.
fn temp_in_progress(dir: &Path) -> Option<u64> {
    std::fs::read_dir(dir).ok()?.flatten().find_map(|e| {
        let name = e.file_name().to_string_lossy().into_owned();
        let len = e.metadata().ok()?.len();
        (name.starts_with(".state.json.tmp.") && len > 0).then_some(len)
    })
}

#[test]
fn kill_mid_save_keeps_the_previous_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("state.json");
    let ok = command()
        .args([
            "state", "--size", "8", "--prep", "fresh", "--seed", "3", "--out",
        ])
        .arg(&target)
        .status()
        .unwrap();
    assert!(ok.success());
    let before = std::fs::read(&target).unwrap();

    // A state big enough that writing it takes a while (tens of MB); if the save still wins the
    // race, try a bigger one.
    let mut killed_mid_write = false;
    for size in ["320", "512"] {
        let mut child = command()
            .args(["state", "--size", size, "--prep", "fresh", "--out"])
            .arg(&target)
            .spawn()
            .unwrap();
        let start = Instant::now();
        let mut seen = None;
        while start.elapsed() < Duration::from_secs(120) {
            if let Some(len) = temp_in_progress(dir.path()) {
                seen = Some(len);
                break;
            }
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        child.kill().ok();
        let status = child.wait().unwrap();
        if seen.is_some() && !status.success() {
            killed_mid_write = true;
            break;
        }
        // The save finished first: put the small file back and try again.
        std::fs::write(&target, &before).unwrap();
    }
    assert!(
        killed_mid_write,
        "never caught the save in the middle of writing"
    );
    assert_eq!(
        std::fs::read(&target).unwrap(),
        before,
        "previous file changed"
    );
    let loaded = qmep::io::state::load(&target).unwrap();
    assert_eq!(loaded.state.params.size, 8);
    assert_eq!(loaded.state.seed, 3);
}
