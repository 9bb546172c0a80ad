//! The one writer of a run's folder: `trajectory.csv` (full-precision floats, one row per
//! controller step), `summary.json` and the figures, each PNG and SVG:
//!
//! * `path`: the first two outputs in their plane, reference and tracked point (robots with
//!   at least two outputs);
//! * `errors`: each output's error over time;
//! * `outputs`: each further output (3…K) and its reference over time (e.g. arm joints);
//! * `lambda`: each constraint force `λ_j` (eq. 1), with the friction limits `±μ N_j` where the
//!   wheel loads are known;
//! * `extras`: the robot's extra columns over time (e.g. the end effector's position).
//!
//! Nothing written is half-written, and a folder never mixes two runs:
//!
//! * every file is written to a temporary name beside it and renamed into place
//!   ([`write_file_atomically`]), so a reader sees the old file or the complete new one;
//! * a run's folder is written whole into a fresh hidden folder beside it and swapped in
//!   ([`write_dir_atomically`]): an interrupted or failed write leaves the previous complete
//!   run (or nothing, when there was none), and the error says which. A folder that holds
//!   anything but a run's files is refused, never emptied.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::Error;
use crate::plot::{Panel, Series, plot_panels};
use crate::runner::{Run, Summary};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The temporary name [`write_file_atomically`] writes `path` under: hidden, in the same
/// folder, with this process's id, and with `path`'s extension (the PNG encoder picks the
/// format by extension).
pub fn temporary_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()))
}

/// Writes `path` through `write` into a temporary file in the same folder, then renames it
/// into place (a reader sees the old file or the complete new one, never a partial one). On
/// failure (a full disk, an error of `write`) the temporary file is removed and the file under
/// `path`, if any, is left as it was.
pub fn write_file_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), Error> {
    let tmp = temporary_name(path);
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        let kept = if path.exists() {
            "the file there was left as it was"
        } else {
            "nothing was written"
        };
        return Err(io_err(path, format!("{e} ({kept})")));
    }
    Ok(())
}

/// Renders a file with `render(tmp)` (a backend that writes to a path of its own, e.g. the
/// PNG encoder) at the [`temporary_name`] of `path`, then renames it into place; on failure
/// the temporary file is removed.
pub fn render_file_atomically<E>(
    path: &Path,
    render: impl FnOnce(&Path) -> Result<(), E>,
    rename_failed: impl FnOnce(std::io::Error) -> E,
) -> Result<(), E> {
    let tmp = temporary_name(path);
    let result = render(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(rename_failed));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// An error of kind `Interrupted` once an interrupt arrived ([`crate::progress::interrupted`]):
/// long writes check it between rows and figures.
fn stop_if_interrupted() -> std::io::Result<()> {
    if crate::progress::interrupted() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::Interrupted,
            "interrupted",
        ));
    }
    Ok(())
}

/// Writes `trajectory.csv` to `w`: the run's column names, then its rows at full precision.
pub fn trajectory_to(w: impl Write, run: &Run) -> std::io::Result<()> {
    let mut c = csv::Writer::from_writer(w);
    c.write_record(&run.columns)?;
    let mut row: Vec<String> = Vec::with_capacity(run.columns.len());
    for (i, r) in run.rows().enumerate() {
        if i % 4096 == 0 {
            stop_if_interrupted()?;
        }
        row.clear();
        row.extend(r.iter().map(f64::to_string));
        c.write_record(&row)?;
    }
    c.flush()
}

/// Writes `trajectory.csv` (atomically): the run's column names, then its rows at full
/// precision.
pub fn write_trajectory(path: &Path, run: &Run) -> Result<(), Error> {
    write_file_atomically(path, |w| trajectory_to(w, run))
}

/// Writes `summary.json` (pretty-printed, non-finite values as `null`).
pub fn write_summary(path: &Path, summary: &Summary) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(summary).map_err(|e| io_err(path, e))?;
    write_file_atomically(path, |w| writeln!(w, "{text}"))
}

/// The figures of a run's folder (each as `.png` and `.svg`).
pub const RUN_FIGURES: [&str; 5] = ["path", "errors", "outputs", "extras", "lambda"];

/// Whether `name` is a file [`write_run`] writes (or a temporary file of an older writer).
pub fn is_run_file(name: &str) -> bool {
    if name == "trajectory.csv" || name == "summary.json" {
        return true;
    }
    if name.starts_with('.') && name.contains(".tmp-") {
        return true;
    }
    let Some((stem, ext)) = name.rsplit_once('.') else {
        return false;
    };
    (ext == "png" || ext == "svg") && RUN_FIGURES.contains(&stem)
}

/// The entry of `dir` (recursively, `own(relative path, is_dir)` deciding) that is not the
/// writer's own, if any.
fn foreign_entry(
    dir: &Path,
    rel: &Path,
    own: &dyn Fn(&Path, bool) -> bool,
) -> Result<Option<PathBuf>, Error> {
    let entries = std::fs::read_dir(dir).map_err(|e| io_err(dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| io_err(dir, e))?;
        let rel = rel.join(entry.file_name());
        let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
        if !own(&rel, is_dir) {
            return Ok(Some(rel));
        }
        if is_dir && let Some(f) = foreign_entry(&entry.path(), &rel, own)? {
            return Ok(Some(f));
        }
    }
    Ok(None)
}

/// Swaps the folders `a` and `b` in one step where the system can (Linux `renameat2` with
/// `RENAME_EXCHANGE`); returns `false` where it cannot.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let (Ok(ca), Ok(cb)) = (
        std::ffi::CString::new(a.as_os_str().as_bytes()),
        std::ffi::CString::new(b.as_os_str().as_bytes()),
    ) else {
        return false;
    };
    // SAFETY: two valid NUL-terminated paths, relative to the working directory.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    rc == 0
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> bool {
    false
}

/// Whether the process `pid` is gone (Linux: no `/proc/<pid>`; elsewhere never known).
fn process_gone(pid: u32) -> bool {
    cfg!(target_os = "linux") && !Path::new(&format!("/proc/{pid}")).exists()
}

/// Cleans up after a writer of `dir` that was killed (a second interrupt, a crash): its fresh
/// folder `.<name>.new-<pid>` is removed, and its `.<name>.old-<pid>` (the previous run, moved
/// aside just before the swap) is put back if `dir` is missing, else removed.
fn recover_stale(parent: &Path, name: &str, dir: &Path) -> Result<(), Error> {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = file.strip_prefix(&format!(".{name}.")) else {
            continue;
        };
        let (kind, pid) = match rest.split_once('-') {
            Some((k @ ("new" | "old"), p)) => match p.parse::<u32>() {
                Ok(p) => (k, p),
                Err(_) => continue,
            },
            _ => continue,
        };
        if pid == std::process::id() || !process_gone(pid) {
            continue;
        }
        let path = entry.path();
        if kind == "old" && !dir.exists() {
            std::fs::rename(&path, dir).map_err(|e| io_err(&path, e))?;
            eprintln!(
                "pfaff: warning: {}: put back the previous run, which an interrupted writer \
                 had left in {}",
                dir.display(),
                path.display()
            );
        } else {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
    Ok(())
}

/// Writes the folder `dir` whole: `write(stage)` fills a fresh hidden folder beside `dir`
/// (`.<name>.new-<pid>`), which then replaces `dir` (an atomic exchange on Linux; elsewhere
/// two renames, between which `dir` is briefly absent). `own(relative path, is_dir)` says
/// which entries of an existing `dir` the writer may replace: a folder holding anything else
/// is refused and left alone. If `write` fails or an interrupt arrives
/// ([`crate::progress::interrupted`]) the fresh folder is removed and `dir` is left as it was;
/// the error says so.
pub fn write_dir_atomically(
    dir: &Path,
    own: &dyn Fn(&Path, bool) -> bool,
    write: impl FnOnce(&Path) -> Result<(), Error>,
) -> Result<(), Error> {
    let dir: PathBuf = match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => {
            std::fs::canonicalize(dir).map_err(|e| io_err(dir, e))?
        }
        _ => dir.to_path_buf(),
    };
    let exists = match std::fs::metadata(&dir) {
        Ok(m) if m.is_dir() => true,
        Ok(_) => return Err(io_err(&dir, "is a file, not a folder")),
        Err(_) => false,
    };
    if exists && let Some(f) = foreign_entry(&dir, Path::new(""), own)? {
        return Err(io_err(
            &dir,
            format!(
                "holds `{}`, which is not a file pfaff writes there; pfaff replaces the whole \
                 folder, so give a new or empty folder (nothing was written)",
                f.display()
            ),
        ));
    }
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| io_err(&dir, "has no folder name"))?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| io_err(&parent, e))?;
    recover_stale(&parent, &name, &dir)?;
    let pid = std::process::id();
    let stage = parent.join(format!(".{name}.new-{pid}"));
    let _ = std::fs::remove_dir_all(&stage);
    std::fs::create_dir(&stage).map_err(|e| io_err(&stage, e))?;
    let kept = if exists {
        "the folder holds the previous run as it was"
    } else {
        "nothing was written there"
    };
    let fail = |e: Error, stage: &Path| -> Error {
        let _ = std::fs::remove_dir_all(stage);
        let text = e
            .to_string()
            .replace(&stage.display().to_string(), &dir.display().to_string())
            .replace(" (nothing was written)", "");
        io_err(&dir, format!("not written: {text}; {kept}"))
    };
    let written = write(&stage);
    if crate::progress::interrupted() {
        let _ = std::fs::remove_dir_all(&stage);
        return Err(io_err(
            &dir,
            format!("interrupted before it was written; {kept}"),
        ));
    }
    if let Err(e) = written {
        return Err(fail(e, &stage));
    }
    if !exists {
        match std::fs::rename(&stage, &dir) {
            Ok(()) => return Ok(()),
            // Another writer made `dir` meanwhile: replace it as a second run would, if it
            // holds only what this writer may replace.
            Err(_) if dir.is_dir() && foreign_entry(&dir, Path::new(""), own)?.is_none() => {}
            Err(e) => return Err(fail(io_err(&dir, e), &stage)),
        }
    }
    if exchange(&stage, &dir) {
        // `stage` now holds the previous run.
        let _ = std::fs::remove_dir_all(&stage);
        return Ok(());
    }
    let old = parent.join(format!(".{name}.old-{pid}"));
    let _ = std::fs::remove_dir_all(&old);
    std::fs::rename(&dir, &old).map_err(|e| fail(io_err(&dir, e), &stage))?;
    if let Err(e) = std::fs::rename(&stage, &dir) {
        let back = std::fs::rename(&old, &dir);
        let e = fail(io_err(&dir, e), &stage);
        return match back {
            Ok(()) => Err(e),
            Err(b) => Err(io_err(
                &dir,
                format!(
                    "{e}; the previous run could not be put back ({b}): it is in {}",
                    old.display()
                ),
            )),
        };
    }
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

/// Writes a run's folder `dir` whole ([`write_dir_atomically`]): `trajectory.csv`,
/// `summary.json` and the figures of the module documentation. A `dir` holding files other
/// than a run's ([`is_run_file`]) is refused.
pub fn write_run(dir: &Path, run: &Run) -> Result<(), Error> {
    let own = |rel: &Path, is_dir: bool| {
        !is_dir && rel.components().count() == 1 && rel.to_str().is_some_and(is_run_file)
    };
    write_dir_atomically(dir, &own, |stage| write_run_files(stage, run))
}

/// Writes a run's files into the existing folder `dir`, each atomically (what
/// [`write_run`] does in its fresh folder).
pub fn write_run_files(dir: &Path, run: &Run) -> Result<(), Error> {
    write_trajectory(&dir.join("trajectory.csv"), run)?;
    write_summary(&dir.join("summary.json"), &run.summary)?;
    if run.is_empty() {
        return Ok(());
    }
    write_figures(dir, run)
}

fn write_figures(dir: &Path, run: &Run) -> Result<(), Error> {
    let l = &run.layout;
    let [_, yr0, e0, _, _, x0, lam0] = l.starts();
    let robot = &run.summary.robot;
    let outputs = &run.summary.outputs;
    let t = run.column_at(0);
    let over_t = |c: usize| -> Vec<(f64, f64)> { run.rows().map(|r| (r[0], r[c])).collect() };
    let panel = |caption: String, y_label: &str, series: Vec<Series>| Panel {
        caption,
        x_label: "t [s]".into(),
        y_label: y_label.into(),
        series,
        equal_aspect: false,
    };
    let line = |name: &str, points: Vec<(f64, f64)>, reference: bool| Series {
        name: name.to_owned(),
        points,
        reference,
    };
    if l.outputs >= 2 {
        let (a, b) = (&outputs[0], &outputs[1]);
        stop_if_interrupted().map_err(|e| io_err(dir, e))?;
        plot_panels(
            &dir.join("path"),
            &format!("{robot}: tracked point"),
            &[Panel {
                caption: format!("{a}-{b} plane"),
                x_label: format!("{a} [m]"),
                y_label: format!("{b} [m]"),
                series: vec![
                    line(
                        "reference",
                        run.rows().map(|r| (r[yr0], r[yr0 + 1])).collect(),
                        true,
                    ),
                    line(
                        "tracked point",
                        run.rows()
                            .map(|r| (r[yr0] + r[e0], r[yr0 + 1] + r[e0 + 1]))
                            .collect(),
                        false,
                    ),
                ],
                equal_aspect: true,
            }],
        )?;
    }
    let errors: Vec<Panel> = outputs
        .iter()
        .enumerate()
        .map(|(j, o)| {
            panel(
                format!("e_{o}"),
                "error",
                vec![line(&format!("e_{o}"), over_t(e0 + j), false)],
            )
        })
        .collect();
    stop_if_interrupted().map_err(|e| io_err(dir, e))?;
    plot_panels(
        &dir.join("errors"),
        &format!("{robot}: tracking errors"),
        &errors,
    )?;
    if l.outputs > 2 {
        let panels: Vec<Panel> = (2..l.outputs)
            .map(|j| {
                let o = &outputs[j];
                panel(
                    o.clone(),
                    "output",
                    vec![
                        line("reference", over_t(yr0 + j), true),
                        line(
                            o,
                            run.rows().map(|r| (r[0], r[yr0 + j] + r[e0 + j])).collect(),
                            false,
                        ),
                    ],
                )
            })
            .collect();
        stop_if_interrupted().map_err(|e| io_err(dir, e))?;
        plot_panels(
            &dir.join("outputs"),
            &format!("{robot}: outputs and their references"),
            &panels,
        )?;
    }
    if l.extras > 0 {
        let panels: Vec<Panel> = (0..l.extras)
            .map(|j| {
                let name = &run.columns[x0 + j];
                panel(name.clone(), name, vec![line(name, over_t(x0 + j), false)])
            })
            .collect();
        stop_if_interrupted().map_err(|e| io_err(dir, e))?;
        plot_panels(
            &dir.join("extras"),
            &format!("{robot}: extra columns"),
            &panels,
        )?;
    }
    let any_lambda = run
        .rows()
        .any(|r| r[lam0..lam0 + l.lambda].iter().any(|v| v.is_finite()));
    if l.lambda > 0 && any_lambda {
        let (t0, t1) = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        );
        let mu = run.summary.mu;
        let panels: Vec<Panel> = (0..l.lambda)
            .map(|j| {
                let name = format!("lambda{}", j + 1);
                let mut series = vec![line(&name, over_t(lam0 + j), false)];
                let caption = match run.summary.wheel_loads.as_ref().and_then(|w| w.get(j)) {
                    Some(n) => {
                        let limit = mu * n;
                        series.push(line("+mu N", vec![(t0, limit), (t1, limit)], true));
                        series.push(line("-mu N", vec![(t0, -limit), (t1, -limit)], true));
                        format!("{name}, friction limit mu N = {limit:.1} N")
                    }
                    None => name.clone(),
                };
                Panel {
                    caption,
                    x_label: "t [s]".into(),
                    y_label: "force [N]".into(),
                    series,
                    equal_aspect: false,
                }
            })
            .collect();
        stop_if_interrupted().map_err(|e| io_err(dir, e))?;
        plot_panels(
            &dir.join("lambda"),
            &format!("{robot}: constraint forces and the friction limit"),
            &panels,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that takes `left` bytes, then fails as a full disk does.
    struct FailAfter<W> {
        inner: W,
        left: usize,
    }

    impl<W: Write> Write for FailAfter<W> {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.left == 0 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "No space left on device",
                ));
            }
            let n = buf.len().min(self.left);
            self.left -= n;
            self.inner.write(&buf[..n])
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.inner.flush()
        }
    }

    fn temp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("pfaff-write-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// The names and bytes of every file under `dir`, sorted.
    fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    }

    /// 200 bytes of a CSV, then the disk is full.
    fn rows_until_full(w: impl Write) -> std::io::Result<()> {
        let mut c = csv::Writer::from_writer(FailAfter {
            inner: w,
            left: 200,
        });
        for i in 0..1000 {
            c.write_record([i.to_string(), (i as f64 / 7.0).to_string()])?;
        }
        c.flush()
    }

    #[test]
    fn a_full_disk_leaves_the_old_file_and_no_temporary_one() {
        let dir = temp("full-file");
        let path = dir.join("trajectory.csv");
        std::fs::write(&path, "t\n0\n").unwrap();
        let err = write_file_atomically(&path, |w| rows_until_full(w)).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("No space left on device"), "{text}");
        assert!(text.contains("trajectory.csv"), "{text}");
        assert!(text.contains("left as it was"), "{text}");
        assert_eq!(
            snapshot(&dir),
            vec![("trajectory.csv".into(), b"t\n0\n".to_vec())]
        );
        // No file before: none after, and the message says nothing was written.
        let fresh = dir.join("summary.json");
        let err = write_file_atomically(&fresh, |w| rows_until_full(w)).unwrap_err();
        assert!(err.to_string().contains("nothing was written"), "{err}");
        assert!(!fresh.exists());
        assert_eq!(snapshot(&dir).len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_folder_write_leaves_the_previous_run_whole() {
        let root = temp("full-dir");
        let dir = root.join("run");
        let own = |rel: &Path, is_dir: bool| !is_dir && rel.to_str().is_some_and(is_run_file);
        write_dir_atomically(&dir, &own, |stage| {
            std::fs::write(stage.join("trajectory.csv"), "t\n1\n").unwrap();
            std::fs::write(stage.join("summary.json"), "{}\n").unwrap();
            std::fs::write(stage.join("outputs.png"), "old figure").unwrap();
            Ok(())
        })
        .unwrap();
        let before = snapshot(&dir);
        assert_eq!(before.len(), 3);
        // The second run's CSV fills the disk after 200 bytes.
        let err = write_dir_atomically(&dir, &own, |stage| {
            write_file_atomically(&stage.join("trajectory.csv"), |w| rows_until_full(w))
        })
        .unwrap_err();
        let text = err.to_string();
        assert!(text.contains("No space left on device"), "{text}");
        assert!(text.contains("holds the previous run as it was"), "{text}");
        assert!(
            !text.contains(".new-"),
            "the message names the staging folder: {text}"
        );
        assert_eq!(snapshot(&dir), before);
        // Nothing but the run's folder is left beside it.
        let beside: Vec<_> = std::fs::read_dir(&root)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(beside, vec![std::ffi::OsString::from("run")]);
        // A complete second run replaces the whole folder: no figure of the first remains.
        write_dir_atomically(&dir, &own, |stage| {
            std::fs::write(stage.join("trajectory.csv"), "t\n2\n").unwrap();
            Ok(())
        })
        .unwrap();
        assert_eq!(
            snapshot(&dir),
            vec![("trajectory.csv".into(), b"t\n2\n".to_vec())]
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_folder_with_other_files_is_refused_and_left_alone() {
        let dir = temp("foreign");
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        std::fs::write(dir.join("trajectory.csv"), "t\n").unwrap();
        let own = |rel: &Path, is_dir: bool| !is_dir && rel.to_str().is_some_and(is_run_file);
        let err = write_dir_atomically(&dir, &own, |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("notes.txt"), "{err}");
        assert_eq!(snapshot(&dir).len(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_trajectory_onto_dev_full_is_an_error_not_a_panic() {
        let Ok(file) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
            return;
        };
        let robot = crate::registry::Registry::builtin()
            .build("paper-wmr", &Default::default())
            .unwrap();
        let mut s = robot.scenario(None).unwrap();
        s.t_end = 2.0;
        let run = robot
            .simulate(&s, crate::scenario::ControllerKind::RobustAfl)
            .unwrap();
        let err = trajectory_to(file, &run).unwrap_err();
        assert!(err.to_string().contains("No space left on device"), "{err}");
    }

    #[test]
    fn temporary_names_keep_the_extension() {
        let t = temporary_name(Path::new("out/errors.png"));
        assert_eq!(t.extension().and_then(|e| e.to_str()), Some("png"));
        assert!(
            t.file_name()
                .unwrap()
                .to_str()
                .unwrap()
                .starts_with(".errors.png.tmp-")
        );
        assert!(is_run_file("lambda.svg") && is_run_file("summary.json"));
        assert!(!is_run_file("notes.txt") && !is_run_file("fig2_paper-text.png"));
    }
}
