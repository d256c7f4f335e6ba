//! Writing a file so that a reader never sees half of it: the bytes go to a temporary file
//! beside the target, are synced, and the temporary file is renamed over the target (a rename
//! within one folder is atomic), then the folder is synced so the rename itself is durable; on
//! failure the temporary file is removed and the target is left as it was.

use std::io::{self, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writes within one process.
static SERIAL: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (temporary file beside it, sync, rename, sync the
/// folder).
///
/// # Errors
/// `path` names no file, or creating, writing, syncing or renaming the temporary file failed
/// (the target is then as it was).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let temp = temp_beside(path)?;
    let written = write_synced(&temp, bytes).and_then(|()| std::fs::rename(&temp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    written?;
    if let Some(dir) = path.parent() {
        sync_folder(dir);
    }
    Ok(())
}

/// A fresh temporary file name in `path`'s folder (`.<name>.<pid>.<n>.tmp`), for writing the
/// new bytes of `path` before renaming them over it.
///
/// # Errors
/// `path` names no file.
pub fn temp_beside(path: &Path) -> io::Result<PathBuf> {
    let file_name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} names no file", path.display()),
        )
    })?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(file_name);
    temp_name.push(format!(
        ".{}.{}.tmp",
        std::process::id(),
        SERIAL.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(path.with_file_name(temp_name))
}

/// Makes the renames done in folder `dir` durable, where the platform allows opening a
/// folder (best effort: a failure is ignored).
pub fn sync_folder(dir: &Path) {
    if dir.as_os_str().is_empty() {
        return;
    }
    if let Ok(dir) = std::fs::File::open(dir) {
        let _ = dir.sync_all();
    }
}

/// Writes `bytes` to `path` directly (creating or truncating it) and syncs it.
///
/// # Errors
/// Creating, writing or syncing failed.
pub fn write_synced(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = std::fs::File::create(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}
