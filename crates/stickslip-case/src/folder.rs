//! Output folders that never lose a user's files.
//!
//! Every command that writes (`simulate`, `bode`, `fit`, `sweep`, `merge`,
//! `validation`) writes into a folder given by `--out`, and keeps in it a small
//! manifest, [`MANIFEST`], naming the command and every file it wrote. The rules:
//!
//! * A folder is written only when it is new, empty, or holds nothing but files that
//!   a manifest of the same command family lists: a previous output. Anything else in
//!   it is *in the way*, and the command stops (exit 2) naming it.
//! * `--out` may not be a symbolic link, an input file, the folder holding an input
//!   file (or an ancestor of it), nor the working folder or an ancestor of it.
//! * Whole-folder outputs ([`OutputDir`]) are written into `.NAME.partial-PID` beside
//!   the target and renamed into place at the end: the folder appears complete or not
//!   at all. Incremental outputs ([`WorkFolder`], the sweep's resumable table) write
//!   each file through a temporary file and a rename.
//! * Partial folders and files are registered while they exist; [`remove_partials`]
//!   (called by the command's SIGINT/SIGTERM handler) removes them, and the next run
//!   into the same place removes those of processes that no longer run (killed with
//!   SIGKILL, or by a power cut).

use crate::error::CaseError;
use std::collections::BTreeSet;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

/// The manifest file every output folder holds.
pub const MANIFEST: &str = ".stickslip-output";

/// First line of a manifest.
const MANIFEST_MAGIC: &str = "stickslip output folder: written by stickslip, lists what it wrote";

/// Temporary folders and files of this process, removed on a signal.
static PARTIALS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn register(path: &Path) {
    if let Ok(mut p) = PARTIALS.lock() {
        p.push(path.to_path_buf());
    }
}

fn unregister(path: &Path) {
    if let Ok(mut p) = PARTIALS.lock() {
        p.retain(|q| q != path);
    }
}

/// Remove every partial folder and file this process has open (for a signal
/// handler: the process exits right after). Retries while a writer races it.
pub fn remove_partials() {
    remove_registered(|_| true);
}

/// Remove the registered partials that `which` selects.
fn remove_registered(which: impl Fn(&Path) -> bool) {
    let paths: Vec<PathBuf> = match PARTIALS.lock() {
        Ok(p) => p.clone(),
        Err(p) => p.into_inner().clone(),
    };
    for path in paths.into_iter().filter(|p| which(p)) {
        for _ in 0..20 {
            let gone = if path.is_dir() {
                fs::remove_dir_all(&path).is_ok()
            } else {
                fs::remove_file(&path).is_ok()
            };
            if gone || !path.exists() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }
}

/// What a manifest says: the command family and the files (relative paths).
#[derive(Debug, Clone, PartialEq, Default)]
struct Manifest {
    command: String,
    files: BTreeSet<String>,
}

impl Manifest {
    fn read(dir: &Path) -> Option<Self> {
        let text = fs::read_to_string(dir.join(MANIFEST)).ok()?;
        let mut lines = text.lines();
        if lines.next()? != MANIFEST_MAGIC {
            return None;
        }
        let command = lines.next()?.strip_prefix("command ")?.to_string();
        let files = lines
            .filter_map(|l| l.strip_prefix("file "))
            .map(str::to_string)
            .collect();
        Some(Self { command, files })
    }

    fn text(&self) -> String {
        let mut s = format!("{MANIFEST_MAGIC}\ncommand {}\n", self.command);
        for f in &self.files {
            s.push_str("file ");
            s.push_str(f);
            s.push('\n');
        }
        s
    }
}

fn output_error(path: &Path, action: &str, why: impl Into<String>) -> CaseError {
    CaseError::Output {
        path: path.to_path_buf(),
        action: action.to_string(),
        source: io::Error::new(io::ErrorKind::InvalidInput, why.into()),
    }
}

/// `path` made absolute against the working folder, `.` and `..` resolved, and the
/// longest existing prefix canonicalised (symbolic links in it followed).
fn resolved(path: &Path) -> PathBuf {
    let cwd = std::env::current_dir().unwrap_or_default();
    let mut abs = PathBuf::new();
    for c in cwd.join(path).components() {
        match c {
            Component::ParentDir => {
                abs.pop();
            }
            Component::CurDir => {}
            other => abs.push(other),
        }
    }
    let mut existing = abs.clone();
    let mut rest = Vec::new();
    while !existing.exists() {
        match existing.file_name() {
            Some(name) => rest.push(name.to_os_string()),
            None => break,
        }
        if !existing.pop() {
            break;
        }
    }
    let mut out = fs::canonicalize(&existing).unwrap_or(existing);
    for name in rest.into_iter().rev() {
        out.push(name);
    }
    out
}

/// Refuse a `--out` that is a symbolic link, or holds (or is) an input or the
/// working folder.
fn check_place(target: &Path, inputs: &[&Path]) -> Result<PathBuf, CaseError> {
    let action = "use this as the output folder";
    if fs::symlink_metadata(target).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(output_error(
            target,
            action,
            "it is a symbolic link; give the folder it points to, or a new folder",
        ));
    }
    if target.file_name().is_none() {
        return Err(output_error(
            target,
            action,
            "it names no folder of its own (`.`, `..` or a root); give a new folder, e.g. out/run1",
        ));
    }
    let abs = resolved(target);
    let cwd = std::env::current_dir()
        .ok()
        .and_then(|c| fs::canonicalize(c).ok());
    if let Some(cwd) = cwd.filter(|c| c.starts_with(&abs)) {
        return Err(output_error(
            target,
            action,
            format!(
                "it is the working folder {} or holds it; give a new folder, e.g. out/run1",
                cwd.display()
            ),
        ));
    }
    for input in inputs {
        let input_abs = resolved(input);
        if input_abs.starts_with(&abs) {
            return Err(output_error(
                target,
                action,
                format!(
                    "it holds the input {}; give a folder that holds no input, e.g. out/run1",
                    input.display()
                ),
            ));
        }
    }
    if target.exists() && !target.is_dir() {
        return Err(output_error(
            target,
            "write the output folder there",
            "a file of that name exists; give a folder name",
        ));
    }
    if let Some(file) = target.ancestors().skip(1).find(|a| a.is_file()) {
        return Err(output_error(
            target,
            "create the output folder",
            format!("{} is a file, not a folder", file.display()),
        ));
    }
    Ok(abs)
}

/// Every file under `dir` (relative paths with `/`), folders listed as `name/` when
/// empty; the manifest left out. Stops after `limit` names (a folder that is not an
/// output of ours may be huge; a few names are enough to refuse it).
fn contents(dir: &Path, limit: usize) -> io::Result<Vec<String>> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<String>, limit: usize) -> io::Result<()> {
        let mut entries: Vec<_> = fs::read_dir(dir)?.collect::<Result<_, _>>()?;
        entries.sort_by_key(|e| e.file_name());
        let before = out.len();
        for e in entries {
            if out.len() >= limit {
                return Ok(());
            }
            let path = e.path();
            let rel = path
                .strip_prefix(base)
                .unwrap_or(&path)
                .to_string_lossy()
                .replace('\\', "/");
            if rel == MANIFEST {
                continue;
            }
            let kind = e.file_type()?;
            if kind.is_dir() {
                walk(base, &path, out, limit)?;
            } else {
                out.push(rel);
            }
        }
        if out.len() == before && dir != base {
            let rel = dir.strip_prefix(base).unwrap_or(dir).to_string_lossy();
            out.push(format!("{rel}/"));
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out, limit)?;
    Ok(out)
}

/// Check that the existing folder `target` may be written by `family`: empty, or
/// holding only what a manifest of that family lists. Gives the manifest (empty for
/// a new folder).
fn check_replaceable(target: &Path, family: &str) -> Result<Manifest, CaseError> {
    if !target.exists() {
        return Ok(Manifest {
            command: family.to_string(),
            ..Manifest::default()
        });
    }
    let manifest = Manifest::read(target);
    // Enough names to tell a previous output (all listed) from anything else.
    let limit = manifest.as_ref().map_or(0, |m| m.files.len()) + 6;
    let listed = contents(target, limit).map_err(|source| CaseError::Output {
        path: target.to_path_buf(),
        action: "look into the output folder".into(),
        source,
    })?;
    if listed.is_empty() && manifest.is_none() {
        return Ok(Manifest {
            command: family.to_string(),
            ..Manifest::default()
        });
    }
    let show = |names: &[&String]| {
        let mut s: Vec<String> = names.iter().take(5).map(|n| n.to_string()).collect();
        if names.len() > 5 {
            s.push("and more".to_string());
        }
        s.join(", ")
    };
    let Some(manifest) = manifest else {
        let names: Vec<&String> = listed.iter().collect();
        return Err(output_error(
            target,
            "write the output folder",
            format!(
                "it exists and holds files stickslip did not write ({}); stickslip only \
                 replaces a folder of its own output: give a new or empty folder",
                show(&names)
            ),
        ));
    };
    if manifest.command != family {
        return Err(output_error(
            target,
            "write the output folder",
            format!(
                "it holds the output of `stickslip {}`, not of this command; give another folder",
                manifest.command
            ),
        ));
    }
    let foreign: Vec<&String> = listed
        .iter()
        .filter(|n| !manifest.files.contains(*n))
        .collect();
    if !foreign.is_empty() {
        return Err(output_error(
            target,
            "write the output folder",
            format!(
                "it holds files stickslip did not write ({}) beside an earlier output; move \
                 them away or give a new folder",
                show(&foreign)
            ),
        ));
    }
    Ok(manifest)
}

/// Is process `pid` running? (Only Linux and kin can tell; elsewhere: yes.)
fn process_alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// Remove `.NAME.partial-PID*` beside `target` left by processes that no longer run.
fn remove_stale_partials(parent: &Path, name: &str) {
    let partial = format!(".{name}.partial-");
    let previous = aside_prefix(name);
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        let (rest, is_old) = match (file.strip_prefix(&partial), file.strip_prefix(&previous)) {
            (Some(rest), _) => (rest, false),
            (None, Some(rest)) => (rest, true),
            _ => continue,
        };
        // All digits: the process's id, and nothing of the user's that shares the start.
        let Ok(pid) = rest.parse::<u32>() else {
            continue;
        };
        if pid == std::process::id() || process_alive(pid) {
            continue;
        }
        let path = e.path();
        let target = parent.join(name);
        // A previous output is a folder with its manifest: anything else of that name
        // is not ours to move or remove.
        if is_old && Manifest::read(&path).is_none() {
            continue;
        }
        if is_old && !target.exists() {
            // A commit cut off between its two renames: the previous output goes back.
            let _ = fs::rename(&path, &target);
            continue;
        }
        let _ = if path.is_dir() {
            fs::remove_dir_all(&path)
        } else {
            fs::remove_file(&path)
        };
    }
}

/// The start of the name an output folder `name` is moved to while its replacement
/// moves in: `.NAME.old-`, then the process's id.
fn aside_prefix(name: &str) -> String {
    format!(".{name}.old-")
}

/// `path` without its `.` components but a leading one (`./run/.` is `./run`).
fn normalised(path: &Path) -> PathBuf {
    path.components().collect()
}

fn parent_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn name_of(target: &Path) -> String {
    target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// An output folder that appears whole when [`OutputDir::commit`] is called, and not
/// at all if the writer is dropped before that (an error, a panic) or the process is
/// stopped by a signal (module docs).
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    temp: PathBuf,
    command: String,
    committed: bool,
}

impl OutputDir {
    /// Prepare to write the folder `target` for `command`: check that nothing of the
    /// user's is in the way and that it holds none of `inputs`, create the parent
    /// folders and the temporary folder. Fails early, before any work is done.
    pub fn create(target: &Path, command: &str, inputs: &[&Path]) -> Result<Self, CaseError> {
        // `run/.` is `run`, which is what can be renamed.
        let target = &normalised(target);
        check_place(target, inputs)?;
        check_replaceable(target, command)?;
        let parent = parent_of(target);
        let name = name_of(target);
        fs::create_dir_all(&parent).map_err(|source| CaseError::Output {
            path: target.to_path_buf(),
            action: "create the output folder".into(),
            source,
        })?;
        remove_stale_partials(&parent, &name);
        let temp = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if temp.exists() {
            fs::remove_dir_all(&temp).map_err(|source| CaseError::Output {
                path: temp.clone(),
                action: "clear an old partial folder".into(),
                source,
            })?;
        }
        register(&temp);
        fs::create_dir(&temp).map_err(|source| CaseError::Output {
            path: target.to_path_buf(),
            action: "create the output folder".into(),
            source,
        })?;
        Ok(Self {
            target: target.to_path_buf(),
            temp,
            command: command.to_string(),
            committed: false,
        })
    }

    /// The folder the output will have when committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where a file named `name` is written now (inside the temporary folder).
    pub fn path_of(&self, name: &str) -> PathBuf {
        self.temp.join(name)
    }

    /// Write the file `name` with `fill`, buffered.
    pub fn write(
        &self,
        name: &str,
        fill: impl FnOnce(&mut BufWriter<fs::File>) -> io::Result<()>,
    ) -> Result<(), CaseError> {
        let path = self.path_of(name);
        let result = fs::File::create(&path).and_then(|f| {
            let mut w = BufWriter::new(f);
            fill(&mut w)?;
            w.flush()
        });
        result.map_err(|source| CaseError::Output {
            path: self.target.join(name),
            action: format!("write {name}"),
            source,
        })
    }

    /// Write the manifest and move the finished folder into place, replacing an
    /// older output of the same command (checked again now: nothing of the user's
    /// may have arrived in it meanwhile).
    pub fn commit(mut self) -> Result<PathBuf, CaseError> {
        let fail = |action: &str, source: io::Error| CaseError::Output {
            path: self.target.clone(),
            action: action.to_string(),
            source,
        };
        let manifest = Manifest {
            command: self.command.clone(),
            files: contents(&self.temp, usize::MAX)
                .map_err(|e| fail("list the output", e))?
                .into_iter()
                .collect(),
        };
        fs::write(self.temp.join(MANIFEST), manifest.text())
            .map_err(|e| fail("write the output manifest", e))?;
        check_replaceable(&self.target, &self.command)?;
        // The previous output steps aside under a name of this process's own, never
        // one that something of the user's may have (`.NAME.old` was, and went with
        // it); a commit cut off between the renames leaves it to the next run
        // ([`remove_stale_partials`] moves it back).
        let mut old = None;
        if self.target.exists() {
            let aside = parent_of(&self.target).join(format!(
                "{}{}",
                aside_prefix(&name_of(&self.target)),
                std::process::id()
            ));
            if aside.exists() {
                return Err(fail(
                    "replace the existing output folder",
                    io::Error::new(
                        io::ErrorKind::AlreadyExists,
                        format!(
                            "{} is in the way of the previous output; move it",
                            aside.display()
                        ),
                    ),
                ));
            }
            fs::rename(&self.target, &aside)
                .map_err(|e| fail("replace the existing output folder", e))?;
            old = Some(aside);
        }
        if let Err(e) = fs::rename(&self.temp, &self.target) {
            if let Some(old) = &old {
                let _ = fs::rename(old, &self.target);
            }
            return Err(fail("move the finished output into place", e));
        }
        self.committed = true;
        unregister(&self.temp);
        if let Some(old) = old {
            // Only what the check above found listed in the old manifest is in it.
            fs::remove_dir_all(&old).map_err(|e| fail("remove the previous output folder", e))?;
        }
        Ok(self.target.clone())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.temp);
            unregister(&self.temp);
        }
    }
}

/// A folder that a command writes file by file and may come back to (a sweep's
/// resumable table, merged tables, the validation page). Each file is written
/// through a temporary file and a rename; the manifest lists every file written.
#[derive(Debug)]
pub struct WorkFolder {
    dir: PathBuf,
    manifest: Mutex<Manifest>,
}

impl WorkFolder {
    /// Open (or create) `dir` for the command family `family`, with the checks of
    /// [`OutputDir::create`].
    pub fn open(dir: &Path, family: &str, inputs: &[&Path]) -> Result<Self, CaseError> {
        let dir = &normalised(dir);
        check_place(dir, inputs)?;
        let manifest = check_replaceable(dir, family)?;
        fs::create_dir_all(dir).map_err(|source| CaseError::Output {
            path: dir.to_path_buf(),
            action: "create the output folder".into(),
            source,
        })?;
        let folder = Self {
            dir: dir.to_path_buf(),
            manifest: Mutex::new(manifest),
        };
        folder.save_manifest()?;
        Ok(folder)
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The path of `name` in the folder.
    pub fn path_of(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    fn save_manifest(&self) -> Result<(), CaseError> {
        let text = self
            .manifest
            .lock()
            .map_err(|_| output_error(&self.dir, "write the output manifest", "a thread panicked"))?
            .text();
        write_atomic(&self.dir.join(MANIFEST), text.as_bytes())
    }

    /// Note that `name` is (about to be) written here by this command.
    pub fn claim(&self, name: &str) -> Result<PathBuf, CaseError> {
        let added = self
            .manifest
            .lock()
            .map_err(|_| output_error(&self.dir, "write the output manifest", "a thread panicked"))?
            .files
            .insert(name.to_string());
        if added {
            self.save_manifest()?;
        }
        Ok(self.path_of(name))
    }

    /// Write the whole file `name` (temporary file, then rename).
    pub fn write(&self, name: &str, contents: &[u8]) -> Result<PathBuf, CaseError> {
        let path = self.claim(name)?;
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent).map_err(|source| CaseError::Output {
                path: parent.to_path_buf(),
                action: "create a folder for the output".into(),
                source,
            })?;
        }
        write_atomic(&path, contents)?;
        Ok(path)
    }
}

/// Write `contents` to `path` through `.NAME.partial-PID` beside it and a rename, so
/// that a reader never sees half a file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), CaseError> {
    let parent = parent_of(path);
    let name = name_of(path);
    remove_stale_partials(&parent, &name);
    let temp = parent.join(format!(".{name}.partial-{}", std::process::id()));
    register(&temp);
    let result = fs::write(&temp, contents).and_then(|()| fs::rename(&temp, path));
    if result.is_err() {
        let _ = fs::remove_file(&temp);
    }
    unregister(&temp);
    result.map_err(|source| CaseError::Output {
        path: path.to_path_buf(),
        action: format!("write {name}"),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The registry of partial folders is one per process: the tests that create
    /// output folders take turns.
    static SERIAL: Mutex<()> = Mutex::new(());

    fn serial() -> std::sync::MutexGuard<'static, ()> {
        SERIAL.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("stickslip-folder-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn message(r: Result<impl std::fmt::Debug, CaseError>) -> String {
        r.unwrap_err().to_string()
    }

    #[test]
    fn folder_appears_whole_or_not_at_all_and_replaces_only_its_own() {
        let _serial = serial();
        let base = scratch("outdir");
        let target = base.join("a/b/run");
        {
            let out = OutputDir::create(&target, "simulate", &[]).unwrap();
            out.write("x.txt", |w| writeln!(w, "one")).unwrap();
            // dropped without commit
        }
        assert!(!target.exists());
        assert_eq!(
            fs::read_dir(base.join("a/b")).unwrap().count(),
            0,
            "temp removed"
        );
        let out = OutputDir::create(&target, "simulate", &[]).unwrap();
        out.write("x.txt", |w| writeln!(w, "two")).unwrap();
        out.commit().unwrap();
        assert_eq!(fs::read_to_string(target.join("x.txt")).unwrap(), "two\n");
        // A previous output of the same command is replaced.
        let out = OutputDir::create(&target, "simulate", &[]).unwrap();
        out.write("y.txt", |w| writeln!(w, "three")).unwrap();
        out.commit().unwrap();
        assert!(!target.join("x.txt").exists());
        assert!(target.join("y.txt").exists());
        assert_eq!(fs::read_dir(base.join("a/b")).unwrap().count(), 1);
        // Not by another command.
        let err = message(OutputDir::create(&target, "bode", &[]));
        assert!(err.contains("output of `stickslip simulate`"), "{err}");
        // Not when a file of the user's has joined it.
        fs::write(target.join("notes.txt"), "mine").unwrap();
        let err = message(OutputDir::create(&target, "simulate", &[]));
        assert!(
            err.contains("notes.txt") && err.contains("did not write"),
            "{err}"
        );
        assert_eq!(
            fs::read_to_string(target.join("notes.txt")).unwrap(),
            "mine"
        );
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn never_replaces_a_folder_of_the_users() {
        let _serial = serial();
        let base = scratch("users");
        let dir = base.join("mine");
        fs::create_dir_all(dir.join("sub")).unwrap();
        fs::write(dir.join("case.toml"), "x").unwrap();
        fs::write(dir.join("sub/rig.csv"), "y").unwrap();
        let err = message(OutputDir::create(&dir, "simulate", &[]));
        assert!(
            err.contains("case.toml") && err.contains("sub/rig.csv"),
            "{err}"
        );
        // An input inside, or the folder of an input.
        let err = message(OutputDir::create(
            &dir,
            "simulate",
            &[&dir.join("case.toml")],
        ));
        assert!(err.contains("holds the input"), "{err}");
        let err = message(OutputDir::create(&base, "fit", &[&dir.join("sub/rig.csv")]));
        assert!(err.contains("holds the input"), "{err}");
        // The input given with `..` in its path.
        let twisted = dir.join("sub/../case.toml");
        let err = message(OutputDir::create(&dir, "simulate", &[&twisted]));
        assert!(err.contains("holds the input"), "{err}");
        // An empty folder is fine.
        let empty = base.join("empty");
        fs::create_dir(&empty).unwrap();
        OutputDir::create(&empty, "simulate", &[])
            .unwrap()
            .commit()
            .unwrap();
        assert!(empty.join(MANIFEST).exists());
        assert_eq!(fs::read_to_string(dir.join("case.toml")).unwrap(), "x");
        fs::remove_dir_all(&base).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn refuses_a_symlink_and_the_working_folder() {
        let _serial = serial();
        let base = scratch("link");
        fs::create_dir(base.join("real")).unwrap();
        std::os::unix::fs::symlink(base.join("real"), base.join("link")).unwrap();
        let err = message(OutputDir::create(&base.join("link"), "simulate", &[]));
        assert!(err.contains("symbolic link"), "{err}");
        assert!(base.join("link").is_symlink());
        let cwd = std::env::current_dir().unwrap();
        let err = message(OutputDir::create(&cwd, "simulate", &[]));
        assert!(err.contains("working folder"), "{err}");
        let err = message(OutputDir::create(&cwd.join(".."), "simulate", &[]));
        assert!(
            err.contains("`.`, `..`") || err.contains("working folder"),
            "{err}"
        );
        let parent = cwd.parent().unwrap().to_path_buf();
        let err = message(OutputDir::create(&parent, "simulate", &[]));
        assert!(err.contains("working folder"), "{err}");
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn refuses_a_folder_under_a_file() {
        let _serial = serial();
        let base = scratch("underfile");
        fs::write(base.join("file"), "x").unwrap();
        let err = message(OutputDir::create(&base.join("file"), "simulate", &[]));
        assert!(err.contains("a file of that name exists"), "{err}");
        let err = message(OutputDir::create(&base.join("file/run"), "simulate", &[]));
        assert!(err.contains("file is a file, not a folder"), "{err}");
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn leftovers_of_dead_processes_are_removed_and_signals_clean_up() {
        let _serial = serial();
        let base = scratch("stale");
        // No process has a pid this large (Linux caps pids at 2^22).
        let stale = base.join(".run.partial-999999999");
        fs::create_dir(&stale).unwrap();
        fs::write(stale.join("trend.csv"), "half").unwrap();
        let out = OutputDir::create(&base.join("run"), "simulate", &[]).unwrap();
        if Path::new("/proc").is_dir() {
            assert!(!stale.exists(), "stale partial folder removed");
        }
        let temp = out.path_of("");
        assert!(temp.exists());
        remove_partials();
        assert!(
            !temp.exists(),
            "signal handler's cleanup removes the partial folder"
        );
        drop(out);
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn a_users_folder_or_file_named_like_the_previous_outputs_is_left_alone() {
        let _serial = serial();
        let base = scratch("old");
        let target = base.join("run");
        // `.run.old` was where the previous output stepped aside, and it was removed
        // whoever had made it: here it holds the user's case.
        let users = base.join(".run.old");
        fs::create_dir(&users).unwrap();
        fs::write(users.join("case.toml"), "mine").unwrap();
        for k in 0..2 {
            let out = OutputDir::create(&target, "simulate", &[]).unwrap();
            out.write("x.txt", |w| writeln!(w, "{k}")).unwrap();
            out.commit().unwrap();
            assert_eq!(
                fs::read_to_string(target.join("x.txt")).unwrap(),
                format!("{k}\n")
            );
            assert_eq!(fs::read_to_string(users.join("case.toml")).unwrap(), "mine");
        }
        // A file of that name, which made the replacement fail after the output moved in.
        fs::remove_dir_all(&users).unwrap();
        fs::write(&users, "mine").unwrap();
        let out = OutputDir::create(&target, "simulate", &[]).unwrap();
        out.write("y.txt", |w| writeln!(w, "two")).unwrap();
        out.commit().unwrap();
        assert!(target.join("y.txt").exists() && !target.join("x.txt").exists());
        assert_eq!(fs::read_to_string(&users).unwrap(), "mine");
        let names: Vec<String> = fs::read_dir(&base)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn an_output_named_with_a_trailing_dot_is_replaced_as_the_folder_itself() {
        let _serial = serial();
        let base = scratch("dot");
        let target = base.join("run");
        for k in 0..2 {
            // The second replaced `run/.`, which cannot be renamed (EBUSY), after the run.
            let out = OutputDir::create(&target.join("."), "simulate", &[]).unwrap();
            assert_eq!(out.target(), target);
            out.write("x.txt", |w| writeln!(w, "{k}")).unwrap();
            out.commit().unwrap();
        }
        assert_eq!(fs::read_to_string(target.join("x.txt")).unwrap(), "1\n");
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn a_previous_output_left_aside_by_a_dead_process_goes_back_or_goes() {
        let _serial = serial();
        let base = scratch("aside");
        let target = base.join("run");
        let out = OutputDir::create(&target, "simulate", &[]).unwrap();
        out.write("x.txt", |w| writeln!(w, "previous")).unwrap();
        out.commit().unwrap();
        // A commit cut off between its renames (a pid no process has).
        let aside = base.join(".run.old-999999999");
        fs::rename(&target, &aside).unwrap();
        let out = OutputDir::create(&target, "simulate", &[]).unwrap();
        if Path::new("/proc").is_dir() {
            assert_eq!(
                fs::read_to_string(target.join("x.txt")).unwrap(),
                "previous\n",
                "moved back"
            );
            assert!(!aside.exists());
        }
        drop(out);
        // With the output in place again, a leftover is removed; a folder of that name
        // without a manifest is not ours, and stays.
        fs::create_dir(&aside).unwrap();
        fs::write(aside.join("notes.txt"), "mine").unwrap();
        let foreign = OutputDir::create(&target, "simulate", &[]).unwrap();
        drop(foreign);
        assert_eq!(fs::read_to_string(aside.join("notes.txt")).unwrap(), "mine");
        fs::remove_file(aside.join("notes.txt")).unwrap();
        fs::write(
            aside.join(MANIFEST),
            Manifest {
                command: "simulate".into(),
                files: Default::default(),
            }
            .text(),
        )
        .unwrap();
        let again = OutputDir::create(&target, "simulate", &[]).unwrap();
        if Path::new("/proc").is_dir() {
            assert!(!aside.exists(), "a leftover of ours removed");
        }
        drop(again);
        fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn work_folders_keep_their_manifest() {
        let _serial = serial();
        let base = scratch("work");
        let dir = base.join("sweep");
        let f = WorkFolder::open(&dir, "sweep", &[]).unwrap();
        f.write("sweep.csv", b"a\n").unwrap();
        drop(f);
        let f = WorkFolder::open(&dir, "sweep", &[]).unwrap();
        f.write("sweep.png", b"p").unwrap();
        fs::write(dir.join("mine.txt"), "x").unwrap();
        let err = message(WorkFolder::open(&dir, "sweep", &[]));
        assert!(err.contains("mine.txt"), "{err}");
        let err = message(WorkFolder::open(&dir, "validation", &[]));
        assert!(err.contains("stickslip sweep"), "{err}");
        fs::remove_dir_all(&base).unwrap();
    }
}
