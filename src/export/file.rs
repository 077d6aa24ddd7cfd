//! One output file, written atomically: to a temporary file beside it,
//! then renamed over it, so that the target holds the old file or the new
//! one, whole, at every moment. A file already there is replaced only if it
//! is, whole, an earlier export ([`super::ours`]); anything else is named and
//! left alone.

use super::ExportError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Whether `bytes` is, whole, a file some treestep export wrote.
pub fn is_ours(bytes: &[u8]) -> bool {
    super::ours::export_kind(bytes).is_some()
}

/// Checks that `path` may be written: absent, or a file an earlier export
/// wrote. Called before the work starts, so that a refusal costs nothing.
pub fn check_target(path: &Path) -> Result<(), ExportError> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(ExportError(format!("{}: cannot read it: {e}", path.display()))),
        Ok(m) if m.is_dir() => Err(ExportError(format!(
            "{}: is a folder; give the name of a file to write (lecture.pdf, say)",
            path.display()
        ))),
        Ok(m) if !m.is_file() => Err(ExportError(format!(
            "{}: is not a regular file; choose another --out",
            path.display()
        ))),
        Ok(_) => {
            let old =
                std::fs::read(path).map_err(|e| ExportError(format!("{}: cannot read it: {e}", path.display())))?;
            if is_ours(&old) {
                Ok(())
            } else {
                Err(ExportError(format!(
                    "{}: the file exists and is not, whole, an earlier treestep export (a PDF, GIF, APNG, HTML deck, PowerPoint deck or trace it wrote); move it away or choose another --out",
                    path.display()
                )))
            }
        }
    }
}

fn temp_of(path: &Path, pid: u32) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".into());
    path.with_file_name(format!(".{name}.tmp-{pid}"))
}

/// Removes the temporary files that killed exports to `path` left (those
/// of processes no longer running).
fn sweep(path: &Path) {
    let (Some(parent), Some(name)) = (path.parent(), path.file_name()) else {
        return;
    };
    let parent = if parent.as_os_str().is_empty() {
        Path::new(".")
    } else {
        parent
    };
    let prefix = format!(".{}.tmp-", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = n.strip_prefix(&prefix).and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        let is_file = std::fs::symlink_metadata(e.path()).is_ok_and(|m| m.is_file());
        if pid != std::process::id() && is_file && !super::alive(pid) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Writes `bytes` to `path` atomically (see the module's doc).
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    write_with(path, |f| f.write_all(bytes))
}

/// Writes what `fill` writes to `path` atomically, streamed to the
/// temporary file as it comes (see the module's doc).
pub fn write_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), ExportError> {
    check_target(path)?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| ExportError(format!("{}: cannot create the folder: {e}", parent.display())))?;
    }
    sweep(path);
    let tmp = temp_of(path, std::process::id());
    #[cfg(not(target_arch = "wasm32"))]
    let _cleanup = super::signals::Guard::file(&tmp);
    let done = std::fs::File::create(&tmp)
        .and_then(|mut f| {
            let mut w = std::io::BufWriter::new(&mut f);
            fill(&mut w)?;
            w.flush()?;
            drop(w);
            f.sync_all()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    done.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        ExportError(format!("{}: cannot write it: {e}", path.display()))
    })
}

/// Renames `from` to `dir/{name}{tag}{DATE}` (`slides.kept-20261224T003300Z`),
/// with `-2`, `-3`… if that is taken: a name of its own, which no export
/// overwrites or sweeps. Returns the new path.
pub fn rename_aside(from: &Path, dir: &Path, name: &str, tag: &str) -> std::io::Result<PathBuf> {
    let stamp = super::utc_stamp(std::time::SystemTime::now());
    for n in 1.. {
        let suffix = if n == 1 { String::new() } else { format!("-{n}") };
        let to = dir.join(format!("{name}{tag}{stamp}{suffix}"));
        if std::fs::symlink_metadata(&to).is_err() {
            std::fs::rename(from, &to)?;
            return Ok(to);
        }
    }
    unreachable!("some suffix is free")
}
