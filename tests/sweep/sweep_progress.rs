//! Progress on stderr: an indicatif bar with runs done, ETA and vehicle-steps per second
//! on a terminal (a pseudo-terminal from util-linux `script`), plain lines otherwise, nothing with
//! `--quiet`. The outputs are the same whichever is shown.

use crate::support as sweep_support;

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

/// The `k/total runs` counts a terminal saw, in order.
fn bar_counts(tty: &str, total: u64) -> Vec<u64> {
    let key = format!("/{total} runs, ETA ");
    let mut out = Vec::new();
    let mut rest = tty;
    while let Some(i) = rest.find(&key) {
        let head = &rest[..i];
        let digits: String = head
            .chars()
            .rev()
            .take_while(|c| c.is_ascii_digit())
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        if let Ok(k) = digits.parse() {
            out.push(k);
        }
        rest = &rest[i + key.len()..];
    }
    out
}

#[test]
fn the_bar_moves_inside_a_single_chunk_and_fits_80_columns() {
    let dir = tempfile::tempdir().unwrap();
    // Runs long enough that the chunk lasts several of the bar's 200 ms ticks: at 4 s simulated
    // the 24 runs took 0.2 s on the CPU path, one tick, and the test failed when the whole suite
    // ran beside it (2026-12-18).
    let text = mc_scenario().replace("t_end_s = 0.4", "t_end_s = 20.0");
    let scn = write(dir.path(), "mc.toml", &text).display().to_string();
    let out = dir.path().join("tty");
    // One chunk for all 24 runs: before, the bar stood at 0/24 until the chunk ended.
    let cmd = format!(
        "{} run {scn} --backend cpu --chunk-runs 1000 --out {}",
        env!("CARGO_BIN_EXE_rollsweep"),
        out.display()
    );
    let o = Command::new("script")
        .args(["-q", "-e", "-c", &cmd, "/dev/null"])
        .env("COLUMNS", "80")
        .output()
        .expect("util-linux `script` (bsdutils)");
    let tty = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{tty}");
    assert!(tty.contains("1 chunk of ≤ 1000 runs"), "plural: {tty}");
    let counts = bar_counts(&tty, 24);
    println!("bar counts seen: {counts:?}");
    assert!(
        counts.iter().any(|&k| k > 0 && k < 24),
        "the bar never moved inside the chunk: {counts:?}\n{tty}"
    );
    assert!(
        counts.windows(2).all(|w| w[0] <= w[1]),
        "the count went back: {counts:?}"
    );
    // Every drawn bar line fits 80 columns (indicatif redraws with \r and escape codes).
    for line in tty.split(['\r', '\n']) {
        let visible: String = strip_escapes(line);
        if visible.contains(" runs, ETA ") {
            assert!(
                visible.chars().count() <= 80,
                "{} columns: {visible:?}",
                visible.chars().count()
            );
        }
    }
}

/// `s` without ANSI escape sequences (ESC [ … letter).
fn strip_escapes(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            if chars.peek() == Some(&'[') {
                chars.next();
                for d in chars.by_ref() {
                    if d.is_ascii_alphabetic() {
                        break;
                    }
                }
            }
            continue;
        }
        out.push(c);
    }
    out
}
