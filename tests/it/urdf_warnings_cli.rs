//! The reader's warnings and refusals as the command line shows them (`docs/urdf.md`): one line
//! each on stderr, `pfaff: warning: FILE:LINE: message`, the same list under `warnings` in the
//! JSON of `pfaff urdf` and `pfaff dynamics`; `--strict` turns the first into an error; a broken
//! file is one `pfaff: error: FILE:LINE: …` line, exit 1. Files: the real corpus
//! (`tests/data/urdf-corpus/`) and the paper's robot with a quirk added.

use std::process::{Command, Output};

fn pfaff(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfaff"))
        .args(args)
        .output()
        .unwrap()
}

fn corpus(rel: &str) -> String {
    format!(
        "{}/tests/data/urdf-corpus/{rel}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// The stderr lines, each checked to be a warning line about `file`, without the prefix.
fn warning_lines(o: &Output, file: &str) -> Vec<String> {
    let err = String::from_utf8_lossy(&o.stderr);
    err.lines()
        .map(|l| {
            let w = l
                .strip_prefix("pfaff: warning: ")
                .unwrap_or_else(|| panic!("not a warning line: {l}"));
            let rest = w
                .strip_prefix(file)
                .and_then(|r| r.strip_prefix(':'))
                .unwrap_or_else(|| panic!("{w}"));
            let (line, _) = rest.split_once(": ").unwrap_or_else(|| panic!("{w}"));
            assert!(line.parse::<usize>().is_ok(), "no line number in {w}");
            w.to_owned()
        })
        .collect()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn dynamics_prints_each_warning_once_and_lists_them_in_the_json() {
    let file = corpus("pybullet_data/racecar/racecar_differential.urdf");
    let o = pfaff(&["dynamics", &file, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines = warning_lines(&o, &file);
    let listed: Vec<String> = json(&o)["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(lines, listed);
    // The 4-entry mesh scale of its chassis visual (line 16), and 14 <contact> elements on
    // one line with the count.
    assert!(
        lines.iter().any(|l| l.ends_with(
            "racecar_differential.urdf:16: the <visual> of link 'chassis': <mesh> scale=\"1 1 1 1\": \
             4 entries, 3 expected; that <visual> is ignored"
        )),
        "{lines:#?}"
    );
    assert!(
        lines.iter().any(|l| l.contains("<contact> inside <link>")
            && l.contains("(and 13 more like it, at lines")),
        "{lines:#?}"
    );
}

#[test]
fn strict_turns_the_first_warning_into_the_error() {
    let file = corpus("pybullet_data/racecar/racecar_differential.urdf");
    let o = pfaff(&["dynamics", &file, "--json", "--strict"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with(&format!("pfaff: error: {file}:"))
            && err
                .trim_end()
                .ends_with("(strict: every warning is an error)"),
        "{err}"
    );
    // A file without warnings passes --strict.
    let clean = corpus("example-robot-data/ur_description/urdf/ur5_robot.urdf");
    let o = pfaff(&["dynamics", &clean, "--json", "--strict"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["warnings"], serde_json::json!([]));
}

#[test]
fn urdf_prints_the_warnings_and_strict_refuses_them() {
    let paper = concat!(env!("CARGO_MANIFEST_DIR"), "/data/robots/paper_wmr.urdf");
    let text = std::fs::read_to_string(paper).unwrap();
    let dir = std::env::temp_dir().join(format!("pfaff-urdf-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let quirky = dir.join("quirky.urdf");
    let at = text.find("<link").unwrap();
    let line = 1 + text[..at].matches('\n').count();
    std::fs::write(&quirky, text.replacen("<link", "<sensor_frame/><link", 1)).unwrap();
    let path = quirky.to_str().unwrap();
    let o = pfaff(&["urdf", path, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines = warning_lines(&o, path);
    assert_eq!(
        lines,
        [format!(
            "{path}:{line}: <sensor_frame> inside <robot> is not URDF there; ignored"
        )]
    );
    assert_eq!(json(&o)["warnings"], serde_json::json!(lines));
    // The parameters are the paper's all the same.
    let clean = json(&pfaff(&["urdf", paper, "--json"]));
    assert_eq!(json(&o)["m"], clean["m"]);
    assert_eq!(clean["warnings"], serde_json::json!([]));
    let o = pfaff(&["urdf", path, "--strict"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        err.trim_end(),
        format!(
            "pfaff: error: {path}:{line}: <sensor_frame> inside <robot> is not URDF there; \
             ignored (strict: every warning is an error)"
        )
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn broken_real_files_are_one_error_line_naming_file_line_element_and_attribute() {
    let bike = corpus("pybullet_data/bicycle/bike.urdf");
    let o = pfaff(&["dynamics", &bike]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        err.trim_end(),
        format!(
            "pfaff: error: {bike}:103: <origin> of joint 'handlebar_to_frontwheel' attribute \
             xyz=\"0.07, 0, -0.69\": entry 1 \"0.07,\" is not a number (URDF separates numbers \
             by spaces, not commas)"
        )
    );
    let husky = corpus("pybullet_data/husky/husky.urdf");
    let o = pfaff(&["urdf", &husky]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with(&format!(
            "pfaff: error: {husky} is a xacro file (line 97: $(optenv HUSKY_IMU_RPY 0 -1.5708 \
             3.1416) in attribute rpy of <origin> of joint 'imu_joint')"
        )),
        "{err}"
    );
}

#[test]
fn tiago_loads_with_its_48_coordinates() {
    let file = corpus("example-robot-data/tiago_description/robots/tiago.urdf");
    let o = pfaff(&["dynamics", &file, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j = json(&o);
    assert_eq!(j["joints"].as_array().unwrap().len(), 48);
    assert_eq!(j["M"].as_array().unwrap().len(), 48);
    assert_eq!(j["M"][0].as_array().unwrap().len(), 48);
    assert_eq!(j["g"].as_array().unwrap().len(), 48);
}
