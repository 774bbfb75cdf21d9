//! Output folders that never lose a user's file (the rules are listed in `docs/input.md`,
//! "Output folders").
//!
//! * Results are written into a fresh hidden staging folder `.{name}.partial-{pid}-{nanos}`
//!   beside the target and moved into place only when complete, so a failing or interrupted run
//!   never leaves partial results.
//! * Every result folder holds a manifest [`MANIFEST`] listing each file gearmesh wrote there
//!   (name and size). An existing target is replaced only when it holds exactly what its manifest
//!   lists (or nothing); anything else — a foreign file, a sub-folder, a link, a changed size, no
//!   manifest — is refused before anything is touched ([`OutputError::Refused`], exit 2).
//! * The target is examined again right before the final rename; a folder that appeared, or an
//!   earlier result that changed, during the run is left alone and the new result discarded.
//! * Replacing: the old and the new result exchange places in one step (`renameat2` with
//!   `RENAME_EXCHANGE` on Linux), so a kill at any instant leaves one complete result at the
//!   target; the swapped-out folder is checked again (a file a user wrote into it during the run
//!   makes the two swap back and the new result is discarded), then its listed files are removed
//!   one by one (never a recursive delete of a folder gearmesh did not create). Where the kernel
//!   or the file system has no exchange, the old result is renamed aside and the new one renamed
//!   in (renamed back if the move fails).
//! * Leftovers of a run killed while replacing (an old result `.{name}.old-…`, a finished new one
//!   `.{name}.partial-…` with its manifest) are found by the next run into the same target under
//!   its lock: an old result is restored when the target is missing, and what is no longer needed
//!   is removed file by file; each step is reported ([`Staging::notes`]).
//! * Links are never followed when writing: a target that is a symbolic link is refused, files
//!   are created with `create_new` (O_EXCL) inside the staging folder gearmesh just created.
//! * A lock file [`lock_path`] `.{name}.gearmesh-lock` beside the target, held with an advisory
//!   kernel lock (`flock`, released when its process dies), names the run holding it ([`Owner`]:
//!   pid, host, boot id, PID namespace, process start time); a second run into the same target is
//!   refused with that name ([`OutputError::Busy`]).
//! * SIGINT, SIGTERM and SIGHUP remove the staging folder and the lock ([`install_signal_cleanup`]).
//! * Staging folders are removed file by file (regular files only) and then with `rmdir`, never
//!   recursively; a sub-folder is entered only when it holds the mark [`SUBFOLDER_MARK`] that
//!   [`Staging::sub_folder`] put there.
//! * A result may hold sub-folders (a gear unit's stages, `stage1/`, …): the manifest lists their
//!   files as `stage1/mesh.csv`, and a sub-folder counts as gearmesh's only when every entry in
//!   it is a listed file, exactly as the folder itself.
//! * A staging folder or lock left by a run that was killed (SIGKILL, power loss) is removed by
//!   the next run only when its owner record shows the same host, boot and PID namespace and its
//!   process is gone (pid absent, or reused by a process with another start time); folders of
//!   runs on other hosts or in other PID namespaces are never touched.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

/// The manifest written into every result folder: the files gearmesh wrote there.
pub const MANIFEST: &str = ".gearmesh-manifest.json";
/// The owner record inside a staging folder (removed before the folder is moved into place).
pub const OWNER: &str = ".gearmesh-owner.json";
/// The mark inside a sub-folder of a staging folder, made by [`Staging::sub_folder`] and listed
/// in the manifest like the results: only marked sub-folders are emptied on a failure.
pub const SUBFOLDER_MARK: &str = ".gearmesh-subfolder";

/// Why an output folder cannot be used.
#[derive(Debug)]
pub enum OutputError {
    /// The target holds something gearmesh did not write (or is a link, a file, the working
    /// folder): refused, nothing touched. Exit code 2.
    Refused(String),
    /// Another run holds the lock on the target. Exit code 1 (try again when it has finished).
    Busy(String),
    /// An I/O failure, with context. Exit code 1.
    Io(anyhow::Error),
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Refused(m) | Self::Busy(m) => f.write_str(m),
            Self::Io(e) => write!(f, "{e:#}"),
        }
    }
}

impl std::error::Error for OutputError {}

fn io(e: std::io::Error, what: impl std::fmt::Display) -> OutputError {
    OutputError::Io(anyhow::Error::new(e).context(what.to_string()))
}

/// One file of a manifest.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// File name inside the folder: a plain name, or `sub/name` for a file of a sub-folder.
    pub name: String,
    /// Size in bytes when written.
    pub bytes: u64,
}

/// The manifest of a result folder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// The command that wrote the folder (`gearmesh run`, `gearmesh check --tooth-outline`).
    pub written_by: String,
    /// The gearmesh version that wrote it.
    pub gearmesh_version: String,
    /// Every file written, sorted by name.
    pub files: Vec<ManifestEntry>,
}

/// Who holds a lock or a staging folder: enough to tell, on a shared disk, whether that run is
/// still alive (same host, same boot, same PID namespace, same process start time).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Owner {
    /// Process id (in `pid_namespace`).
    pub pid: u32,
    /// Host name.
    pub host: String,
    /// Linux boot id (`/proc/sys/kernel/random/boot_id`); "" where unknown.
    pub boot_id: String,
    /// PID namespace (`readlink /proc/self/ns/pid`); "" where unknown.
    pub pid_namespace: String,
    /// Process start time in clock ticks after boot (`/proc/PID/stat` field 22); 0 where unknown.
    pub process_start_ticks: u64,
    /// When the run started (UTC, ISO 8601).
    pub started_utc: String,
    /// The command (`gearmesh run`, …).
    pub command: String,
}

/// Whether the process named by an [`Owner`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Liveness {
    /// It runs (or is this process).
    Alive,
    /// It is gone: same host, boot and PID namespace, and its pid is absent or belongs to a
    /// process with another start time.
    Dead,
    /// It cannot be told (another host, boot or PID namespace, or no `/proc`): treated as alive.
    Unknown,
}

fn read_trimmed(path: &str) -> String {
    std::fs::read_to_string(path)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// Start time (clock ticks after boot) of process `pid` from `/proc/PID/stat` field 22.
fn start_ticks(pid: &str) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Field 2 (comm) is in parentheses and may hold spaces: count from the last ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(19)?.parse().ok()
}

/// A UTC time as ISO 8601 (`2026-12-15T14:23:12Z`), from seconds after the Unix epoch (civil
/// date by H. Hinnant's `civil_from_days`).
pub fn utc_iso8601(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

fn now_secs() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

fn nanos() -> u128 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos())
}

impl Owner {
    /// This process.
    pub fn current(command: &str) -> Self {
        let host = [
            read_trimmed("/proc/sys/kernel/hostname"),
            read_trimmed("/etc/hostname"),
            std::env::var("HOSTNAME").unwrap_or_default(),
        ]
        .into_iter()
        .find(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into());
        Self {
            pid: std::process::id(),
            host,
            boot_id: read_trimmed("/proc/sys/kernel/random/boot_id"),
            pid_namespace: std::fs::read_link("/proc/self/ns/pid")
                .map(|p| p.to_string_lossy().into_owned())
                .unwrap_or_default(),
            process_start_ticks: start_ticks("self").unwrap_or(0),
            started_utc: utc_iso8601(now_secs()),
            command: command.into(),
        }
    }

    /// Whether this owner's process runs, seen from `here` (normally [`Owner::current`]).
    pub fn liveness_from(&self, here: &Owner) -> Liveness {
        let same_machine = !here.boot_id.is_empty()
            && !here.pid_namespace.is_empty()
            && self.host == here.host
            && self.boot_id == here.boot_id
            && self.pid_namespace == here.pid_namespace;
        if !same_machine {
            return Liveness::Unknown;
        }
        if self.pid == here.pid {
            return if self.process_start_ticks == here.process_start_ticks {
                Liveness::Alive
            } else {
                Liveness::Dead
            };
        }
        match start_ticks(&self.pid.to_string()) {
            None if !Path::new(&format!("/proc/{}", self.pid)).exists() => Liveness::Dead,
            None => Liveness::Unknown,
            Some(t) if t == self.process_start_ticks => Liveness::Alive,
            Some(_) => Liveness::Dead,
        }
    }

    fn describe(&self) -> String {
        format!(
            "`{}` (pid {} on host {}, started {})",
            self.command, self.pid, self.host, self.started_utc
        )
    }
}

/// The lock file of `target`: `.{name}.gearmesh-lock` in the same parent folder.
pub fn lock_path(target: &Path) -> PathBuf {
    let (parent, name) = parent_and_name(target);
    parent.join(format!(".{name}.gearmesh-lock"))
}

fn parent_and_name(target: &Path) -> (PathBuf, String) {
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target.file_name().map_or_else(
        || "gearmesh-out".into(),
        |n| n.to_string_lossy().into_owned(),
    );
    (parent, name)
}

/// A held lock file: an advisory kernel lock (`flock`) on `.{name}.gearmesh-lock`, whose
/// content names the holder. The kernel lock decides who holds it (it dies with its process, so
/// a takeover can never remove a live run's lock); the record only names the holder in the
/// refusal and tells a file left by a killed run from one of another host. Removed on drop
/// (only while it still names this run), before the kernel lock is released.
#[derive(Debug)]
struct LockFile {
    path: PathBuf,
    owner: Owner,
    _file: File,
}

/// Opens the lock file, creating it if absent, never through a link at its path (a created file
/// is `create_new`; an existing one is opened with `O_NOFOLLOW` on Unix, and is written only
/// after [`names_this_file`] holds).
fn open_lock(path: &Path) -> std::io::Result<File> {
    match OpenOptions::new()
        .read(true)
        .write(true)
        .create_new(true)
        .open(path)
    {
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            let mut existing = OpenOptions::new();
            existing.read(true).write(true);
            #[cfg(unix)]
            {
                use std::os::unix::fs::OpenOptionsExt;
                existing.custom_flags(libc::O_NOFOLLOW);
            }
            existing.open(path)
        }
        other => other,
    }
}

/// The refusal of a lock path that is not a regular file (a link, a folder, …).
fn not_a_lock_file(path: &Path, target: &Path) -> OutputError {
    OutputError::Refused(format!(
        "the lock path {} of output folder {} is not a regular file (a link or a folder): it was left untouched; remove it",
        path.display(),
        target.display()
    ))
}

/// The refusal of a target whose lock another run holds, naming it when its record can be read.
fn busy(path: &Path, target: &Path, holder: Option<Owner>) -> OutputError {
    match holder {
        Some(h) => OutputError::Busy(format!(
            "output folder {} is in use by {}, which holds the lock file {}: wait for that run to finish (if it is gone, remove the lock file)",
            target.display(),
            h.describe(),
            path.display()
        )),
        None => OutputError::Busy(format!(
            "output folder {} is locked: the lock file {} exists but names no run (a run is starting, or the file was damaged); if no gearmesh run writes to {}, remove the lock file",
            target.display(),
            path.display(),
            target.display()
        )),
    }
}

/// Whether `path` still names the regular file open as `file` (not removed, replaced or a link).
fn names_this_file(file: &File, path: &Path) -> bool {
    let Ok(at_path) = std::fs::symlink_metadata(path) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        file.metadata()
            .is_ok_and(|m| m.dev() == at_path.dev() && m.ino() == at_path.ino())
            && at_path.is_file()
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        at_path.is_file()
    }
}

fn read_holder(file: &mut File) -> (String, Option<Owner>) {
    let mut text = String::new();
    file.seek(std::io::SeekFrom::Start(0))
        .and_then(|_| file.read_to_string(&mut text))
        .ok();
    let holder = serde_json::from_str::<Owner>(&text).ok();
    (text, holder)
}

impl LockFile {
    fn acquire(path: &Path, target: &Path, owner: &Owner) -> Result<Self, OutputError> {
        for _ in 0..8 {
            let mut file = match open_lock(path) {
                Ok(f) => f,
                // Removed between the exclusive create and the open: try again.
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                // O_NOFOLLOW met a link.
                #[cfg(unix)]
                Err(e) if e.raw_os_error() == Some(libc::ELOOP) => {
                    return Err(not_a_lock_file(path, target))
                }
                Err(e) => return Err(io(e, format!("cannot create {}", path.display()))),
            };
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    return Err(busy(path, target, read_holder(&mut file).1))
                }
                Err(std::fs::TryLockError::Error(e)) => {
                    return Err(io(e, format!("cannot lock {}", path.display())))
                }
            }
            // Locked after its holder removed it (or it was replaced): that file is no lock.
            if !names_this_file(&file, path) {
                if std::fs::symlink_metadata(path).is_ok_and(|m| !m.is_file()) {
                    return Err(not_a_lock_file(path, target));
                }
                continue;
            }
            let (text, holder) = read_holder(&mut file);
            match holder {
                // Just created (ours or by a run that has not locked it yet: that run will find
                // it locked), or left by a run that was killed on this machine: take it over.
                None if text.trim().is_empty() => {}
                Some(h) if h.liveness_from(owner) == Liveness::Dead => {}
                // Another host's, a damaged record, or a live run that does not lock: refused.
                other => return Err(busy(path, target, other)),
            }
            let record = serde_json::to_string_pretty(owner).unwrap_or_default();
            file.set_len(0)
                .and_then(|()| file.seek(std::io::SeekFrom::Start(0)))
                .and_then(|_| file.write_all(record.as_bytes()))
                .and_then(|()| file.sync_all())
                .map_err(|e| io(e, format!("cannot write {}", path.display())))?;
            return Ok(Self {
                path: path.to_path_buf(),
                owner: owner.clone(),
                _file: file,
            });
        }
        Err(OutputError::Busy(format!(
            "output folder {} is contended: the lock file {} keeps reappearing",
            target.display(),
            path.display()
        )))
    }
}

impl Drop for LockFile {
    fn drop(&mut self) {
        release_lock(&self.path, &self.owner);
    }
}

fn release_lock(path: &Path, owner: &Owner) {
    let ours = std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str::<Owner>(&t).ok())
        .is_some_and(|h| &h == owner);
    if ours {
        std::fs::remove_file(path).ok();
    }
}

/// What is at the output path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Existing {
    /// Nothing.
    Nothing,
    /// An empty folder.
    Empty,
    /// An earlier gearmesh result holding exactly what its manifest lists.
    Result(Manifest),
}

/// Most entries named in a refusal message.
const LISTED_ENTRIES: usize = 5;

/// Examines `target` without changing anything: nothing, an empty folder, an earlier result
/// that matches its manifest exactly, or a refusal naming what does not match.
fn classify(target: &Path) -> Result<Existing, OutputError> {
    classify_for(target, "--out")
}

/// [`classify`] with the refusals naming the option that gave the folder (`--out`,
/// `--tooth-outline`).
fn classify_for(target: &Path, flag: &str) -> Result<Existing, OutputError> {
    let meta = match std::fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Existing::Nothing),
        Err(e) => return Err(io(e, format!("cannot examine {}", target.display()))),
    };
    let t = target.display();
    if meta.file_type().is_symlink() {
        let to = std::fs::read_link(target)
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        return Err(OutputError::Refused(format!(
            "output path {t} is a symbolic link (to {to}): gearmesh never writes through links; give the folder itself (e.g. {flag} {to}/NAME or the resolved path)"
        )));
    }
    if !meta.is_dir() {
        return Err(OutputError::Refused(format!(
            "output path {t} exists and is not a folder: choose another {flag}"
        )));
    }
    // Never replace the working folder or one of its parents (`--out .`).
    if let (Ok(canonical), Ok(cwd)) = (target.canonicalize(), std::env::current_dir()) {
        if cwd.starts_with(&canonical) {
            return Err(OutputError::Refused(format!(
                "output folder {t} is the working folder or one of its parents: choose a new folder for {flag}"
            )));
        }
    }
    let mut entries = list_entries(target, "")?;
    if entries.is_empty() {
        return Ok(Existing::Empty);
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    let refuse = |why: String| {
        OutputError::Refused(format!(
            "output folder {t} exists and is not exactly an earlier gearmesh result ({why}): refusing to touch it; choose another {flag}, or move its files away yourself"
        ))
    };
    let manifest = entries
        .iter()
        .find(|(n, m)| n == MANIFEST && m.is_file())
        .and_then(|_| std::fs::read_to_string(target.join(MANIFEST)).ok())
        .and_then(|text| serde_json::from_str::<Manifest>(&text).ok());
    let Some(manifest) = manifest else {
        let names: Vec<&str> = entries
            .iter()
            .take(LISTED_ENTRIES)
            .map(|(n, _)| n.as_str())
            .collect();
        return Err(refuse(format!(
            "no readable {MANIFEST}; it holds {}{}",
            names.join(", "),
            if entries.len() > LISTED_ENTRIES {
                ", …"
            } else {
                ""
            }
        )));
    };
    entries = expand_listed_folders(target, entries, &manifest)?;
    let mut problems = Vec::new();
    for (name, m) in &entries {
        if name == MANIFEST {
            continue;
        }
        match manifest.files.iter().find(|f| &f.name == name) {
            None => problems.push(format!("{name} is not listed in its manifest")),
            Some(_) if !m.is_file() => problems.push(format!(
                "{name} is a {}, not the file gearmesh wrote",
                if m.is_dir() {
                    "folder"
                } else if m.file_type().is_symlink() {
                    "link"
                } else {
                    "special file"
                }
            )),
            Some(f) if f.bytes != m.len() => problems.push(format!(
                "{name} has changed ({} bytes, {} when written)",
                m.len(),
                f.bytes
            )),
            Some(_) => {}
        }
    }
    for f in &manifest.files {
        if !entries.iter().any(|(n, _)| n == &f.name) {
            problems.push(format!("{} is missing", f.name));
        }
    }
    if problems.is_empty() {
        Ok(Existing::Result(manifest))
    } else {
        let more = problems.len() > LISTED_ENTRIES;
        problems.truncate(LISTED_ENTRIES);
        Err(refuse(format!(
            "{}{}",
            problems.join("; "),
            if more { "; …" } else { "" }
        )))
    }
}

/// The entries of `dir` (named `prefix` + name), without following links.
fn list_entries(dir: &Path, prefix: &str) -> Result<Vec<(String, std::fs::Metadata)>, OutputError> {
    let t = dir.display();
    let mut entries = Vec::new();
    for e in std::fs::read_dir(dir).map_err(|e| io(e, format!("cannot read {t}")))? {
        let e = e.map_err(|e| io(e, format!("cannot read {t}")))?;
        let m = std::fs::symlink_metadata(e.path())
            .map_err(|err| io(err, format!("cannot examine {}", e.path().display())))?;
        entries.push((format!("{prefix}{}", e.file_name().to_string_lossy()), m));
    }
    Ok(entries)
}

/// Replaces every real sub-folder whose files the manifest lists (`sub/…`) by its entries, so
/// that they are checked like the folder's own; other sub-folders stay as entries (refused).
fn expand_listed_folders(
    target: &Path,
    entries: Vec<(String, std::fs::Metadata)>,
    manifest: &Manifest,
) -> Result<Vec<(String, std::fs::Metadata)>, OutputError> {
    let mut out = Vec::new();
    let mut todo = entries;
    while let Some((name, m)) = todo.pop() {
        let prefix = format!("{name}/");
        if m.is_dir() && manifest.files.iter().any(|f| f.name.starts_with(&prefix)) {
            todo.extend(list_entries(&target.join(&name), &prefix)?);
        } else {
            out.push((name, m));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}

/// True for a manifest name: plain names joined by `/`.
fn is_listed_name(name: &str) -> bool {
    name.split('/').all(is_plain_name)
}

/// Removes the files a manifest lists, the manifest, the sub-folders they were in (with `rmdir`,
/// deepest first), then the folder itself (non-recursively): anything else inside stays, and so
/// does the folder. Returns a warning if the folder stays.
fn remove_listed(dir: &Path, manifest: &Manifest) -> Option<String> {
    let mut folders: Vec<&str> = Vec::new();
    for f in &manifest.files {
        if is_listed_name(&f.name) {
            let p = dir.join(&f.name);
            if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
                std::fs::remove_file(&p).ok();
            }
            let mut name = f.name.as_str();
            while let Some((parent, _)) = name.rsplit_once('/') {
                folders.push(parent);
                name = parent;
            }
        }
    }
    folders.sort_by_key(|f| std::cmp::Reverse(f.matches('/').count()));
    folders.dedup();
    for f in folders {
        std::fs::remove_dir(dir.join(f)).ok();
    }
    std::fs::remove_file(dir.join(MANIFEST)).ok();
    match std::fs::remove_dir(dir) {
        Ok(()) => None,
        Err(e) => Some(format!(
            "the replaced result was moved to {} and could not be removed completely ({e}); what is left there was not written by gearmesh",
            dir.display()
        )),
    }
}

#[cfg(test)]
thread_local! {
    /// Test hook: make the move of the new result into place fail (after the old one was moved
    /// aside), to test that the old result is restored.
    static FAIL_MOVE_IN: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    /// Test hook: behave as a file system without `RENAME_EXCHANGE`.
    static NO_EXCHANGE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The final rename of the staging folder onto the target.
fn move_in(from: &Path, to: &Path) -> std::io::Result<()> {
    #[cfg(test)]
    if FAIL_MOVE_IN.with(std::cell::Cell::get) {
        return Err(std::io::Error::other("injected failure"));
    }
    std::fs::rename(from, to)
}

/// Removes a staging folder gearmesh created: its regular files, the sub-folders that hold the
/// mark of [`Staging::sub_folder`] (in the same way), then the folder itself with `rmdir`.
/// Anything else found inside (an unmarked sub-folder, a link someone put there) is not
/// removed, and so the folder stays.
fn remove_staging(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let Ok(m) = std::fs::symlink_metadata(e.path()) else {
                continue;
            };
            if m.is_file() {
                std::fs::remove_file(e.path()).ok();
            } else if m.is_dir()
                && std::fs::symlink_metadata(e.path().join(SUBFOLDER_MARK))
                    .is_ok_and(|m| m.is_file())
            {
                remove_staging(&e.path());
            }
        }
    }
    std::fs::remove_dir(dir).ok();
}

fn is_plain_name(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\'])
}

/// Staging folders (and their locks) that the signal handler removes.
struct Active {
    id: u128,
    dir: PathBuf,
    lock: PathBuf,
    owner: Owner,
}

static ACTIVE: Mutex<Vec<Active>> = Mutex::new(Vec::new());

fn active() -> std::sync::MutexGuard<'static, Vec<Active>> {
    ACTIVE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A folder of a staging folder (the staging folder itself, [`Staging::root`], or a marked
/// sub-folder, [`Staging::sub_folder`]): where a result's files are created.
#[derive(Debug, Clone)]
pub struct Folder {
    dir: PathBuf,
}

impl Folder {
    /// Creates a new file in the folder (never opening an existing file or a link).
    pub fn create(&self, name: &str) -> anyhow::Result<BufWriter<File>> {
        anyhow::ensure!(is_plain_name(name), "invalid output file name {name:?}");
        let path = self.dir.join(name);
        let f = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| {
                anyhow::Error::new(e).context(format!("cannot create {}", path.display()))
            })?;
        Ok(BufWriter::new(f))
    }

    /// Path of a file in the folder (for writers that take a path, such as the figures).
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}

trait PathContext<T> {
    fn with_context_path(self, p: &Path) -> anyhow::Result<T>;
}

impl<T> PathContext<T> for std::io::Result<T> {
    fn with_context_path(self, p: &Path) -> anyhow::Result<T> {
        self.map_err(|e| anyhow::Error::new(e).context(format!("cannot create {}", p.display())))
    }
}

/// The regular files under `dir` (named `prefix` + name), entering real sub-folders, without
/// the sub-folder marks.
fn files_under(dir: &Path, prefix: &str, out: &mut Vec<String>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let name = e.file_name().to_string_lossy().into_owned();
        if std::fs::symlink_metadata(e.path())?.is_dir() {
            files_under(&e.path(), &format!("{prefix}{name}/"), out)?;
        } else if name != SUBFOLDER_MARK {
            out.push(format!("{prefix}{name}"));
        }
    }
    Ok(())
}

/// The manifest entries of the finished staging folder `root` (from its folder `dir`, named
/// `prefix`): every regular file (the marks too, so that the result's sub-folders are emptied
/// file by file like the folder); a marked sub-folder is entered; anything else discards the
/// result.
fn manifest_entries(
    root: &Path,
    dir: &Path,
    prefix: &str,
    files: &mut Vec<ManifestEntry>,
) -> Result<(), OutputError> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| io(e, format!("cannot list {}", dir.display())))?;
    for e in entries {
        let e = e.map_err(|e| io(e, format!("cannot list {}", dir.display())))?;
        let m = std::fs::symlink_metadata(e.path())
            .map_err(|err| io(err, format!("cannot examine {}", e.path().display())))?;
        let name = format!("{prefix}{}", e.file_name().to_string_lossy());
        let marked = m.is_dir()
            && std::fs::symlink_metadata(e.path().join(SUBFOLDER_MARK)).is_ok_and(|m| m.is_file());
        if marked {
            manifest_entries(root, &e.path(), &format!("{name}/"), files)?;
            continue;
        }
        if !m.is_file() {
            return Err(OutputError::Io(anyhow::anyhow!(
                "the staging folder {} holds {name}, which gearmesh did not write as a file: the result was discarded",
                root.display()
            )));
        }
        files.push(ManifestEntry {
            name,
            bytes: m.len(),
        });
    }
    Ok(())
}

/// Installs the SIGINT/SIGTERM/SIGHUP handler (the `ctrlc` crate, feature `termination`): it
/// removes every unfinished staging folder and its lock file, then exits with code 130. A run
/// that is moving its finished result into place completes the move first (the handler waits
/// for it). Call once, from `main`.
pub fn install_signal_cleanup() -> anyhow::Result<()> {
    ctrlc::set_handler(|| {
        let mut list = active();
        for a in list.drain(..) {
            remove_staging(&a.dir);
            release_lock(&a.lock, &a.owner);
        }
        eprintln!("gearmesh: interrupted; the unfinished results were removed");
        std::process::exit(130);
    })?;
    Ok(())
}

/// Removes staging folders `.{name}.partial-*` of runs that are gone ([`Liveness::Dead`] by the
/// owner record inside); folders of live runs, of other hosts or PID namespaces, and folders
/// without a readable owner record are left alone.
fn remove_stale_partials(parent: &Path, name: &str, here: &Owner) {
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        if !e.file_name().to_string_lossy().starts_with(&prefix) {
            continue;
        }
        let path = e.path();
        if !std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        let owner = std::fs::read_to_string(path.join(OWNER))
            .ok()
            .and_then(|t| serde_json::from_str::<Owner>(&t).ok());
        if owner.is_some_and(|o| o.liveness_from(here) == Liveness::Dead) {
            remove_staging(&path);
        }
    }
}

/// A staging folder that becomes the output folder on [`Staging::commit`], and is removed (with
/// its lock, and any parent folders it created) on drop otherwise.
pub struct Staging {
    target: PathBuf,
    dir: PathBuf,
    existing: Existing,
    owner: Owner,
    lock: Option<LockFile>,
    created_parents: Vec<PathBuf>,
    id: u128,
    committed: bool,
    notes: Vec<String>,
}

impl Staging {
    /// Prepares a staging folder for `target` written by `command` (`"gearmesh run"`): refuses
    /// a target that is not nothing, an empty folder or an exact earlier result, takes the lock,
    /// removes stale staging folders of dead runs.
    pub fn new(target: &Path, command: &str) -> Result<Self, OutputError> {
        Self::new_for(target, command, "--out")
    }

    /// [`Staging::new`] for a folder given by the option `flag` (named in the refusals).
    pub fn new_for(target: &Path, command: &str, flag: &str) -> Result<Self, OutputError> {
        classify_for(target, flag)?;
        let (parent, name) = parent_and_name(target);
        let mut created_parents = Vec::new();
        let mut p = parent.as_path();
        while !p.as_os_str().is_empty() && std::fs::symlink_metadata(p).is_err() {
            created_parents.push(p.to_path_buf());
            p = p.parent().unwrap_or(Path::new(""));
        }
        std::fs::create_dir_all(&parent)
            .map_err(|e| io(e, format!("cannot create {}", parent.display())))?;
        let owner = Owner::current(command);
        let mut staging = Self {
            target: target.to_path_buf(),
            dir: PathBuf::new(),
            existing: Existing::Nothing,
            owner: owner.clone(),
            lock: None,
            created_parents,
            id: nanos(),
            committed: false,
            notes: Vec::new(),
        };
        staging.lock = Some(LockFile::acquire(&lock_path(target), target, &owner)?);
        staging.notes = recover_interrupted_replace(target, &parent, &name);
        // Under the lock: what is there now is what the commit will compare against.
        staging.existing = classify_for(target, flag).map_err(|e| match e {
            // What the recovery did is said even when the target is then refused (an earlier
            // result restored with a user's file in it).
            OutputError::Refused(m) if !staging.notes.is_empty() => {
                OutputError::Refused(format!("{}; {m}", staging.notes.join("; ")))
            }
            e => e,
        })?;
        remove_stale_partials(&parent, &name, &owner);
        let dir = parent.join(format!(".{name}.partial-{}-{}", owner.pid, staging.id));
        std::fs::create_dir(&dir).map_err(|e| io(e, format!("cannot create {}", dir.display())))?;
        staging.dir = dir;
        let mut f = staging.create(OWNER).map_err(OutputError::Io)?;
        f.write_all(
            serde_json::to_string_pretty(&owner)
                .unwrap_or_default()
                .as_bytes(),
        )
        .and_then(|()| f.flush())
        .map_err(|e| io(e, "cannot write the staging owner record"))?;
        active().push(Active {
            id: staging.id,
            dir: staging.dir.clone(),
            lock: lock_path(target),
            owner,
        });
        Ok(staging)
    }

    /// Creates a new file in the staging folder (never opening an existing file or a link).
    pub fn create(&self, name: &str) -> anyhow::Result<BufWriter<File>> {
        self.root().create(name)
    }

    /// Path of a file in the staging folder (for writers that take a path, such as the figures).
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The staging folder itself, as a [`Folder`] to write into.
    pub fn root(&self) -> Folder {
        Folder {
            dir: self.dir.clone(),
        }
    }

    /// Creates the sub-folder `name` (a plain name) of the staging folder, marked as gearmesh's
    /// ([`SUBFOLDER_MARK`]), and returns it to write into.
    pub fn sub_folder(&self, name: &str) -> anyhow::Result<Folder> {
        anyhow::ensure!(is_plain_name(name), "invalid output folder name {name:?}");
        let dir = self.dir.join(name);
        std::fs::create_dir(&dir).with_context_path(&dir)?;
        let folder = Folder { dir };
        folder.create(SUBFOLDER_MARK)?.flush()?;
        Ok(folder)
    }

    /// What was done with the leftovers of an interrupted replacement of this target (also
    /// returned by [`Staging::commit`] among its warnings).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The staging folder (where the result is being written).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The files written so far, sorted (without the owner record and the marks; a file of a
    /// sub-folder as `sub/name`).
    pub fn files(&self) -> std::io::Result<Vec<String>> {
        let mut v = Vec::new();
        files_under(&self.dir, "", &mut v)?;
        v.retain(|n| n != OWNER);
        v.sort();
        Ok(v)
    }

    /// Writes the manifest and moves the finished result into place: the target is examined
    /// again (it must be as it was when the run started), an earlier result is renamed aside,
    /// the new one renamed in, then the old one removed file by file. On a failure of the move
    /// the earlier result is renamed back. Returns warnings (an old result that could not be
    /// removed completely).
    pub fn commit(mut self, written_by: &str) -> Result<Vec<String>, OutputError> {
        // The signal handler waits while the result moves into place.
        let mut guard = active();
        std::fs::remove_file(self.dir.join(OWNER)).ok();
        let mut files = Vec::new();
        manifest_entries(&self.dir, &self.dir, "", &mut files)?;
        files.sort_by(|a, b| a.name.cmp(&b.name));
        let manifest = Manifest {
            written_by: written_by.into(),
            gearmesh_version: env!("CARGO_PKG_VERSION").into(),
            files,
        };
        let mut f = self.create(MANIFEST).map_err(OutputError::Io)?;
        f.write_all(
            serde_json::to_string_pretty(&manifest)
                .unwrap_or_default()
                .as_bytes(),
        )
        .and_then(|()| f.flush())
        .map_err(|e| io(e, "cannot write the manifest"))?;
        drop(f);
        // Right before the rename: the target must still be what it was at the start.
        let t = self.target.display();
        let now = match classify(&self.target) {
            Err(OutputError::Refused(m)) => {
                return Err(OutputError::Refused(format!(
                    "output folder {t} changed while gearmesh was running: it was left untouched and the new result was discarded ({m})"
                )))
            }
            other => other?,
        };
        let unchanged = match (&self.existing, &now) {
            (Existing::Nothing | Existing::Empty, Existing::Nothing | Existing::Empty) => true,
            (Existing::Result(a), Existing::Result(b)) => a == b,
            _ => false,
        };
        if !unchanged {
            return Err(OutputError::Refused(format!(
                "output folder {t} changed while gearmesh was running (it now holds {}): it was left untouched and the new result was discarded; run again",
                match &now {
                    Existing::Nothing => "nothing".to_string(),
                    Existing::Empty => "an empty folder".to_string(),
                    Existing::Result(m) => format!("another result written by {}", m.written_by),
                }
            )));
        }
        let (parent, name) = parent_and_name(&self.target);
        let aside = parent.join(format!(".{name}.old-{}-{}", self.owner.pid, self.id));
        let had_old = now != Existing::Nothing;
        let old_at = if had_old {
            self.swap_in(&aside, &now)?
        } else {
            move_in(&self.dir, &self.target).map_err(|e| {
                io(
                    e,
                    format!("cannot move the results into {t} (nothing was changed)"),
                )
            })?;
            aside
        };
        let aside = old_at;
        self.committed = true;
        guard.retain(|a| a.id != self.id);
        // Release the lock before a waiting signal handler may exit the process.
        drop(self.lock.take());
        drop(guard);
        let mut warnings = std::mem::take(&mut self.notes);
        match now {
            Existing::Result(old) => warnings.extend(remove_listed(&aside, &old)),
            Existing::Empty => {
                if std::fs::remove_dir(&aside).is_err() {
                    warnings.push(format!(
                        "the empty folder that was at {t} was moved to {} and is no longer empty; it was left there",
                        aside.display()
                    ));
                }
            }
            Existing::Nothing => {}
        }
        Ok(warnings)
    }
}

impl Staging {
    /// Puts the finished result at the target in place of the earlier one `now` and returns
    /// where the earlier one is afterwards. With an exchange, the swapped-out folder is checked
    /// once more against `now`: if something was written into it during the run, the two swap
    /// back and the new result is discarded. Without one, the earlier result is renamed to
    /// `aside` and the new one renamed in (the earlier one renamed back if that fails).
    fn swap_in(&self, aside: &Path, now: &Existing) -> Result<PathBuf, OutputError> {
        let t = self.target.display();
        match exchange(&self.dir, &self.target) {
            Ok(()) => {
                // The earlier result now sits at the staging path.
                let swapped_out = classify(&self.dir);
                if !matches!(&swapped_out, Ok(e) if e == now) {
                    exchange(&self.dir, &self.target).map_err(|e| {
                        io(e, format!("the folder {t} changed while its result was being replaced, and the earlier folder could not be swapped back from {}", self.dir.display()))
                    })?;
                    return Err(OutputError::Refused(format!(
                        "output folder {t} changed while gearmesh was running (something was written into it): it was left untouched and the new result was discarded; run again"
                    )));
                }
                Ok(self.dir.clone())
            }
            Err(e) if exchange_unsupported(&e) => {
                std::fs::rename(&self.target, aside).map_err(|e| {
                    io(
                        e,
                        format!("cannot move the earlier result {t} aside (nothing was changed)"),
                    )
                })?;
                if let Err(e) = move_in(&self.dir, &self.target) {
                    if let Err(back) = std::fs::rename(aside, &self.target) {
                        return Err(OutputError::Io(anyhow::anyhow!(
                            "cannot move the results into {t} ({e}), nor the earlier result back from {} ({back}): it is intact there, and the next run into {t} restores it",
                            aside.display()
                        )));
                    }
                    return Err(io(
                        e,
                        format!(
                            "cannot move the results into {t} (the earlier result is unchanged)"
                        ),
                    ));
                }
                Ok(aside.to_path_buf())
            }
            Err(e) => Err(io(
                e,
                format!("cannot move the results into {t} (the earlier result is unchanged)"),
            )),
        }
    }
}

/// Exchanges the folders `a` and `b` in one step (`renameat2(RENAME_EXCHANGE)`).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    #[cfg(test)]
    if FAIL_MOVE_IN.with(std::cell::Cell::get) {
        return Err(std::io::Error::other("injected failure"));
    }
    #[cfg(test)]
    if NO_EXCHANGE.with(std::cell::Cell::get) {
        return Err(std::io::Error::from_raw_os_error(libc::EINVAL));
    }
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(std::io::Error::from)
}

/// No atomic exchange off Linux: the caller falls back to two renames.
#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

/// An exchange the kernel or the file system does not offer (ENOSYS, EINVAL, EOPNOTSUPP).
fn exchange_unsupported(e: &std::io::Error) -> bool {
    #[cfg(unix)]
    if matches!(
        e.raw_os_error(),
        Some(libc::ENOSYS | libc::EINVAL | libc::EOPNOTSUPP)
    ) {
        return true;
    }
    e.kind() == std::io::ErrorKind::Unsupported
}

/// Hidden sibling folders of `target` whose names start with `.{name}.{kind}-`.
fn siblings(parent: &Path, name: &str, kind: &str) -> Vec<PathBuf> {
    let prefix = format!(".{name}.{kind}-");
    let Ok(entries) = std::fs::read_dir(parent) else {
        return Vec::new();
    };
    let mut out: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(&prefix))
        .map(|e| e.path())
        .filter(|p| std::fs::symlink_metadata(p).is_ok_and(|m| m.is_dir()))
        .collect();
    out.sort();
    out
}

/// Under the target's lock: the leftovers of a run killed while it replaced `target` (an
/// earlier result renamed to `.{name}.old-…`; a finished result `.{name}.partial-…` that holds
/// its manifest and no owner record). When the target is missing, the newest earlier result
/// is put back (as it was, with anything a user added to it); every other intact leftover result is removed file by file. Folders
/// holding anything gearmesh did not write are left alone and named. Returns what was done.
fn recover_interrupted_replace(target: &Path, parent: &Path, name: &str) -> Vec<String> {
    let t = target.display();
    let mut notes = Vec::new();
    let mut olds = siblings(parent, name, "old");
    let finished: Vec<PathBuf> = siblings(parent, name, "partial")
        .into_iter()
        .filter(|p| !p.join(OWNER).exists() && p.join(MANIFEST).exists())
        .collect();
    if olds.is_empty() && finished.is_empty() {
        return notes;
    }
    if matches!(classify(target), Ok(Existing::Nothing)) {
        // Renaming back loses nothing, so a folder with a user's file in it is restored too.
        if let Some(i) = olds.iter().rposition(|p| p.join(MANIFEST).is_file()) {
            let old = olds.remove(i);
            match std::fs::rename(&old, target) {
                Ok(()) => notes.push(format!(
                    "restored the earlier result at {t} from {}, where a run interrupted while replacing it had left it",
                    old.display()
                )),
                Err(e) => notes.push(format!(
                    "an earlier result of {t} is at {} (left by an interrupted run) and could not be restored ({e})",
                    old.display()
                )),
            }
        }
    }
    for p in olds.iter().chain(&finished) {
        match classify(p) {
            Ok(Existing::Result(m)) => {
                let what = if olds.contains(p) {
                    "the earlier result"
                } else {
                    "the unfinished replacement"
                };
                match remove_listed(p, &m) {
                    None => notes.push(format!(
                        "removed {what} {} left by a run interrupted while replacing {t}",
                        p.display()
                    )),
                    Some(w) => notes.push(w),
                }
            }
            Ok(Existing::Empty) => {
                std::fs::remove_dir(p).ok();
            }
            _ => notes.push(format!(
                "{} was left by a run interrupted while replacing {t} and holds files gearmesh did not write: left there",
                p.display()
            )),
        }
    }
    notes
}

impl Drop for Staging {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        active().retain(|a| a.id != self.id);
        if !self.dir.as_os_str().is_empty() {
            remove_staging(&self.dir);
        }
        drop(self.lock.take());
        for p in &self.created_parents {
            if std::fs::remove_dir(p).is_err() {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn result(target: &Path, text: &str) {
        let s = Staging::new(target, "test").unwrap();
        writeln!(s.create("a.csv").unwrap(), "{text}").unwrap();
        writeln!(s.create("summary.json").unwrap(), "{{}}").unwrap();
        assert!(s.commit("test").unwrap().is_empty());
    }

    #[test]
    fn utc_dates_match_known_instants() {
        assert_eq!(utc_iso8601(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 12:34:56 UTC = 951827696 (a leap day).
        assert_eq!(utc_iso8601(951_827_696), "2000-02-29T12:34:56Z");
        assert_eq!(utc_iso8601(1_798_761_599), "2026-12-31T23:59:59Z");
    }

    /// A unit result: two marked sub-folders and a file beside them.
    fn unit_result(target: &Path, text: &str) {
        let s = Staging::new(target, "test").unwrap();
        for sub in ["stage1", "stage2"] {
            let f = s.sub_folder(sub).unwrap();
            writeln!(f.create("mesh.csv").unwrap(), "{text}").unwrap();
        }
        writeln!(s.create("unit_summary.json").unwrap(), "{{}}").unwrap();
        assert_eq!(
            s.files().unwrap(),
            ["stage1/mesh.csv", "stage2/mesh.csv", "unit_summary.json"]
        );
        assert!(s.commit("test").unwrap().is_empty());
    }

    #[test]
    fn sub_folders_are_listed_replaced_and_guarded_like_the_folder() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("unit");
        unit_result(&out, "one");
        assert_eq!(
            listing(&out),
            [MANIFEST, "stage1", "stage2", "unit_summary.json"]
        );
        unit_result(&out, "two");
        assert_eq!(
            std::fs::read_to_string(out.join("stage2/mesh.csv")).unwrap(),
            "two\n"
        );
        assert_eq!(
            listing(tmp.path()),
            ["unit"],
            "no aside, staging or lock left"
        );
        // A file of the user's in a sub-folder makes the result the user's: refused, untouched.
        std::fs::write(out.join("stage1/notes.txt"), "mine").unwrap();
        let Err(OutputError::Refused(m)) = Staging::new(&out, "test") else {
            panic!("not refused")
        };
        assert!(m.contains("stage1/notes.txt is not listed"), "{m}");
        std::fs::remove_file(out.join("stage1/notes.txt")).unwrap();
        // A sub-folder the manifest does not know is refused too.
        std::fs::create_dir(out.join("stage3")).unwrap();
        assert!(matches!(
            Staging::new(&out, "test"),
            Err(OutputError::Refused(_))
        ));
        std::fs::remove_dir(out.join("stage3")).unwrap();
        // A failed unit run removes its marked sub-folders; an unmarked one is kept.
        let s = Staging::new(&out, "test").unwrap();
        let dir = s.dir().to_path_buf();
        writeln!(
            s.sub_folder("stage1").unwrap().create("mesh.csv").unwrap(),
            "x"
        )
        .unwrap();
        std::fs::create_dir(dir.join("user")).unwrap();
        std::fs::write(dir.join("user/keep.txt"), "mine").unwrap();
        drop(s);
        assert_eq!(listing(&dir), ["user"]);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("stage1/mesh.csv")).unwrap(),
            "two\n"
        );
    }

    #[test]
    fn a_result_is_replaced_only_while_it_matches_its_manifest() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        result(&out, "one");
        assert_eq!(listing(&out), [MANIFEST, "a.csv", "summary.json"]);
        result(&out, "two");
        assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "two\n");
        assert_eq!(
            listing(tmp.path()),
            ["out"],
            "no aside, staging or lock left"
        );
        // A changed file (another size) makes it the user's: refused, untouched.
        std::fs::write(out.join("a.csv"), "edited by hand\n").unwrap();
        let Err(OutputError::Refused(m)) = Staging::new(&out, "test") else {
            panic!("not refused")
        };
        assert!(m.contains("a.csv has changed"), "{m}");
        assert_eq!(
            std::fs::read_to_string(out.join("a.csv")).unwrap(),
            "edited by hand\n"
        );
        assert_eq!(listing(tmp.path()), ["out"]);
    }

    #[test]
    fn a_folder_that_appears_during_the_run_is_left_alone() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let s = Staging::new(&out, "test").unwrap();
        writeln!(s.create("a.csv").unwrap(), "new").unwrap();
        std::fs::create_dir(&out).unwrap();
        std::fs::write(out.join("thesis.tex"), "mine").unwrap();
        let Err(OutputError::Refused(m)) = s.commit("test") else {
            panic!("not refused")
        };
        assert!(m.contains("changed while gearmesh was running"), "{m}");
        assert_eq!(listing(&out), ["thesis.tex"]);
        assert_eq!(listing(tmp.path()), ["out"]);
        // The same when an earlier result is replaced by someone else's files during the run.
        let out2 = tmp.path().join("out2");
        result(&out2, "old");
        let s = Staging::new(&out2, "test").unwrap();
        std::fs::write(out2.join("notes.txt"), "mine").unwrap();
        assert!(matches!(s.commit("test"), Err(OutputError::Refused(_))));
        assert_eq!(
            listing(&out2),
            [MANIFEST, "a.csv", "notes.txt", "summary.json"]
        );
    }

    #[test]
    fn a_failed_move_restores_the_earlier_result() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        result(&out, "old");
        let before: Vec<(String, Vec<u8>)> = listing(&out)
            .into_iter()
            .map(|n| (n.clone(), std::fs::read(out.join(&n)).unwrap()))
            .collect();
        // With the exchange (it fails: nothing moved) and without it (the old result is moved
        // aside, then moving the new one in fails, and the old one is moved back).
        for no_exchange in [false, true] {
            let s = Staging::new(&out, "test").unwrap();
            writeln!(s.create("a.csv").unwrap(), "new").unwrap();
            FAIL_MOVE_IN.with(|f| f.set(true));
            NO_EXCHANGE.with(|f| f.set(no_exchange));
            let err = s.commit("test");
            FAIL_MOVE_IN.with(|f| f.set(false));
            NO_EXCHANGE.with(|f| f.set(false));
            let Err(OutputError::Io(e)) = err else {
                panic!("the injected failure was not reported")
            };
            assert!(format!("{e:#}").contains("injected failure"), "{e:#}");
            let after: Vec<(String, Vec<u8>)> = listing(&out)
                .into_iter()
                .map(|n| (n.clone(), std::fs::read(out.join(&n)).unwrap()))
                .collect();
            assert_eq!(after, before, "the earlier result is back, byte for byte");
            assert_eq!(listing(tmp.path()), ["out"]);
        }
    }

    #[test]
    fn a_replacement_swaps_in_one_step_and_without_the_exchange_in_two() {
        for no_exchange in [false, true] {
            let tmp = tempfile::tempdir().unwrap();
            let out = tmp.path().join("out");
            result(&out, "old");
            NO_EXCHANGE.with(|f| f.set(no_exchange));
            result(&out, "new");
            NO_EXCHANGE.with(|f| f.set(false));
            assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "new\n");
            assert_eq!(listing(tmp.path()), ["out"], "nothing left beside it");
        }
    }

    /// Moves a finished result written at `from` to `to` (as a killed run leaves it).
    fn leave(from: &Path, to: &Path) {
        std::fs::rename(from, to).unwrap();
    }

    #[test]
    fn a_run_killed_between_the_two_renames_is_repaired_by_the_next_run() {
        // Without the exchange a kill between "old aside" and "new in" leaves no result at the
        // target: the old one in `.out.old-…`, the finished new one in `.out.partial-…` (its
        // manifest written, its owner record already removed). The next run restores the old
        // result, removes the unfinished new one and says so.
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        result(&out, "old");
        let fresh = tmp.path().join("fresh");
        result(&fresh, "new");
        leave(&out, &tmp.path().join(".out.old-1-7"));
        leave(&fresh, &tmp.path().join(".out.partial-1-7"));
        let s = Staging::new(&out, "test").unwrap();
        let notes = s.notes().join("\n");
        assert!(notes.contains("restored the earlier result"), "{notes}");
        assert!(
            notes.contains("removed the unfinished replacement"),
            "{notes}"
        );
        assert_eq!(std::fs::read_to_string(out.join("a.csv")).unwrap(), "old\n");
        drop(s);
        assert_eq!(listing(tmp.path()), ["out"]);
        // With the exchange a kill after the swap leaves the old result at the staging path:
        // the target holds the new result, and the next run removes the old one.
        let fresh = tmp.path().join("fresh");
        result(&fresh, "older");
        leave(&fresh, &tmp.path().join(".out.partial-2-9"));
        let s = Staging::new(&out, "test").unwrap();
        writeln!(s.create("a.csv").unwrap(), "newest").unwrap();
        let warnings = s.commit("test").unwrap().join("\n");
        assert!(
            warnings.contains("removed the unfinished replacement"),
            "{warnings}"
        );
        assert_eq!(listing(tmp.path()), ["out"]);
        assert_eq!(
            std::fs::read_to_string(out.join("a.csv")).unwrap(),
            "newest\n"
        );
    }

    #[test]
    fn a_leftover_holding_a_users_file_is_restored_or_named_and_kept() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let fresh = tmp.path().join("fresh");
        result(&fresh, "old");
        std::fs::write(fresh.join("notes.txt"), "mine").unwrap();
        leave(&fresh, &tmp.path().join(".out.old-3-1"));
        // The target is missing: the old folder goes back as it was, the note with it; then,
        // holding a user's file, it is refused as any such folder is, the restore named.
        let Err(OutputError::Refused(m)) = Staging::new(&out, "test") else {
            panic!("not refused")
        };
        assert!(m.starts_with("restored the earlier result"), "{m}");
        assert!(m.contains("notes.txt is not listed"), "{m}");
        assert_eq!(
            listing(&out),
            [MANIFEST, "a.csv", "notes.txt", "summary.json"]
        );
        // A second such folder beside a target that exists is named and left alone.
        let fresh = tmp.path().join("fresh");
        result(&fresh, "new");
        leave(&out, &tmp.path().join(".out.old-3-2"));
        leave(&fresh, &out);
        let s = Staging::new(&out, "test").unwrap();
        let notes = s.notes().join("\n");
        assert!(
            notes.contains("holds files gearmesh did not write"),
            "{notes}"
        );
        drop(s);
        let kept = tmp.path().join(".out.old-3-2");
        assert_eq!(
            listing(&kept),
            [MANIFEST, "a.csv", "notes.txt", "summary.json"]
        );
    }

    #[test]
    fn a_foreign_file_moved_aside_with_the_old_result_is_kept() {
        // A file dropped into the old result after the final check moves aside with it: only
        // the listed files are removed, so it survives in the aside folder with a warning.
        let tmp = tempfile::tempdir().unwrap();
        let aside = tmp.path().join("aside");
        std::fs::create_dir(&aside).unwrap();
        std::fs::write(aside.join("a.csv"), "x").unwrap();
        std::fs::write(aside.join(MANIFEST), "{}").unwrap();
        std::fs::write(aside.join("late.txt"), "mine").unwrap();
        let m = Manifest {
            written_by: "test".into(),
            gearmesh_version: "0".into(),
            files: vec![ManifestEntry {
                name: "a.csv".into(),
                bytes: 1,
            }],
        };
        let w = remove_listed(&aside, &m).unwrap();
        assert!(w.contains("not written by gearmesh"), "{w}");
        assert_eq!(listing(&aside), ["late.txt"]);
    }

    #[test]
    fn links_are_refused_and_never_written_through() {
        let tmp = tempfile::tempdir().unwrap();
        let real = tmp.path().join("real");
        std::fs::create_dir(&real).unwrap();
        let link = tmp.path().join("link");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let Err(OutputError::Refused(m)) = Staging::new(&link, "test") else {
            panic!("not refused")
        };
        assert!(m.contains("symbolic link"), "{m}");
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert!(listing(&real).is_empty());
        // A link inside an earlier result makes it foreign.
        let out = tmp.path().join("out");
        result(&out, "old");
        std::fs::remove_file(out.join("a.csv")).unwrap();
        std::os::unix::fs::symlink("/etc/hostname", out.join("a.csv")).unwrap();
        assert!(matches!(
            Staging::new(&out, "test"),
            Err(OutputError::Refused(_))
        ));
        // Files are created new: a name that exists (even as a link) is never opened.
        let s = Staging::new(&tmp.path().join("fresh"), "test").unwrap();
        let victim = tmp.path().join("victim.txt");
        std::fs::write(&victim, "keep").unwrap();
        std::os::unix::fs::symlink(&victim, s.path("mesh.csv")).unwrap();
        assert!(s.create("mesh.csv").is_err());
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
    }

    #[test]
    fn the_lock_names_its_holder_and_dead_holders_are_taken_over() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let first = Staging::new(&out, "gearmesh run").unwrap();
        let Err(OutputError::Busy(m)) = Staging::new(&out, "gearmesh run") else {
            panic!("not busy")
        };
        let me = Owner::current("x");
        assert!(
            m.contains(&format!("pid {}", me.pid)) && m.contains(&me.host),
            "{m}"
        );
        assert!(m.contains(".out.gearmesh-lock"), "{m}");
        drop(first);
        assert_eq!(listing(tmp.path()), Vec::<String>::new(), "lock released");
        // A lock and a staging folder of a dead process on this machine (pid reused by nobody
        // with that start time) are removed; those of another host are left alone.
        let mut dead = Owner::current("gearmesh run");
        dead.process_start_ticks += 1;
        dead.pid = 1; // pid 1 runs, but started at another time: a reused pid
        let mut foreign = Owner::current("gearmesh run");
        foreign.host = "elsewhere".into();
        for (tag, o) in [("dead", &dead), ("foreign", &foreign)] {
            let p = tmp.path().join(format!(".out.partial-{}-{tag}", o.pid));
            std::fs::create_dir(&p).unwrap();
            std::fs::write(p.join(OWNER), serde_json::to_string(o).unwrap()).unwrap();
            std::fs::write(p.join("mesh.csv"), "x").unwrap();
        }
        std::fs::write(lock_path(&out), serde_json::to_string(&dead).unwrap()).unwrap();
        assert_eq!(dead.liveness_from(&me), Liveness::Dead);
        assert_eq!(foreign.liveness_from(&me), Liveness::Unknown);
        result(&out, "new");
        assert_eq!(
            listing(tmp.path()),
            [
                format!(".out.partial-{}-foreign", foreign.pid),
                "out".into()
            ]
        );
        // A live foreign lock refuses.
        std::fs::write(lock_path(&out), serde_json::to_string(&foreign).unwrap()).unwrap();
        let Err(OutputError::Busy(m)) = Staging::new(&out, "gearmesh run") else {
            panic!("not busy")
        };
        assert!(m.contains("host elsewhere"), "{m}");
    }

    #[test]
    fn a_held_lock_is_never_taken_over_whatever_its_record_says() {
        // The race that the record alone lost: a run reads a lock naming a run that has just
        // exited, meanwhile a third run takes the lock; the reader must not remove the third
        // run's lock. Here the record of a held lock names a dead run: the kernel lock decides.
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let holder = Staging::new(&out, "gearmesh run").unwrap();
        let mut dead = Owner::current("gearmesh run");
        dead.process_start_ticks += 1;
        std::fs::write(lock_path(&out), serde_json::to_string(&dead).unwrap()).unwrap();
        assert_eq!(dead.liveness_from(&Owner::current("x")), Liveness::Dead);
        assert!(matches!(
            Staging::new(&out, "gearmesh run"),
            Err(OutputError::Busy(_))
        ));
        assert!(lock_path(&out).is_file(), "the holder's lock stays");
        drop(holder);
        // An empty lock file (a run between creating and locking it) is taken by whoever locks
        // it first; a link at the lock path is never written through.
        std::fs::write(lock_path(&out), "").unwrap();
        result(&out, "new");
        #[cfg(unix)]
        {
            let victim = tmp.path().join("victim.txt");
            std::fs::write(&victim, "keep").unwrap();
            std::os::unix::fs::symlink(&victim, lock_path(&out)).unwrap();
            let Err(OutputError::Refused(m)) = Staging::new(&out, "gearmesh run") else {
                panic!("a link at the lock path is refused")
            };
            assert!(m.contains("not a regular file"), "{m}");
            assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
        }
    }

    #[test]
    fn a_dead_runs_staging_folder_keeps_what_gearmesh_did_not_write() {
        let tmp = tempfile::tempdir().unwrap();
        let me = Owner::current("gearmesh run");
        let mut dead = me.clone();
        dead.process_start_ticks += 1;
        let p = tmp.path().join(".out.partial-1-x");
        std::fs::create_dir_all(p.join("sub")).unwrap();
        std::fs::write(p.join(OWNER), serde_json::to_string(&dead).unwrap()).unwrap();
        std::fs::write(p.join("mesh.csv"), "x").unwrap();
        std::fs::write(p.join("sub/keep.txt"), "mine").unwrap();
        remove_stale_partials(tmp.path(), "out", &me);
        assert_eq!(listing(&p), ["sub"]);
        assert_eq!(
            std::fs::read_to_string(p.join("sub/keep.txt")).unwrap(),
            "mine"
        );
    }

    #[test]
    fn a_failed_run_removes_the_parents_it_created() {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("a/b/out");
        let s = Staging::new(&out, "test").unwrap();
        assert!(tmp.path().join("a/b").is_dir());
        drop(s);
        assert!(listing(tmp.path()).is_empty());
    }
}
