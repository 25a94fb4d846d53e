//! `eomgen` as a user's script meets it: how `eval` reads states (one on the command line, many
//! on stdin or in a file) and what it prints, its warnings, and every printing subcommand ending
//! quietly when its reader closes the pipe.

use std::fs;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use approx::assert_relative_eq;
use serde_json::Value;

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen sits in the workspace")
}

fn eomgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eomgen")).args(args).current_dir(workspace()).output().expect("eomgen runs")
}

/// `eomgen args…` with `input` on its standard input.
fn eomgen_with_input(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_eomgen"))
        .args(args)
        .current_dir(workspace())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("eomgen runs");
    child.stdin.take().expect("stdin is piped").write_all(input.as_bytes()).expect("input written");
    child.wait_with_output().expect("eomgen finishes")
}

fn stdout_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// `eomgen eval robots/ROBOT.toml --states -` on `input`: its exit status and how many lines it
/// printed (`(status, lines)`), and exactly its stderr.
fn check_states(robot: &str, input: &str, (status, lines): (i32, usize), stderr: &str) {
    let output = eomgen_with_input(&["eval", &format!("robots/{robot}.toml"), "--states", "-"], input);
    assert_eq!(output.status.code(), Some(status), "{output:?}");
    assert_eq!(stdout_of(&output).lines().count(), lines, "{output:?}");
    assert_eq!(stderr_of(&output), stderr);
}

/// The stdout of a run that must succeed, with nothing but warnings on stderr (the states past
/// ±π below are outside some robots' joint limits).
fn success(output: &Output) -> String {
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let stderr = stderr_of(output);
    // Each diagnostic's first line says what it is; the rest is its rendered snippet.
    let headlines =
        stderr.lines().filter(|line| !line.is_empty() && !line.starts_with(' ') && !line.starts_with(char::is_numeric));
    assert!(headlines.clone().all(|line| line.starts_with("warning: ")), "{stderr}");
    stdout_of(output)
}

/// The stdout of a run that must succeed without a word on stderr.
fn quiet_success(output: &Output) -> String {
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    assert!(output.stderr.is_empty(), "{}", stderr_of(output));
    stdout_of(output)
}

/// The keys of `eval`'s output for a planar chain, in order, as `eval --help` and docs/cli.md
/// document them: the record's own, then the catalogue entries `eval` prints.
fn documented_keys() -> Vec<&'static str> {
    let record = ["robot", "method", "planar", "dof", "q", "qd", "qdd", "tool_wrench"];
    let entries = eomgen_codegen::internal::evaluated(eomgen_runtime::chain::Api::Planar).map(|(_, key)| key);
    record.into_iter().chain(entries).collect()
}

#[test]
fn a_list_may_have_spaces_after_its_commas() {
    let expected = quiet_success(&eomgen(&["eval", "robots/paper_2dof.toml", "--q", "0.1,0.2", "--qd", "0.3,-0.4"]));
    for spelling in [
        &["--q", "0.1, 0.2", "--qd", "0.3, -0.4"][..],
        &["--q", "0.1,", "0.2", "--qd", "0.3,", "-0.4"],
        &["--q", "0.1", ",0.2", "--qd", " 0.3 ,-0.4 "],
        &["--q=0.1,", "0.2", "--qd=0.3,", "-0.4"],
    ] {
        let args = [&["eval", "robots/paper_2dof.toml"][..], spelling].concat();
        assert_eq!(quiet_success(&eomgen(&args)), expected, "{spelling:?}");
    }
    // A comma with nothing after it is still an error, not a zero.
    let output = eomgen(&["eval", "robots/paper_2dof.toml", "--q", "0.1,"]);
    assert_eq!(output.status.code(), Some(2), "{output:?}");
    assert!(stderr_of(&output).contains("an empty value"), "{}", stderr_of(&output));
}

#[test]
fn a_repeated_list_flag_is_an_error_naming_it() {
    for flag in ["--q", "--qd", "--qdd"] {
        let mut args = vec!["eval", "robots/paper_2dof.toml", "--q", "0.1,0.2"];
        args.extend([flag, "0.3,0.4"]);
        if flag != "--q" {
            args.extend([flag, "0.5,0.6"]);
        }
        let output = eomgen(&args);
        assert_eq!(output.status.code(), Some(2), "{flag}: {output:?}");
        assert!(output.stdout.is_empty(), "{flag}: {output:?}");
        let stderr = stderr_of(&output);
        assert!(stderr.contains(&format!("'{flag} <")) && stderr.contains("cannot be used multiple times"), "{stderr}");
    }
}

#[test]
fn a_position_outside_its_limits_is_evaluated_with_a_warning_naming_the_joint() {
    // lab_2dof limits both joints to [0°, 180°]; gantry_prr's joint 2 (q1) slides within ±0.5 m.
    let output = eomgen(&["eval", "robots/lab_2dof.toml", "--q", "4,-0.5"]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    assert_eq!(stdout_of(&output).lines().count(), 1, "{output:?}");
    assert_eq!(
        stderr_of(&output),
        "warning: --q: q1 = 4 rad is outside the limits of joint 1 (revolute), [0, 3.14159] rad\n\
         warning: --q: q2 = -0.5 rad is outside the limits of joint 2 (revolute), [0, 3.14159] rad\n"
    );
    check_states(
        "gantry_prr",
        "{\"q\": [0, 0, 0]}\n{\"q\": [0.7, 0, 0]}\n",
        (0, 2),
        "warning: `q` on line 2 of standard input: q1 = 0.7 m is outside the limits of joint 2 (prismatic), \
         [-0.5, 0.5] m\n",
    );
    // At a limit is inside.
    quiet_success(&eomgen(&["eval", "robots/lab_2dof.toml", "--q", "0,3.141592653589793"]));
}

/// Four states of a chain of `dof` joints, signs alternating along the chain, the last turning
/// its joints well past ±π.
fn states(dof: usize) -> Vec<[Vec<f64>; 3]> {
    (0..4)
        .map(|k| {
            let value = |scale: f64, j: usize| scale * (1.0 + k as f64) * (0.7 + 0.3 * j as f64) * [1.0, -1.0][j % 2];
            let q: Vec<f64> = (0..dof).map(|j| value(1.1, j)).collect();
            let qd: Vec<f64> = (0..dof).map(|j| value(0.5, j)).collect();
            let qdd: Vec<f64> = (0..dof).map(|j| value(-0.8, j)).collect();
            [q, qd, qdd]
        })
        .collect()
}

fn list(values: &[f64]) -> String {
    values.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

#[test]
fn many_states_give_one_line_each_equal_to_one_state_calls() {
    let temp = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("command-line-states-{}.jsonl", std::process::id()));
    for (robot, dof) in [("paper_2dof", 2), ("gantry_prr", 3)] {
        let path = format!("robots/{robot}.toml");
        let states = states(dof);
        // One state per line; the second line omits qd and qdd, and a blank line is skipped.
        let mut input = String::new();
        for (k, [q, qd, qdd]) in states.iter().enumerate() {
            if k == 1 {
                input += &format!("{{\"q\": [{}]}}\n\n", list(q));
            } else {
                input += &format!("{{\"q\": [{}], \"qd\": [{}], \"qdd\": [{}]}}\n", list(q), list(qd), list(qdd));
            }
        }
        fs::write(&temp, &input).unwrap();
        for method in ["reference", "symbolic"] {
            let one_by_one: Vec<String> = states
                .iter()
                .enumerate()
                .map(|(k, [q, qd, qdd])| {
                    let mut args = vec!["eval".to_owned(), path.clone(), "--method".into(), method.into()];
                    args.extend(["--q".to_owned(), list(q)]);
                    if k != 1 {
                        args.extend(["--qd".to_owned(), list(qd), "--qdd".to_owned(), list(qdd)]);
                    }
                    success(&eomgen(&args.iter().map(String::as_str).collect::<Vec<_>>()))
                })
                .collect();
            let batch = success(&eomgen_with_input(&["eval", &path, "--method", method, "--states", "-"], &input));
            let from_file = success(&eomgen(&["eval", &path, "--method", method, "--states", temp.to_str().unwrap()]));
            assert_eq!(batch, one_by_one.concat(), "{robot} by {method}");
            assert_eq!(from_file, batch, "{robot} by {method}");
            assert_eq!(batch.lines().count(), states.len());
            for (line, [q, ..]) in batch.lines().zip(&states) {
                let record: Value = serde_json::from_str(line).unwrap();
                assert_eq!(record["method"], method);
                assert_eq!(record["q"], serde_json::json!(q), "the state is echoed");
            }
        }
    }
    let _ = fs::remove_file(&temp);
}

#[test]
fn a_bad_line_of_states_is_an_error_naming_it_after_the_lines_before() {
    check_states(
        "paper_2dof",
        "{\"q\": [0, 0]}\n{\"q\": [0, 0], \"qqd\": [1, 1]}\n",
        (1, 1),
        "error: line 2 of standard input, column 19: unknown field `qqd`, expected one of `q`, `qd`, `qdd`, `tool_wrench`\n  \
         = help: each line is one JSON object, e.g. {\"q\": [0.1, 0.2], \"qd\": [0, 0], \"qdd\": [0, 0]}\n",
    );
    check_states(
        "paper_2dof",
        "\n{\"q\": [0, 0, 0]}\n",
        (1, 0),
        "error: `q` on line 2 of standard input has 3 values, but `paper_2dof` has 2 joint variables (R R)\n  \
         = help: give 2 numbers, one per joint variable\n",
    );
    let output = eomgen(&["eval", "robots/paper_2dof.toml", "--states", "no/such/states.jsonl"]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert_eq!(
        stderr_of(&output),
        "error: cannot read `no/such/states.jsonl`: No such file or directory (os error 2)\n"
    );
}

/// Every number of two records, in the same place, within `tolerance` (relative, or absolute
/// near zero).
fn assert_same_numbers(a: &Value, b: &Value, tolerance: f64, context: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert_relative_eq!(x, y, epsilon = tolerance, max_relative = tolerance);
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{context}");
            x.iter().zip(y).for_each(|(x, y)| assert_same_numbers(x, y, tolerance, context));
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.keys().collect::<Vec<_>>(), y.keys().collect::<Vec<_>>(), "{context}");
            for (key, value) in x {
                if key != "method" {
                    assert_same_numbers(value, &y[key], tolerance, &format!("{context}.{key}"));
                }
            }
        }
        _ => assert_eq!(a, b, "{context}"),
    }
}

#[test]
fn phi_and_every_other_number_agree_across_methods() {
    let at = |method: &str| -> Value {
        let output = eomgen(&["eval", "robots/paper_2dof.toml", "--q", "3,3", "--method", method]);
        serde_json::from_str(&quiet_success(&output)).unwrap()
    };
    let (reference, symbolic) = (at("reference"), at("symbolic"));
    // The plain sum is 6; both give the same direction in (−π, π].
    let wrapped = 6.0 - std::f64::consts::TAU;
    for record in [&reference, &symbolic] {
        assert_relative_eq!(record["tool_pose"]["phi"].as_f64().unwrap(), wrapped, max_relative = 1e-14);
    }
    assert_same_numbers(&reference, &symbolic, 1e-12, "paper_2dof at (3, 3)");

    // Every bundled robot, at states past ±π, from stdin.
    let mut worst_phi: f64 = 0.0;
    for entry in fs::read_dir(workspace().join("robots")).unwrap() {
        let path = entry.unwrap().path();
        let chain = eomgen_codegen::load(&path).unwrap();
        let input: String = states(chain.dof())
            .iter()
            .map(|[q, qd, qdd]| format!("{{\"q\": [{}], \"qd\": [{}], \"qdd\": [{}]}}\n", list(q), list(qd), list(qdd)))
            .collect();
        let path = path.to_str().unwrap();
        let run = |method| success(&eomgen_with_input(&["eval", path, "--method", method, "--states", "-"], &input));
        let (reference, symbolic) = (run("reference"), run("symbolic"));
        for (a, b) in reference.lines().zip(symbolic.lines()) {
            let (a, b): (Value, Value) = (serde_json::from_str(a).unwrap(), serde_json::from_str(b).unwrap());
            assert_same_numbers(&a, &b, 1e-9, &chain.name);
            // A spatial module has no planar pose.
            assert_eq!(a["planar"].as_bool(), Some(chain.api == eomgen_runtime::chain::Api::Planar), "{}", chain.name);
            let Some(phi) = a["tool_pose"]["phi"].as_f64() else { continue };
            assert!(-std::f64::consts::PI < phi && phi <= std::f64::consts::PI, "{}: phi {phi}", chain.name);
            worst_phi = worst_phi.max((phi - b["tool_pose"]["phi"].as_f64().unwrap()).abs());
        }
        assert_eq!(reference.lines().count(), 4, "{}", chain.name);
    }
    println!("phi: worst difference between the methods {worst_phi:e} rad");
}

#[test]
fn every_key_of_the_output_is_documented_in_help_and_readme() {
    let line = quiet_success(&eomgen(&["eval", "robots/polar_rp.toml", "--q", "0.3,0.5"]));
    let record: Value = serde_json::from_str(&line).unwrap();
    let mut keys: Vec<&str> = record.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut documented = documented_keys();
    documented.sort_unstable();
    assert_eq!(keys, documented, "the keys of `eval`'s output");
    // serde_json's `Value` sorts its keys: the order is the line's.
    let positions: Vec<usize> =
        documented_keys().iter().map(|key| line.find(&format!("\"{key}\":")).unwrap()).collect();
    assert!(positions.is_sorted(), "the keys are not in the documented order: {line}");
    assert!(line.contains(r#""tool_pose":{"x":"#) && line.contains(r#","phi":"#), "{line}");
    assert_eq!(record["planar"], true);
    assert_eq!(record["jacobian"].as_array().unwrap().len(), 3);
    assert_eq!(record["tool_transform"].as_array().unwrap().len(), 4);

    let help = quiet_success(&eomgen(&["eval", "--help"]));
    // The first column of the output list: `  tool_pose       {x, y, phi}: …`, `  q, qd, qdd  …`.
    let output_list = help.split("Output:").nth(1).expect("--help has an Output section");
    let listed: Vec<&str> = output_list
        .lines()
        .filter_map(|line| line.strip_prefix("  ")?.split("  ").next())
        .flat_map(|column| column.split(", "))
        .collect();
    let readme = fs::read_to_string(workspace().join("docs/cli.md")).unwrap();
    let mut in_readme = Vec::new();
    for key in documented_keys() {
        assert!(listed.contains(&key), "--help does not list `{key}`: {listed:?}");
        let row = readme.find(&format!("| `{key}`")).or_else(|| readme.find(&format!(", `{key}`")));
        in_readme.push(row.unwrap_or_else(|| panic!("docs/cli.md does not list `{key}`")));
    }
    assert!(in_readme.is_sorted(), "docs/cli.md's table lists the keys in another order");
    assert!(help.contains("{x, y, phi}") && readme.contains("`{x, y, phi}`"), "`tool_pose` is not described");
}

/// Runs `eomgen args…` with its standard output a pipe whose reading end is already closed, as
/// `eomgen … | head -0` leaves it: the first write fails with a broken pipe.
fn into_a_closed_pipe(args: &[&str], input: &str) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let mut child = Command::new(env!("CARGO_BIN_EXE_eomgen"))
        .args(args)
        .current_dir(workspace())
        .stdin(Stdio::piped())
        .stdout(writer)
        .stderr(Stdio::piped())
        .spawn()
        .expect("eomgen runs");
    // A subcommand that does not read its input may have ended already.
    let _ = child.stdin.take().expect("stdin is piped").write_all(input.as_bytes());
    child.wait_with_output().expect("eomgen finishes")
}

#[test]
fn a_closed_pipe_ends_every_printing_subcommand_quietly_with_success() {
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("command-line-pipe-{}", std::process::id()));
    let out_dir = out_dir.to_str().unwrap();
    let cases: [&[&str]; 8] = [
        &["check", "robots/paper_2dof.toml"],
        &["eval", "robots/paper_2dof.toml", "--q", "0.1,0.2"],
        &["eval", "robots/paper_2dof.toml", "--states", "-", "--method", "symbolic"],
        &["generate", "robots/paper_2dof.toml", "robots/polar_rp.toml"],
        &["generate", "robots/paper_2dof.toml", "--out-dir", out_dir],
        &["equations", "robots/planar_3r.toml"],
        &["equations", "robots/planar_3r.toml", "--latex"],
        &["ops", "robots/chain_6r.toml"],
    ];
    for args in cases {
        let output = into_a_closed_pipe(args, "{\"q\": [0.1, 0.2]}\n{\"q\": [0.3, 0.4]}\n");
        assert_eq!(output.status.code(), Some(0), "{args:?}: {}", stderr_of(&output));
        assert!(output.stderr.is_empty(), "{args:?}: {}", stderr_of(&output));
    }
    assert!(Path::new(out_dir).join("paper_2dof.rs").exists(), "written before the path was printed");
    let _ = fs::remove_dir_all(out_dir);
}

#[test]
fn api_spatial_gives_any_chain_the_spatial_output_and_api_planar_on_a_spatial_chain_is_an_error() {
    let line = quiet_success(&eomgen(&["eval", "robots/paper_2dof.toml", "--q", "0.1,0.2", "--api", "spatial"]));
    let record: Value = serde_json::from_str(&line).unwrap();
    assert_eq!(record["planar"], false, "{line}");
    assert!(record.get("tool_pose").is_none(), "{line}");
    assert_eq!(record["jacobian"].as_array().unwrap().len(), 6, "{line}");
    // The planar chain's own interface, asked for by name, is its default.
    let planar = quiet_success(&eomgen(&["eval", "robots/paper_2dof.toml", "--q", "0.1,0.2", "--api", "planar"]));
    assert_eq!(planar, quiet_success(&eomgen(&["eval", "robots/paper_2dof.toml", "--q", "0.1,0.2"])));
    let output = eomgen(&["eval", "robots/puma560.toml", "--q", "0,0,0,0,0,0", "--api", "planar"]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert!(stdout_of(&output).is_empty(), "{output:?}");
    let stderr = stderr_of(&output);
    assert!(
        stderr.starts_with("error: `--api planar` on a spatial chain: row 2 (revolute) makes the chain spatial"),
        "{stderr}"
    );
    assert!(stderr.contains("give `--api spatial`"), "{stderr}");
}

#[test]
fn many_states_outside_the_limits_warn_once_per_joint_with_a_count_and_quiet_warns_of_none() {
    // gantry_prr's joint 2 (q1) slides within ±0.5 m: three states outside, one inside.
    let input = "{\"q\": [0.7, 0, 0]}\n{\"q\": [0, 0, 0]}\n{\"q\": [0.9, 0, 0]}\n{\"q\": [-0.8, 0, 0]}\n";
    check_states(
        "gantry_prr",
        input,
        (0, 4),
        "warning: `q` on line 1 of standard input: q1 = 0.7 m is outside the limits of joint 2 (prismatic), \
         [-0.5, 0.5] m\nwarning: q1 was outside its limits in 3 states, warned of once above\n",
    );
    let quiet = eomgen_with_input(&["eval", "robots/gantry_prr.toml", "--states", "-", "--quiet"], input);
    assert_eq!(stdout_of(&quiet).lines().count(), 4, "{quiet:?}");
    assert!(quiet.stderr.is_empty(), "{}", stderr_of(&quiet));
}

#[test]
fn a_value_that_is_not_finite_is_an_error_that_says_so_whole() {
    let output = eomgen(&["eval", "robots/paper_2dof.toml", "--q", "nan,1"]);
    assert_eq!(output.status.code(), Some(2), "{output:?}");
    let stderr = stderr_of(&output);
    assert!(stderr.contains("`nan` is not a finite number, and every value must be one"), "{stderr}");
}

/// `equations --symbolic`: the lab arm's `M` as a textbook writes it, in its base parameters;
/// a spatial chain is an error that says why.
#[test]
fn symbolic_equations_read_as_the_textbook_and_a_spatial_chain_is_an_error() {
    let text = success(&eomgen(&["equations", "--symbolic", "robots/lab_2dof.toml"]));
    for line in [
        "ZZ1R = ZZ1 + IA1 + 0.16 M2 = 0.053787",
        "M11 = ZZ1R + ZZ2 + 0.8 cos(q2) MX2 - 0.8 sin(q2) MY2",
        "M22 = ZZ2 + IA2",
        "g1 = 9.81 cos(q1) MX1R - 9.81 sin(q1) MY1 + 9.81 cos(q1 + q2) MX2 - 9.81 sin(q1 + q2) MY2",
    ] {
        assert!(text.contains(line), "no `{line}` in\n{text}");
    }
    let spatial = eomgen(&["equations", "--symbolic", "robots/puma560.toml"]);
    assert_eq!(spatial.status.code(), Some(1));
    assert!(stderr_of(&spatial).contains("`--symbolic` writes closed forms, which eomgen derives for planar chains"));
}

/// `excite` then `identify` on the motion with torques computed by `eval`: the command line's
/// round trip, and `--payload` on it finding none; and a log without torques is an error naming
/// the columns.
#[test]
fn identify_reads_a_log_and_names_what_is_missing() {
    let dir = std::env::temp_dir().join(format!("eomgen-identify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    let motion = dir.join("motion.csv");
    let excited = eomgen(&[
        "excite",
        "robots/lab_2dof.toml",
        "--period",
        "2",
        "--harmonics",
        "3",
        "--rate",
        "50",
        "-o",
        motion.to_str().expect("utf-8"),
    ]);
    assert!(excited.status.success(), "{}", stderr_of(&excited));
    let missing = eomgen(&["identify", "robots/lab_2dof.toml", motion.to_str().expect("utf-8")]);
    assert_eq!(missing.status.code(), Some(1));
    let message = stderr_of(&missing);
    assert!(message.contains("has no column tau1, tau2"), "{message}");
    let log = torque_log(&["robots/lab_2dof.toml"], &motion);
    let data = dir.join("log.csv");
    std::fs::write(&data, log).expect("written");
    let json = dir.join("identified.json");
    let summary = success(&eomgen(&[
        "identify",
        "robots/lab_2dof.toml",
        data.to_str().expect("utf-8"),
        "--json",
        json.to_str().expect("utf-8"),
    ]));
    assert!(summary.contains("ZZ1"), "{summary}");
    let identified: Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("written")).expect("JSON");
    for p in identified["parameters"].as_array().expect("parameters") {
        let (value, described) = (p["value"].as_f64().expect("value"), p["described"].as_f64().expect("described"));
        assert!((value - described).abs() <= 1e-9 * described.abs().max(1e-3), "{p}");
    }
    // The arm's own torques leave no payload, decimated or not.
    let payload = success(&eomgen(&[
        "identify",
        "robots/lab_2dof.toml",
        data.to_str().expect("utf-8"),
        "--payload",
        "--consistent",
        "--decimate",
        "2",
        "--json",
        json.to_str().expect("utf-8"),
    ]));
    assert!(payload.starts_with("The payload at the tool, the arm as described"), "{payload}");
    assert!(payload.contains("Physically consistent standard parameters"), "{payload}");
    let identified: Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("written")).expect("JSON");
    let names: Vec<&str> = identified["parameters"]
        .as_array()
        .expect("parameters")
        .iter()
        .map(|p| p["name"].as_str().expect("name"))
        .collect();
    assert_eq!(names, ["ZZ", "MX", "MY", "M"], "{payload}");
    for p in identified["parameters"].as_array().expect("parameters") {
        assert!(p["value"].as_f64().expect("value").abs() <= 1e-9, "{p}");
    }
    std::fs::remove_dir_all(&dir).expect("cleaned up");
}

/// A log for `identify`: the motion `excite` wrote to `motion` (columns t, q1…, qd1…, qdd1…),
/// each sample with its torques by `eval --states` on `robot` (its file, then any reading
/// options) appended as columns tau1….
fn torque_log(robot: &[&str], motion: &Path) -> String {
    let text = std::fs::read_to_string(motion).expect("written");
    let header = text.lines().next().expect("header");
    let dof = (header.split(',').count() - 1) / 3;
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|line| line.split(',').collect()).collect();
    let states: String = rows
        .iter()
        .map(|x| {
            let [q, qd, qdd] = [1, 1 + dof, 1 + 2 * dof].map(|from| x[from..from + dof].join(","));
            format!("{{\"q\": [{q}], \"qd\": [{qd}], \"qdd\": [{qdd}]}}\n")
        })
        .collect();
    let args = [&["eval"], robot, &["--states", "-"]].concat();
    let records = success(&eomgen_with_input(&args, &states));
    let taus: Vec<String> = (1..=dof).map(|joint| format!("tau{joint}")).collect();
    let mut log = format!("{header},{}\n", taus.join(","));
    for (x, record) in rows.iter().zip(records.lines()) {
        let value: Value = serde_json::from_str(record).expect("JSON");
        let tau: Vec<String> = value["tau"].as_array().expect("tau").iter().map(ToString::to_string).collect();
        log += &format!("{},{}\n", x.join(","), tau.join(","));
    }
    log
}

/// An MJCF model goes wherever a robot goes: dm_control's acrobot, its tip the site `tip`, through
/// `check`, `eval`, `equations`, `ops`, `generate` (the module of `robots/acrobot.toml`, its
/// import), `import` (its rows, and `--dh`), `excite` and `identify` (which gives back the
/// model's base parameters from its own torques).
#[test]
fn an_mjcf_model_goes_through_every_subcommand() {
    let model: &[&str] = &["tests/data/mjcf/dm_control/acrobot.xml", "--tip", "tip"];
    let run = |command: &[&str]| success(&eomgen(&[command, model].concat()));
    let summary = run(&["check"]);
    assert!(summary.contains("mjcf chain  world → tip") && summary.contains("dof         2 (R R)"), "{summary}");
    let state: Value = serde_json::from_str(&run(&["eval", "--q", "0.1,0.2"])).expect("JSON");
    assert_eq!(state["tau"].as_array().map(Vec::len), Some(2), "{state}");
    assert!(run(&["equations"]).contains("shoulder → upper_arm"));
    assert!(run(&["ops"]).contains("inverse_dynamics_derivatives"));
    let body = |text: &str| text.lines().skip(1).collect::<Vec<_>>().join("\n");
    let bundled = success(&eomgen(&["generate", "robots/acrobot.toml"]));
    assert!(body(&run(&["generate"])) == body(&bundled), "the model and its import generate other modules");
    let uncommented = |text: &str| text.lines().filter(|line| !line.starts_with('#')).collect::<Vec<_>>().join("\n");
    let bundled_toml = fs::read_to_string(workspace().join("robots/acrobot.toml")).unwrap();
    assert_eq!(uncommented(&run(&["import"])), uncommented(&bundled_toml));
    // The first row turns the hinges' y axes into DH's z: no DH row places it, as the note says.
    let dh = eomgen(&[&["import", "--dh"], model].concat());
    assert_eq!(dh.status.code(), Some(0), "{dh:?}");
    assert!(stdout_of(&dh).contains("convention = \"modified\""), "{dh:?}");
    assert_eq!(stderr_of(&dh), "eomgen import: Row 1 is no DH row: it is placed by `origin`.\n");

    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mjcf_subcommands");
    fs::create_dir_all(&dir).expect("temporary folder");
    let [motion, data, json] = ["motion.csv", "log.csv", "identified.json"].map(|file| dir.join(file));
    let [motion_path, data_path, json_path] = [&motion, &data, &json].map(|path| path.to_str().expect("utf-8"));
    let range = ["--range", "1=-1:1", "--range", "2=-1:1"];
    // `excite` reports the motion's peaks and its condition number on stderr.
    let excited = eomgen(
        &[&["excite", "--period", "2", "--harmonics", "3", "--rate", "50", "-o", motion_path], model, &range].concat(),
    );
    assert_eq!(excited.status.code(), Some(0), "{excited:?}");
    fs::write(&data, torque_log(model, &motion)).expect("written");
    success(&eomgen(&[&["identify"], model, &[data_path, "--json", json_path]].concat()));
    let identified: Value = serde_json::from_str(&fs::read_to_string(&json).expect("written")).expect("JSON");
    let parameters = identified["parameters"].as_array().expect("parameters");
    assert!(parameters.len() >= 5, "{identified}");
    for p in parameters {
        let (value, described) = (p["value"].as_f64().expect("value"), p["described"].as_f64().expect("described"));
        assert!((value - described).abs() <= 1e-9 * described.abs().max(1e-3), "{p}");
    }
}

/// `eomgen import` of the UR5's URDF writes what `robots/ur5.toml` holds below its comments, and
/// `eomgen check` of the URDF says how its chain was chosen, what it lumped and which gravity it took.
#[test]
fn a_urdf_is_imported_and_checked_from_the_command_line() {
    let urdf = "tests/data/urdf/ur5.urdf";
    let imported = quiet_success(&eomgen(&["import", urdf, "--base", "base_link", "--tip", "tool0"]));
    let bundled = std::fs::read_to_string(workspace().join("robots/ur5.toml")).unwrap();
    let body = |text: &str| text.lines().filter(|line| !line.starts_with('#')).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&imported), body(&bundled));
    let summary = quiet_success(&eomgen(&["check", urdf, "--base", "base_link", "--tip", "tool0"]));
    assert!(summary.contains("urdf chain  base_link → tool0"), "{summary}");
    assert!(summary.contains("lumped      ee_link (on wrist_3_link)"), "{summary}");
    assert!(summary.contains("gravity     [0, 0, -9.81] m/s² taken: a URDF gives none"), "{summary}");
    assert_eq!(summary.lines().filter(|line| line.starts_with("gravity")).count(), 1, "{summary}");
    // A tree with several leaves and no tip is an error listing them.
    let ambiguous = eomgen(&["check", "tests/data/urdf/panda.urdf"]);
    assert_eq!(ambiguous.status.code(), Some(1));
    let error = stderr_of(&ambiguous);
    assert!(error.contains("`panda_hand_tcp`, `panda_leftfinger`, `panda_rightfinger`"), "{error}");
}

/// `generate --functions` emits the functions and groups named, and a misspelt name is an error
/// that names the nearest one and writes nothing.
#[test]
fn generate_emits_the_functions_named() {
    let some = success(&eomgen(&["generate", "robots/paper_2dof.toml", "--functions", "derivatives,gravity"]));
    let every = success(&eomgen(&["generate", "robots/paper_2dof.toml"]));
    for function in ["gravity", "inverse_dynamics_derivatives", "forward_dynamics_derivatives"] {
        assert!(some.contains(&format!("pub fn {function}(")), "{function}");
    }
    for function in ["mass_matrix", "inverse_dynamics", "regressor", "tool_pose"] {
        assert!(every.contains(&format!("pub fn {function}(")) && !some.contains(&format!("pub fn {function}(")));
    }
    assert!(some.contains("impl Derivatives<DOF, f64> for Paper2dof"), "{some}");

    // With several robots into a folder, the flag is every robot's, not the last one's.
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("generate_functions_each");
    let _ = fs::remove_dir_all(&out);
    let robots = ["robots/paper_2dof.toml", "robots/polar_rp.toml"];
    success(&eomgen(&["generate", robots[0], robots[1], "--out-dir", out.to_str().unwrap(), "--functions", "gravity"]));
    for name in ["paper_2dof", "polar_rp"] {
        let module = fs::read_to_string(out.join(format!("{name}.rs"))).unwrap();
        assert!(
            module.contains("pub fn gravity(") && !module.contains("pub fn mass_matrix("),
            "{name}: not gravity alone"
        );
    }
    let _ = fs::remove_dir_all(&out);

    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("generate_functions");
    let _ = fs::remove_dir_all(&out);
    let output = eomgen(&[
        "generate",
        "robots/paper_2dof.toml",
        "--out-dir",
        out.to_str().unwrap(),
        "--functions",
        "core,mas_matrix",
    ]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    let stderr = stderr_of(&output);
    assert_eq!(
        stderr,
        "error: no function or group named `mas_matrix` to generate\n  = help: did you mean `mass_matrix`? `eomgen \
         generate --help` lists the functions and their groups\n"
    );
    assert!(!out.exists(), "a failed generate wrote {}", out.display());
    let help = stdout_of(&eomgen(&["generate", "--help"]));
    assert!(help.contains("  derivatives     inverse_dynamics_derivatives, forward_dynamics_derivatives\n"), "{help}");
}

/// Every command the README shows as `cargo run -p eomgen-codegen -- …` runs and prints.
#[test]
fn the_readme_commands_run() {
    let readme = fs::read_to_string(workspace().join("README.md")).unwrap();
    let commands: Vec<&str> =
        readme.lines().filter_map(|line| line.trim().strip_prefix("cargo run -p eomgen-codegen -- ")).collect();
    assert!(!commands.is_empty(), "the README shows no command");
    for command in commands {
        let args: Vec<&str> = command.split('#').next().unwrap_or("").split_whitespace().collect();
        let printed = quiet_success(&eomgen(&args));
        assert!(!printed.trim().is_empty(), "`eomgen {command}` printed nothing");
    }
}

/// A URDF's flag given with a TOML description is an error naming the file and the flag, for
/// every command that reads a robot; with a URDF it is read.
#[test]
fn a_urdf_flag_with_a_toml_description_is_an_error() {
    for command in ["check", "generate", "equations", "ops"] {
        let output = eomgen(&[command, "robots/paper_2dof.toml", "--tip", "tool0"]);
        assert_eq!(output.status.code(), Some(1), "{command}: {output:?}");
        let stderr = stderr_of(&output);
        let expected = "error: `robots/paper_2dof.toml` is a TOML description, and `--tip` (`.tip(…)`) is an option";
        assert!(stderr.starts_with(expected), "{command}: {stderr}");
    }
    success(&eomgen(&["check", "tests/data/urdf/ur5.urdf", "--base", "base_link", "--tip", "tool0"]));
}
