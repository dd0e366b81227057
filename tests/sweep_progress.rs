//! Progress on stderr (issue 4): an indicatif bar with runs done, ETA and vehicle-steps per second
//! on a terminal (a pseudo-terminal from util-linux `script`), plain lines otherwise, nothing with
//! `--quiet`. The outputs are the same whichever is shown.

mod sweep_support;

use std::process::Command;

use sweep_support::*;

/// The test scenario, 2 s simulated so the sweep lasts long enough to draw.
fn scenario(dir: &std::path::Path) -> String {
    let text = mc_scenario().replace("t_end_s = 0.4", "t_end_s = 2.0");
    write(dir, "mc.toml", &text).display().to_string()
}

#[test]
fn plain_lines_without_a_terminal_and_nothing_when_quiet() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path());
    let out = dir.path().join("plain");
    let o = rollsweep(
        &[
            "run",
            &scn,
            "--backend",
            "cpu",
            "--chunk-runs",
            "5",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    let err = ok(&o);
    eprintln!("{err}");
    // The last plain line: all runs, the rate, the elapsed time.
    let line = err
        .lines()
        .find(|l| l.starts_with("rollsweep: 24/24 runs (100.0 %), "))
        .unwrap_or_else(|| panic!("no final progress line in:\n{err}"));
    assert!(
        line.contains("vehicle-steps/s") && line.contains("elapsed"),
        "{line}"
    );
    assert!(!err.contains('\u{1b}'), "escape codes in a log");

    let quiet = dir.path().join("quiet");
    let o = rollsweep(
        &[
            "run",
            &scn,
            "--backend",
            "cpu",
            "--chunk-runs",
            "5",
            "--quiet",
            "--out",
            quiet.to_str().unwrap(),
        ],
        &[],
    );
    let err = ok(&o);
    assert!(
        !err.contains("runs (") && !err.contains("vehicle-steps/s"),
        "--quiet printed progress: {err}"
    );
    assert_eq!(bytes(&out.join("runs.csv")), bytes(&quiet.join("runs.csv")));
}

#[test]
fn a_bar_with_runs_eta_and_rate_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let scn = scenario(dir.path());
    let out = dir.path().join("tty");
    let cmd = format!(
        "{} run {scn} --backend cpu --chunk-runs 2 --out {}",
        env!("CARGO_BIN_EXE_rollsweep"),
        out.display()
    );
    // `script` gives the command a pseudo-terminal and copies what it printed to stdout.
    let o = Command::new("script")
        .args(["-q", "-e", "-c", &cmd, "/dev/null"])
        .env_remove("RAYON_NUM_THREADS")
        .output()
        .expect("util-linux `script` (bsdutils)");
    let tty = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{tty}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(tty.contains("/24 runs, ETA "), "no bar in:\n{tty}");
    assert!(tty.contains("vehicle-steps/s"), "no rate in:\n{tty}");
    assert!(tty.contains("[="), "no bar drawn in:\n{tty}");
    assert!(
        !tty.contains("rollsweep: 24/24 runs (100.0 %)"),
        "plain lines on a terminal:\n{tty}"
    );
    let plain = dir.path().join("plain");
    ok(&run(
        std::path::Path::new(&scn),
        &plain,
        &["--chunk-runs", "2"],
        &[],
    ));
    assert_eq!(bytes(&out.join("runs.csv")), bytes(&plain.join("runs.csv")));
}
