//! Issue 21, the URDF rows, as the command line shows them: every number written is finite or
//! the command fails naming it; every URDF read is a regular file within the size limit; the
//! `xmlns:xacro` declaration alone is not xacro; every URDF error names the file (and line);
//! every command that loads a URDF prints its warnings; a duplicated joint is refused; a file
//! with more than a differential drive is refused by `simulate`/`eval`, or read with its extra
//! joints fixed when `pfaff urdf --fixed-joints` asks.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pfaff(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .unwrap()
}

fn repo(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("urdf_input_cli_{name}"));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, text: &str) -> String {
    let p = dir(name).join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The single stderr line of a failed command, without `pfaff: error: `; exit code 1, nothing
/// on stdout.
fn error_line(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    lines[0]
        .strip_prefix("pfaff: error: ")
        .unwrap_or_else(|| panic!("{err}"))
        .to_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const PAPER_STATE: &str = "0,0,0,0,0";
const MM_STATE: &str = "0,0,0,0,0,0,0,0,0,0,0,0,0";

/// Every command that reads a URDF, on `file`: `urdf`, `dynamics`, `simulate --urdf`,
/// `eval --urdf`, and the mobile manipulator's `eval --urdf` (with `mm`).
fn every_command(file: &str, mm: bool) -> Vec<Output> {
    let out = dir("runs").join("out").display().to_string();
    let mut runs = vec![
        pfaff(&["urdf", file]),
        pfaff(&["dynamics", file, "--json"]),
        pfaff(&["simulate", "--urdf", file, "--t-end", "0.1", "--out", &out]),
        pfaff(&["eval", "--urdf", file, "--state", PAPER_STATE]),
    ];
    if mm {
        runs.push(pfaff(&[
            "eval",
            "--robot",
            "mobile-manipulator",
            "--urdf",
            file,
            "--state",
            MM_STATE,
        ]));
    }
    runs
}

#[test]
fn row5_a_non_finite_result_is_an_error_naming_it_not_null() {
    let file = repo("data/urdf/turtlebot3_manipulation.urdf");
    let o = pfaff(&["dynamics", &file, "--v", "joint2=1e308", "--json"]);
    let e = error_line(&o);
    assert!(
        e.starts_with("invalid state (--q, --v): coriolis['") && e.contains("not a finite number"),
        "{e}"
    );
    // A sane rate gives finite JSON.
    let o = pfaff(&["dynamics", &file, "--v", "joint2=1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!String::from_utf8_lossy(&o.stdout).contains("null"));
}

#[test]
#[cfg(unix)]
fn row6_devices_and_fifos_are_refused_by_every_command() {
    let fifo = dir("fifo").join("never.urdf");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let fifo = fifo.display().to_string();
    for file in ["/dev/zero", fifo.as_str()] {
        for o in every_command(file, true) {
            let e = error_line(&o);
            assert!(
                e.contains(&format!(
                    "cannot read URDF file {file}: is not a regular file"
                )),
                "{e}"
            );
        }
    }
}

#[test]
fn row7_the_xacro_namespace_alone_is_read_as_urdf() {
    let full = std::fs::read_to_string(repo("data/urdf/turtlebot3_burger.urdf")).unwrap();
    let with_ns = full.replacen(
        "<robot name=\"turtlebot3_burger\">",
        "<robot name=\"turtlebot3_burger\" xmlns:xacro=\"http://ros.org/wiki/xacro\">",
        1,
    );
    assert_ne!(with_ns, full);
    let file = write("ns.urdf", &with_ns);
    let a = pfaff(&["urdf", &repo("data/urdf/turtlebot3_burger.urdf"), "--json"]);
    let b = pfaff(&["urdf", &file, "--json"]);
    assert!(b.status.success(), "{}", stderr(&b));
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&a.stdout).unwrap(),
        serde_json::from_slice(&b.stdout).unwrap(),
    );
    for k in ["r", "b", "d", "m_c", "m_w", "i_c", "i_w", "i_m"] {
        assert_eq!(a[k], b[k], "{k}");
    }
}

#[test]
fn row10_every_urdf_error_names_the_file_and_line() {
    let full = std::fs::read_to_string(repo("data/urdf/turtlebot3_burger.urdf")).unwrap();
    let cut = write(
        "cut.urdf",
        &full.lines().take(60).collect::<Vec<_>>().join("\n"),
    );
    let dup = write(
        "dup.urdf",
        "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"a\"/>\n</robot>\n",
    );
    for (file, want) in [
        (
            &cut,
            format!("{cut}:58: not well-formed XML: <inertial> is never closed"),
        ),
        (&dup, format!("{dup}:3: duplicate link name 'a'")),
    ] {
        for o in every_command(file, true) {
            let e = error_line(&o);
            assert!(e.ends_with(&want), "{e}");
        }
    }
}

#[test]
fn row11_limits_mass_zero_duplicates_and_warnings_everywhere() {
    let text = r#"<robot name="r">
  <link name="a"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>
  <link name="b"><inertial><mass value="0"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="2"/></inertial></link>
</robot>
"#;
    let file = write("limits.urdf", text);
    let o = pfaff(&["dynamics", &file, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!(
            "pfaff: warning: {file}:5: <limit> of joint 'j': lower 1 > upper -1"
        )),
        "{err}"
    );
    // The mass-0 link's izz = 2 is its rotational inertia about the joint axis.
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["M"][0][0].as_f64(), Some(2.0), "{v}");
    let e = error_line(&pfaff(&["dynamics", &file, "--strict"]));
    assert!(
        e.starts_with(&format!("{file}:5: <limit> of joint 'j'")),
        "{e}"
    );
    // A robot without mass has no centre of mass: refused, not `null`.
    let massless = write(
        "massless.urdf",
        "<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"continuous\">\
         <parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/></joint>\
         <link name=\"b\"/></robot>",
    );
    let e = error_line(&pfaff(&["dynamics", &massless, "--json"]));
    assert!(
        e.starts_with("invalid URDF: com (the centre of mass) is undefined"),
        "{e}"
    );
    // A joint given twice.
    let mm = repo("data/urdf/turtlebot3_manipulation.urdf");
    let e = error_line(&pfaff(&["dynamics", &mm, "--q", "joint1=1,joint1=2"]));
    assert_eq!(
        e,
        "invalid --q: joint 'joint1' is given twice; give each joint once"
    );
    // An inertia breaking the triangle inequality, on every command that loads the file.
    for (name, source, mm) in [
        ("burger.urdf", "data/urdf/turtlebot3_burger.urdf", false),
        (
            "manipulation.urdf",
            "data/urdf/turtlebot3_manipulation.urdf",
            true,
        ),
    ] {
        let full = std::fs::read_to_string(repo(source)).unwrap();
        // The base link's first inertia, its izz made larger than ixx + iyy.
        let at = full.find("izz=\"").unwrap() + 5;
        let end = at + full[at..].find('"').unwrap();
        let broken = format!("{}9.0e-01{}", &full[..at], &full[end..]);
        let file = write(name, &broken);
        let runs = if mm {
            // The manipulator is more than a differential drive: its own robot reads it.
            let out = dir("mm_runs").display().to_string();
            let robot = ["--robot", "mobile-manipulator", "--urdf", file.as_str()];
            let mut sim = vec!["simulate", "--t-end", "0.1", "--out", out.as_str()];
            sim.extend(robot);
            let mut eval = vec!["eval", "--state", MM_STATE];
            eval.extend(robot);
            vec![pfaff(&["dynamics", &file]), pfaff(&sim), pfaff(&eval)]
        } else {
            every_command(&file, false)
        };
        for (k, o) in runs.iter().enumerate() {
            let err = stderr(o);
            assert!(
                err.lines()
                    .any(|l| l.starts_with(&format!("pfaff: warning: {file}:"))
                        && l.contains("link 'base_link': principal moments")
                        && l.contains("break the triangle inequality")),
                "{name} run {k}: {err}"
            );
        }
    }
}

#[test]
fn row14_a_tricycle_is_refused_as_a_differential_drive() {
    let file = repo("tests/data/tricycle.urdf");
    let want = format!(
        "{file}: more than a differential drive: joint(s) 'steering_joint', \
         'front_wheel_joint' move link(s) 'fork', 'front_wheel' (1.900 kg of 20.300 kg), which \
         the WMR model does not have"
    );
    let out = dir("tricycle").display().to_string();
    for o in [
        pfaff(&["simulate", "--urdf", &file, "--t-end", "0.1", "--out", &out]),
        pfaff(&["eval", "--urdf", &file, "--state", PAPER_STATE]),
    ] {
        let e = error_line(&o);
        assert!(e.starts_with(&want), "{e}");
    }
    // `pfaff urdf` reads it as a wheeled robot instead, and says why it is not a differential
    // drive (docs/wheels.md).
    let o = pfaff(&["urdf", &file, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let why = v["not_a_differential_drive"].as_str().unwrap();
    assert!(why.starts_with(&want), "{why}");
    assert_eq!(
        (v["N"].as_u64(), v["M"].as_u64(), v["K"].as_u64()),
        (Some(7), Some(5), Some(2))
    );
    assert!(v.get("r").is_none(), "{v}");
    // Asked for: the joints fixed, all 20.3 kg counted, a warning each on stderr.
    let o = pfaff(&[
        "urdf",
        &file,
        "--json",
        "--fixed-joints",
        "steering_joint,front_wheel_joint",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["m"].as_f64().unwrap() - 20.3).abs() < 1e-12, "{v}");
    let err = stderr(&o);
    let fixed: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("taken as fixed"))
        .collect();
    assert_eq!(fixed.len(), 2, "{err}");
    assert!(fixed[0].starts_with(&format!(
        "pfaff: warning: {file}:49: revolute joint 'steering_joint' taken as fixed at 0"
    )));
    // The whole tree is what `pfaff dynamics` reads: four coordinates.
    let o = pfaff(&["dynamics", &file, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["joints"].as_array().unwrap().len(), 4);
}
