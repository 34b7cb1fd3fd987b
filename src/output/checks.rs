//! What [`Output`](super::Output) checks before it writes: that a directory takes new
//! files, which stale temporary files of its own to remove, that a FIFO has a reader, and
//! that no output of a run is another of its outputs or one of its inputs.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// A file as the run sees it: an existing one by device and inode (so two names of one
/// file, links included, are the same), or a new path by its resolved name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Identity {
    File { dev: u64, ino: u64 },
    Path(PathBuf),
}

impl Identity {
    /// The existing file at `path` (links followed), if there is one.
    pub(super) fn of(path: &Path) -> Option<Identity> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            std::fs::metadata(path).ok().map(|m| Identity::File {
                dev: m.dev(),
                ino: m.ino(),
            })
        }
        #[cfg(not(unix))]
        {
            std::fs::canonicalize(path).ok().map(Identity::Path)
        }
    }
}

/// Whether new files can be made in `dir` (the check used to create the temporary file
/// itself, which a kill then left behind).
pub(super) fn writable_directory(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let c = std::ffi::CString::new(dir.as_os_str().as_bytes())
            .map_err(|_| std::io::Error::from(std::io::ErrorKind::InvalidInput))?;
        // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
        if unsafe { libc::access(c.as_ptr(), libc::W_OK | libc::X_OK) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(())
    }
    #[cfg(not(unix))]
    {
        let m = std::fs::metadata(dir)?;
        if m.permissions().readonly() {
            return Err(std::io::Error::from(std::io::ErrorKind::PermissionDenied));
        }
        Ok(())
    }
}

/// Removes `dir`'s temporary files `PREFIX PID.XXXXXX.tmp` (`prefix` = `.NAME.`) whose
/// process has ended: what a SIGKILL or an out-of-memory kill left while writing NAME.
/// Files of a process still running (another senka writing the same name) are kept.
pub(super) fn remove_stale_temporaries(dir: &Path, prefix: &OsStr) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let prefix = prefix.to_string_lossy();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Some(rest) = name
            .strip_prefix(&*prefix)
            .and_then(|r| r.strip_suffix(".tmp"))
        else {
            continue;
        };
        let Some(pid) = rest.split('.').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !process_exists(pid) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

fn process_exists(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return true;
        };
        // SAFETY: signal 0 only asks whether the process exists; nothing is sent.
        let alive = unsafe { libc::kill(pid, 0) } == 0;
        alive || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Opens a character device or FIFO to write to. A FIFO is opened without waiting for a
/// reader: with none the open fails at once (ENXIO, "no reader"); with one the descriptor
/// is put back to blocking writes, so a slow reader slows the writer rather than failing it.
pub(super) fn open_stream(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        use std::os::unix::io::AsRawFd;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
        let file = options.open(path).map_err(|e| {
            if e.raw_os_error() == Some(libc::ENXIO) {
                std::io::Error::new(e.kind(), "a FIFO with no reader (start the reader first)")
            } else {
                e
            }
        })?;
        let fd = file.as_raw_fd();
        // SAFETY: `fd` is open for the lifetime of `file`; F_GETFL/F_SETFL change only its
        // status flags.
        unsafe {
            let flags = libc::fcntl(fd, libc::F_GETFL);
            if flags >= 0 {
                libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK);
            }
        }
        Ok(file)
    }
    #[cfg(not(unix))]
    options.open(path)
}
