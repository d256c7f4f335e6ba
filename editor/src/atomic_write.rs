//! Writing output files so that a reader never sees half of one and no input is overwritten:
//! the bytes go to a temporary file beside the target, are synced, and the temporary file is
//! renamed over the target (a rename within one folder is atomic); on failure the temporary
//! file is removed and the target is left as it was.

use std::io;
use std::path::Path;

/// Writes `bytes` to `path` atomically (temporary file beside it, sync, rename, sync the
/// folder); it lives in the engine, which writes scene files back with it.
pub use walkedit_engine::atomic_write::write_atomically;

/// Fails when `output` is one of `inputs` (the same file by canonical path, when both exist).
pub fn refuse_input(output: &Path, inputs: &[&Path]) -> io::Result<()> {
    let Ok(out) = output.canonicalize() else {
        return Ok(());
    };
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == out) {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!(
                    "{} is an input file; refusing to write over it",
                    output.display()
                ),
            ));
        }
    }
    Ok(())
}

/// [`refuse_input`], then [`write_atomically`].
pub fn write_output(output: &Path, bytes: &[u8], inputs: &[&Path]) -> io::Result<()> {
    refuse_input(output, inputs)?;
    write_atomically(output, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_replace_atomically_leave_no_temporary_and_spare_inputs() {
        let dir = std::env::temp_dir().join(format!("walkedit-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("state.json");
        write_atomically(&out, b"one").unwrap();
        write_atomically(&out, b"two").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(names.len(), 1, "a temporary file was left: {names:?}");

        let input = dir.join("session.json");
        std::fs::write(&input, b"input").unwrap();
        let again = dir.join(".").join("session.json");
        let e = write_output(&again, b"x", &[&out, &input]).unwrap_err();
        assert!(e.to_string().contains("input file"), "{e}");
        assert_eq!(std::fs::read(&input).unwrap(), b"input");
        write_output(&dir.join("new.txt"), b"x", &[&input]).unwrap();
        assert!(write_atomically(Path::new("/"), b"x").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
