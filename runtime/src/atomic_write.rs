//! Writing a file so that a crash never leaves it half written: the bytes go to a temporary
//! file beside it, are flushed to disk, and the temporary file is renamed over the target in
//! one step. Readers see the old file or the new one, never a mix. Used by `save-facts` and
//! by every policy or checkpoint file training writes.
//!
//! Only a regular file is replaced so. A device, FIFO or socket (`(save-facts "/dev/null")`)
//! is written in place, as CLIPS writes it: renaming over it would put a regular file where
//! the device was. A symbolic link stays a link: the file it names is replaced.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Replaces `path` with `bytes` atomically (on the same file system, as `rename` is); see
/// the module's notes for what is not a regular file.
pub fn write_atomically(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    let path = path.as_ref();
    let link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match fs::metadata(path) {
        Ok(m) if m.is_file() && link => replace(&fs::canonicalize(path)?, bytes),
        Ok(m) if m.is_file() || m.is_dir() => replace(path, bytes),
        // A device, FIFO or socket.
        Ok(_) => write_in_place(path, bytes),
        // A link to nothing yet: creating the file follows it.
        Err(_) if link => write_in_place(path, bytes),
        Err(_) => replace(path, bytes),
    }
}

fn write_in_place(path: &Path, bytes: &[u8]) -> io::Result<()> {
    File::create(path)?.write_all(bytes)
}

/// The bytes to a temporary file beside `path`, renamed over it.
fn replace(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let temporary = temporary_beside(path);
    let written = (|| {
        let mut file = File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()
    })();
    if let Err(e) = written.and_then(|_| fs::rename(&temporary, path)) {
        let _ = fs::remove_file(&temporary);
        return Err(e);
    }
    Ok(())
}

/// `dir/.name.tmp-PID` next to `path`, so that the rename stays on one file system.
fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = format!(".{name}.tmp-{}", std::process::id());
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(temporary),
        _ => PathBuf::from(temporary),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("clipsx-atomic-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn replaces_the_file_and_leaves_no_temporary() {
        let dir = scratch("replace");
        let target = dir.join("facts.txt");
        fs::write(&target, "old").unwrap();
        write_atomically(&target, b"new contents").unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new contents");
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["facts.txt"]);
    }

    #[test]
    fn a_failed_write_keeps_the_old_file() {
        let dir = scratch("fail");
        // The target is a directory: the rename fails, the old contents stay, nothing is left over.
        let target = dir.join("busy");
        fs::create_dir_all(target.join("inside")).unwrap();
        assert!(write_atomically(&target, b"x").is_err());
        assert!(target.join("inside").is_dir());
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
    }

    /// A special file is never renamed over (a socket here: unlike `/dev/null`, a failure of
    /// this test cannot damage the machine). Writing to a socket fails, and the socket stays.
    #[cfg(unix)]
    #[test]
    fn a_special_file_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = scratch("special");
        let socket = dir.join("sock");
        let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
        assert!(write_atomically(&socket, b"x").is_err());
        assert!(fs::symlink_metadata(&socket)
            .unwrap()
            .file_type()
            .is_socket());
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "no temporary left");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_stays_a_link_to_the_replaced_file() {
        let dir = scratch("link");
        let target = dir.join("real.txt");
        fs::write(&target, "old").unwrap();
        let link = dir.join("link.txt");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        // A link to a file not made yet: the file is made where it points.
        let dangling = dir.join("dangling.txt");
        std::os::unix::fs::symlink(dir.join("later.txt"), &dangling).unwrap();
        write_atomically(&dangling, b"made").unwrap();
        assert_eq!(fs::read_to_string(dir.join("later.txt")).unwrap(), "made");
        assert!(fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink());
    }

    #[test]
    fn a_missing_folder_is_an_error() {
        let dir = scratch("missing");
        assert!(write_atomically(dir.join("no/such/file"), b"x").is_err());
    }
}
