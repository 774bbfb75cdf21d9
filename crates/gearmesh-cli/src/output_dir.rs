//! Results are written into a fresh staging folder beside the target and renamed into place
//! only when complete, so a failing or interrupted run never leaves partial results. An existing
//! target is replaced only if it is an earlier gearmesh result (it holds `summary.json`) or empty;
//! anything else is refused. A run killed before it could clean up leaves its hidden staging
//! folder `.{name}.partial-{pid}`; the next run into the same target removes it.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// A staging folder that becomes the output folder on `commit`, and is removed on drop otherwise.
pub struct Staging {
    target: PathBuf,
    dir: PathBuf,
    committed: bool,
}

fn is_replaceable(dir: &Path) -> Result<bool> {
    let mut entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?;
    Ok(dir.join("summary.json").is_file() || entries.next().is_none())
}

/// Removes staging folders `.{name}.partial-{pid}` left by runs that were killed (their process
/// no longer exists). Where process liveness cannot be checked (no `/proc`), nothing is removed.
fn remove_stale_partials(parent: &Path, name: &str) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let file_name = e.file_name();
        let Some(pid) = file_name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !proc.join(pid.to_string()).exists() {
            std::fs::remove_dir_all(e.path()).ok();
        }
    }
}

impl Staging {
    /// Prepares a staging folder for `target`.
    pub fn new(target: &Path) -> Result<Self> {
        if target.exists() {
            if !target.is_dir() {
                bail!(
                    "output path {} exists and is not a folder",
                    target.display()
                );
            }
            // Never replace the working folder or one of its parents (`--out .`).
            let canonical = target
                .canonicalize()
                .with_context(|| format!("cannot resolve {}", target.display()))?;
            if let Ok(cwd) = std::env::current_dir() {
                if cwd.starts_with(&canonical) {
                    bail!(
                        "output folder {} is the working folder or one of its parents: choose a new folder for --out",
                        target.display()
                    );
                }
            }
            if !is_replaceable(target)? {
                bail!(
                    "output folder {} exists and is not a gearmesh result (no summary.json): refusing to mix results; choose another --out or remove it",
                    target.display()
                );
            }
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
        let name = target.file_name().map_or_else(
            || "gearmesh-out".into(),
            |n| n.to_string_lossy().into_owned(),
        );
        remove_stale_partials(&parent, &name);
        let dir = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).ok();
        }
        std::fs::create_dir(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Self {
            target: target.to_path_buf(),
            dir,
            committed: false,
        })
    }

    /// Creates a file in the staging folder.
    pub fn create(&self, name: &str) -> Result<BufWriter<File>> {
        let path = self.dir.join(name);
        Ok(BufWriter::new(File::create(&path).with_context(|| {
            format!("cannot create {}", path.display())
        })?))
    }

    /// Path of a file in the staging folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Moves the finished results into place.
    pub fn commit(mut self) -> Result<()> {
        if self.target.exists() {
            std::fs::remove_dir_all(&self.target)
                .with_context(|| format!("cannot replace {}", self.target.display()))?;
        }
        std::fs::rename(&self.dir, &self.target)
            .with_context(|| format!("cannot move results into {}", self.target.display()))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            std::fs::remove_dir_all(&self.dir).ok();
        }
    }
}
