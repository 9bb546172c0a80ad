//! Issue 21, rows 2, 3 and 9 through the `pfaff` binary: a failed or interrupted run leaves the
//! previous complete run (or nothing) and says so, a run's folder never mixes two runs,
//! `sweep-merge` refuses shards that do not belong together, naming the files, and long or
//! empty work is visible (progress lines, empty-window warnings, the `--seed-count` limit).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn pfaff_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run pfaff")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pfaff-outputs-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 1 and exactly one `pfaff: error:` line on stderr; returns that line.
fn one_error(o: &Output) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "stderr: {err}");
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("pfaff: error:"))
        .collect();
    assert_eq!(lines.len(), 1, "stderr: {err}");
    lines[0].to_string()
}

/// Every file under `dir` (relative name, bytes), sorted.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect();
    v.sort();
    v
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Starts `pfaff simulate --t-end 40000 --out OUT --progress`, waits until its first progress
/// line shows it is running, sends SIGINT and waits for it to end.
#[cfg(unix)]
fn interrupt_long_run(cwd: &Path, out: &str) -> Output {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .current_dir(cwd)
        .args(["simulate", "--t-end", "40000", "--out", out, "--progress"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = child.stderr.take().unwrap();
    // Read stderr until the first progress line (about 2 s in), then interrupt.
    let mut seen = Vec::new();
    let started = Instant::now();
    let mut buf = [0u8; 256];
    while !String::from_utf8_lossy(&seen).contains("pfaff: progress: simulate") {
        let n = err.read(&mut buf).unwrap();
        assert!(
            n > 0,
            "pfaff ended before its first progress line: {}",
            String::from_utf8_lossy(&seen)
        );
        seen.extend_from_slice(&buf[..n]);
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no progress line"
        );
    }
    let pid = child.id() as libc::pid_t;
    // SAFETY: `pid` is our own child, still running (its stderr is open).
    assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0);
    let mut rest = Vec::new();
    err.read_to_end(&mut rest).unwrap();
    seen.extend(rest);
    let mut out_bytes = Vec::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_end(&mut out_bytes)
        .unwrap();
    let status = child.wait().unwrap();
    Output {
        status,
        stdout: out_bytes,
        stderr: seen,
    }
}

/// Row 2: `simulate --t-end 30 --out D`, then `simulate --t-end 40000 --out D` interrupted
/// (SIGINT) leaves D exactly as the first run wrote it, with nothing beside it, and says so;
/// an interrupted first run into a new folder leaves nothing.
#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_the_previous_complete_run() {
    let cwd = temp_dir("sigint");
    let first = pfaff_in(&cwd, &["simulate", "--t-end", "30", "--out", "D"]);
    assert!(first.status.success(), "{}", stderr(&first));
    let before = snapshot(&cwd.join("D"));
    assert!(before.iter().any(|(n, _)| n == "trajectory.csv"));
    assert!(before.iter().any(|(n, _)| n == "summary.json"));
    let o = interrupt_long_run(&cwd, "D");
    let line = one_error(&o);
    assert!(line.contains("interrupted"), "{line}");
    assert!(line.contains("holds the previous run as it was"), "{line}");
    assert_eq!(snapshot(&cwd.join("D")), before, "D changed");
    assert_eq!(
        names(&cwd),
        vec!["D".to_string()],
        "something was left beside D"
    );
    // No previous run: nothing at all.
    let o = interrupt_long_run(&cwd, "E");
    let line = one_error(&o);
    assert!(line.contains("nothing was written there"), "{line}");
    assert_eq!(names(&cwd), vec!["D".to_string()]);
    std::fs::remove_dir_all(&cwd).unwrap();
}

/// Row 2: a run's folder never mixes two runs: after a mobile-manipulator run (with `outputs`
/// and `extras` figures) a paper-wmr run into the same folder leaves only paper-wmr's files.
#[test]
fn a_second_run_replaces_the_first_whole() {
    let cwd = temp_dir("mix");
    let a = pfaff_in(
        &cwd,
        &[
            "simulate",
            "--robot",
            "mobile-manipulator",
            "--t-end",
            "1",
            "--out",
            "D",
        ],
    );
    assert!(a.status.success(), "{}", stderr(&a));
    assert!(names(&cwd.join("D")).contains(&"outputs.png".to_string()));
    let b = pfaff_in(&cwd, &["simulate", "--t-end", "1", "--out", "D"]);
    assert!(b.status.success(), "{}", stderr(&b));
    let want = [
        "errors.png",
        "errors.svg",
        "lambda.png",
        "lambda.svg",
        "path.png",
        "path.svg",
        "summary.json",
        "trajectory.csv",
    ];
    assert_eq!(names(&cwd.join("D")), want);
    let summary = std::fs::read_to_string(cwd.join("D/summary.json")).unwrap();
    assert!(summary.contains("\"robot\": \"paper-wmr\""), "{summary}");
    assert_eq!(names(&cwd), vec!["D".to_string()]);
    // A folder holding a file of the user's is refused and left alone.
    std::fs::write(cwd.join("D/notes.txt"), "mine").unwrap();
    let before = snapshot(&cwd.join("D"));
    let line = one_error(&pfaff_in(&cwd, &["simulate", "--t-end", "1", "--out", "D"]));
    assert!(line.contains("notes.txt"), "{line}");
    assert_eq!(snapshot(&cwd.join("D")), before);
    std::fs::remove_dir_all(&cwd).unwrap();
}

fn sweep(cwd: &Path, out: &str, start: &str, count: &str, t_end: &str) {
    let o = pfaff_in(
        cwd,
        &[
            "sweep",
            "--scenario",
            "paper-figure",
            "--seed-start",
            start,
            "--seed-count",
            count,
            "--t-end",
            t_end,
            "--out",
            out,
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Row 3: shards that do not belong together are refused, each with one error line naming
/// the files; shards that do are merged.
#[test]
fn sweep_merge_refuses_shards_that_do_not_belong_together() {
    let cwd = temp_dir("merge");
    sweep(&cwd, "a", "0", "2", "21");
    sweep(&cwd, "b", "2", "2", "22");
    sweep(&cwd, "c", "2", "2", "21");
    sweep(&cwd, "d", "1", "2", "21");
    sweep(&cwd, "e", "3", "2", "21");
    // Different settings (the issue's reproduction).
    let line = one_error(&pfaff_in(&cwd, &["sweep-merge", "--out", "m", "a", "b"]));
    assert!(
        line.contains("a/seeds_0_1.csv") && line.contains("b/seeds_2_3.csv"),
        "{line}"
    );
    assert!(line.contains("scenario.t_end: 21.0 vs 22.0"), "{line}");
    // A duplicated seed.
    let line = one_error(&pfaff_in(&cwd, &["sweep-merge", "--out", "m", "a", "d"]));
    assert!(line.contains("both hold seeds 1..=1"), "{line}");
    assert!(
        line.contains("a/seeds_0_1.csv") && line.contains("d/seeds_1_2.csv"),
        "{line}"
    );
    // A missing seed.
    let line = one_error(&pfaff_in(&cwd, &["sweep-merge", "--out", "m", "a", "e"]));
    assert!(line.contains("seeds 2..=2 are missing"), "{line}");
    assert!(
        line.contains("a/seeds_0_1.csv") && line.contains("e/seeds_3_4.csv"),
        "{line}"
    );
    assert!(!cwd.join("m").exists(), "a refused merge wrote something");
    // Those that belong together merge.
    let o = pfaff_in(&cwd, &["sweep-merge", "--out", "m", "a", "c"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        names(&cwd.join("m")),
        ["aggregate_0_3.json", "seeds_0_3.csv", "shard_0_3.json"]
    );
    // A CSV edited against its aggregate.
    let csv = cwd.join("c/seeds_2_3.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let row = text.lines().nth(1).unwrap().to_string();
    let (seed, rest) = row.split_once(',').unwrap();
    let (v, tail) = rest.split_once(',').unwrap();
    let edited = format!("{seed},{},{tail}", v.parse::<f64>().unwrap() * 1.5);
    std::fs::write(&csv, text.replace(&row, &edited)).unwrap();
    let line = one_error(&pfaff_in(&cwd, &["sweep-merge", "--out", "m2", "a", "c"]));
    assert!(line.contains("c/seeds_2_3.csv"), "{line}");
    assert!(
        line.contains("metric `rms_e_px`") && line.contains("its aggregate says"),
        "{line}"
    );
    std::fs::write(&csv, &text).unwrap();
    // A name that lies about the range: seeds 2..=3 renamed as 2..=4.
    for (from, to) in [
        ("seeds_2_3.csv", "seeds_2_4.csv"),
        ("aggregate_2_3.json", "aggregate_2_4.json"),
        ("shard_2_3.json", "shard_2_4.json"),
    ] {
        std::fs::rename(cwd.join("c").join(from), cwd.join("c").join(to)).unwrap();
    }
    let line = one_error(&pfaff_in(&cwd, &["sweep-merge", "--out", "m2", "a", "c"]));
    assert!(
        line.contains("c/seeds_2_4.csv: its name says seeds 2..=4"),
        "{line}"
    );
    // A shard without its manifest (an older or interrupted sweep).
    std::fs::remove_file(cwd.join("c/shard_2_4.json")).unwrap();
    let line = one_error(&pfaff_in(&cwd, &["sweep-merge", "--out", "m2", "c"]));
    assert!(line.contains("no c/shard_2_4.json beside it"), "{line}");
    assert!(!cwd.join("m2").exists());
    std::fs::remove_dir_all(&cwd).unwrap();
}

/// Row 9: a sweep shorter than the 20-s error window says so and prints no NaN or inf.
#[test]
fn an_empty_metric_window_is_a_warning_not_a_silent_nan() {
    let cwd = temp_dir("window");
    let o = pfaff_in(
        &cwd,
        &["sweep", "--seed-count", "3", "--t-end", "5", "--out", "s"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let err = stderr(&o);
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    assert!(
        err.contains(
            "pfaff: warning: no seed has a value for rms_e_px, rms_e_py, max_e_px, max_e_py"
        ) && err.contains("t_end = 5 s is shorter than the error window"),
        "{err}"
    );
    let agg = std::fs::read_to_string(cwd.join("s/aggregate_0_2.json")).unwrap();
    let agg: serde_json::Value = serde_json::from_str(&agg).unwrap();
    assert_eq!(agg[0]["metric"], "rms_e_px");
    assert_eq!(agg[0]["count"], 0);
    assert!(agg[0]["min"].is_null() && agg[0]["max"].is_null(), "{agg}");
    let o = pfaff_in(&cwd, &["simulate", "--t-end", "5", "--out", "r"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("pfaff: warning: t_end = 5 s is shorter than the error window"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&cwd).unwrap();
}

/// Row 9: an absurd `--seed-count` is refused at once with the limit; `--progress` reports
/// `simulate` and `sweep` as lines on stderr (not a terminal here).
#[test]
fn long_work_is_visible_and_an_absurd_seed_count_refused() {
    let cwd = temp_dir("progress");
    let started = Instant::now();
    let line = one_error(&pfaff_in(
        &cwd,
        &["sweep", "--seed-count", "18446744073709551615"],
    ));
    assert!(started.elapsed() < Duration::from_secs(30));
    assert!(
        line.contains("--seed-count") && line.contains("more than 1000000"),
        "{line}"
    );
    assert!(!cwd.join("out").exists());
    let o = pfaff_in(
        &cwd,
        &[
            "sweep",
            "--seed-count",
            "3",
            "--t-end",
            "21",
            "--progress",
            "--out",
            "s",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("pfaff: progress: sweep: 3 / 3 seeds (100 %)"),
        "{}",
        stderr(&o)
    );
    let o = pfaff_in(
        &cwd,
        &["simulate", "--t-end", "21", "--progress", "--out", "r"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("pfaff: progress: simulate paper-text / robust-afl: t: 21 / 21 s (100 %)"),
        "{err}"
    );
    // Without --progress, and not on a terminal: nothing.
    let o = pfaff_in(&cwd, &["simulate", "--t-end", "21", "--out", "r"]);
    assert!(!stderr(&o).contains("progress"), "{}", stderr(&o));
    std::fs::remove_dir_all(&cwd).unwrap();
}
