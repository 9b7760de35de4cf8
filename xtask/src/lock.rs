//! One run per output directory: a lock file (`.xtask-lock`, holding the
//! pid) created with `create_new` before a run touches the directory and
//! removed when the run ends (on success, error or cancellation alike).
//! A second run on the same directory fails at once, naming the directory
//! and the pid holding it; a lock left by a process that no longer exists
//! (killed with SIGKILL, say) is taken over with a note.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::XtaskError;

/// Name of the lock file inside an output directory.
pub const LOCK_NAME: &str = ".xtask-lock";

/// A held lock; dropping it removes the lock file.
#[derive(Debug)]
pub struct OutLock {
    path: PathBuf,
}

/// Whether a process with this pid exists. On Linux from `/proc/<pid>`;
/// where there is no `/proc`, every pid counts as alive (the lock is then
/// never taken over silently).
pub fn pid_alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return true;
    }
    proc.join(pid.to_string()).exists()
}

impl OutLock {
    /// Lock `dir` (created if missing) for this process.
    ///
    /// # Errors
    /// [`XtaskError::Locked`] if another live process holds it,
    /// [`XtaskError::OutDir`] if the directory or lock cannot be created.
    pub fn acquire(dir: &Path) -> Result<OutLock, XtaskError> {
        let io = |source: std::io::Error| XtaskError::OutDir {
            path: dir.to_path_buf(),
            message: source.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        let path = dir.join(LOCK_NAME);
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    let lock = OutLock { path };
                    writeln!(f, "{}", std::process::id()).map_err(io)?;
                    return Ok(lock);
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    let pid = text.trim().parse::<u32>().ok();
                    match pid {
                        Some(pid) if pid_alive(pid) => {
                            return Err(XtaskError::Locked {
                                dir: dir.to_path_buf(),
                                pid: Some(pid),
                                lock: path,
                            })
                        }
                        // being written this instant by its creator
                        None if text.is_empty() => {
                            return Err(XtaskError::Locked {
                                dir: dir.to_path_buf(),
                                pid: None,
                                lock: path,
                            })
                        }
                        _ => {
                            eprintln!(
                                "note: taking over the stale lock {} (pid {} no longer runs)",
                                path.display(),
                                text.trim()
                            );
                            let _ = std::fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(io(e)),
            }
        }
        Err(XtaskError::Locked {
            dir: dir.to_path_buf(),
            pid: None,
            lock: path,
        })
    }
}

impl Drop for OutLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Check, without writing anything, that `dir` can be an output directory:
/// it is a directory or can be created as one (no ancestor is a file), and
/// the directory itself (or its nearest existing ancestor) is writable.
///
/// # Errors
/// [`XtaskError::OutDir`] naming the directory and what is wrong.
pub fn check_writable(dir: &Path) -> Result<(), XtaskError> {
    let err = |message: String| XtaskError::OutDir {
        path: dir.to_path_buf(),
        message,
    };
    let mut existing = dir;
    loop {
        match std::fs::metadata(existing) {
            Ok(m) if m.is_dir() => break,
            Ok(_) if existing == dir => return Err(err("is a file, not a directory".into())),
            Ok(_) => {
                return Err(err(format!(
                    "cannot be created: {} is a file",
                    existing.display()
                )))
            }
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
                ) =>
            {
                match existing.parent() {
                    Some(p) => existing = p,
                    None => return Err(err(e.to_string())),
                }
            }
            Err(e) => return Err(err(e.to_string())),
        }
    }
    if !writable(existing) {
        return Err(err(if existing == dir {
            "is not writable".into()
        } else {
            format!("cannot be created: {} is not writable", existing.display())
        }));
    }
    Ok(())
}

#[cfg(unix)]
fn writable(dir: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    extern "C" {
        fn access(path: *const std::ffi::c_char, mode: i32) -> i32;
    }
    const W_OK: i32 = 2;
    const X_OK: i32 = 1;
    let Ok(c) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else {
        return false;
    };
    // SAFETY: `c` is a valid NUL-terminated string for the call's duration.
    unsafe { access(c.as_ptr(), W_OK | X_OK) == 0 }
}

#[cfg(not(unix))]
fn writable(dir: &Path) -> bool {
    std::fs::metadata(dir).is_ok_and(|m| !m.permissions().readonly())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("xtask-lock-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_second_lock_fails_naming_dir_and_pid_and_release_removes_it() {
        let d = scratch("twice");
        let first = OutLock::acquire(&d).unwrap();
        let e = OutLock::acquire(&d).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains(&d.display().to_string()) && msg.contains(&std::process::id().to_string()),
            "{msg}"
        );
        drop(first);
        assert!(!d.join(LOCK_NAME).exists());
        drop(OutLock::acquire(&d).unwrap());
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn a_stale_lock_is_taken_over() {
        let d = scratch("stale");
        std::fs::create_dir_all(&d).unwrap();
        // pid_max on Linux is at most 2^22
        std::fs::write(d.join(LOCK_NAME), "4999999\n").unwrap();
        let lock = OutLock::acquire(&d).expect("stale lock taken over");
        let held = std::fs::read_to_string(d.join(LOCK_NAME)).unwrap();
        assert_eq!(held.trim(), std::process::id().to_string());
        drop(lock);
        std::fs::remove_dir_all(d).unwrap();
    }

    #[test]
    fn an_out_that_is_or_is_under_a_file_is_refused_without_writing() {
        let d = scratch("file");
        std::fs::create_dir_all(&d).unwrap();
        let file = d.join("f.txt");
        std::fs::write(&file, "x").unwrap();
        let msg = check_writable(&file).unwrap_err().to_string();
        assert!(msg.contains("f.txt") && msg.contains("is a file"), "{msg}");
        let msg = check_writable(&file.join("sub/dir"))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("f.txt") && msg.contains("is a file"), "{msg}");
        check_writable(&d.join("new/deeper")).unwrap();
        assert!(!d.join("new").exists(), "the check writes nothing");
        std::fs::remove_dir_all(d).unwrap();
    }
}
