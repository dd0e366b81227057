//! Hardening, through the binary: every output path safe, every input bounded, every shard cheap.
//! One test per defect found by trying broken inputs, signals, kills and full disks (the numbers
//! below are those of the defects as found).

use crate::support as sweep_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use sweep_support::{bytes, ok, rollsweep, run, stderr, write};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn code(o: &std::process::Output) -> Option<i32> {
    o.status.code()
}

/// Asserts exit 2 with every `words` in stderr; returns stderr.
fn bad(o: &std::process::Output, words: &[&str]) -> String {
    let e = stderr(o);
    assert_eq!(code(o), Some(2), "{e}");
    for w in words {
        assert!(e.contains(w), "{w:?} not in: {e}");
    }
    e
}

/// What `path` is, as `stat -c %F` says it.
fn kind(path: &Path) -> String {
    let o = Command::new("stat")
        .args(["-c", "%F", path.to_str().unwrap()])
        .output()
        .unwrap();
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// Special files to aim outputs at: a FIFO always, a character device (`mknod c 1 3`, a copy of
/// /dev/null) where this test runs as root.
fn special_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let fifo = dir.join("fifo");
    if Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        out.push(fifo);
    } else {
        println!("SKIP the FIFO case: mkfifo failed");
    }
    let node = dir.join("null_node");
    let made = Command::new("mknod")
        .args(["-m", "666", node.to_str().unwrap(), "c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if made {
        out.push(node);
    } else {
        println!("SKIP the device-node case: mknod failed (not root?)");
    }
    out
}

/// The jeep scenario with its vehicle copied next to it and `edits` applied to the vehicle text
/// (first occurrence each) and `scn_edits` to the scenario text.
fn jeep(dir: &Path, edits: &[(&str, &str)], scn_edits: &[(&str, &str)]) -> PathBuf {
    let mut v =
        std::fs::read_to_string(root().join("scenarios/vehicles/m151a2_jeep.toml")).unwrap();
    for (a, b) in edits {
        assert!(v.contains(a), "{a}");
        v = v.replacen(a, b, 1);
    }
    write(dir, "jeep.toml", &v);
    let mut s = std::fs::read_to_string(root().join("scenarios/jeep_launch.toml")).unwrap();
    s = s.replace("vehicles/m151a2_jeep.toml", "jeep.toml");
    for (a, b) in scn_edits {
        assert!(s.contains(a), "{a}");
        s = s.replacen(a, b, 1);
    }
    write(dir, "launch.toml", &s)
}

/// A tiny fast sweep: the BMW on a flat road, 2 × 2 cells, 3 samples, 0.05 s.
fn tiny(dir: &Path, samples: u64, extra: &str) -> PathBuf {
    let text = format!(
        r#"vehicle = "{}"
[grid]
speed_mps = [15.0, 20.0]
swa_deg = [90.0, 180.0]
[maneuver]
kind = "j_turn"
start_s = 0.01
[simulation]
t_end_s = 0.05
[sampling]
samples = {samples}
[[sampling.param]]
param = "body.cg_height_m"
dist = "uniform"
lower = 0.5
upper = 0.6
{extra}"#,
        sweep_support::bmw()
    );
    write(dir, "tiny.toml", &text)
}

// 1. An output path onto a device node (or FIFO) is refused, never replaced.
#[test]
fn outputs_onto_special_files_are_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let scn = tiny(dir.path(), 1, "");
    let s = scn.to_str().unwrap();
    for f in special_files(dir.path()) {
        let before = kind(&f);
        let p = f.to_str().unwrap();
        let cases: Vec<(Vec<&str>, &str)> = vec![
            (
                vec![
                    "road", "--class", "C", "--length", "10", "--dx", "0.1", "--out", p,
                ],
                "--out",
            ),
            (
                vec!["trace", s, "--speed", "15", "--swa", "90", "--out", p],
                "--out",
            ),
            (
                vec!["trace", s, "--speed", "15", "--swa", "90", "--plot", p],
                "--plot",
            ),
        ];
        for (args, option) in cases {
            let o = rollsweep(&args, &[]);
            bad(&o, &[option, "only a regular file is ever replaced"]);
            assert_eq!(kind(&f), before, "{args:?} changed {p}");
        }
        // A sweep folder whose runs.csv is such a file.
        let out = dir.path().join("sweep");
        std::fs::create_dir_all(&out).unwrap();
        let target = out.join("runs.csv");
        let _ = std::fs::remove_file(&target);
        std::fs::rename(&f, &target).unwrap();
        let o = run(&scn, &out, &[], &[]);
        bad(
            &o,
            &["--out", "runs.csv", "only a regular file is ever replaced"],
        );
        assert_eq!(kind(&target), before);
        std::fs::rename(&target, &f).unwrap();
    }
}

// 2. merge (and the resume journal) refuse a runs.csv cut inside its last row.
#[test]
fn merge_and_resume_refuse_a_table_cut_inside_its_last_row() {
    let dir = tempfile::tempdir().unwrap();
    let scn = tiny(dir.path(), 3, "");
    let shards: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = dir.path().join(format!("s{k}"));
            ok(&run(&scn, &d, &["--shard", &format!("{k}/2")], &[]));
            d
        })
        .collect();
    let merged = dir.path().join("m");
    let args = |out: &Path| {
        vec![
            "merge".to_string(),
            "--quiet".into(),
            "--out".into(),
            out.display().to_string(),
            shards[0].display().to_string(),
            shards[1].display().to_string(),
        ]
    };
    let a = args(&merged);
    ok(&rollsweep(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        &[],
    ));
    let runs = shards[1].join("runs.csv");
    let whole = bytes(&runs);
    for cut in 1..=12 {
        std::fs::write(&runs, &whole[..whole.len() - cut]).unwrap();
        let out = dir.path().join(format!("m{cut}"));
        let a = args(&out);
        let o = rollsweep(&a.iter().map(String::as_str).collect::<Vec<_>>(), &[]);
        bad(&o, &["runs.csv"]);
        assert!(
            !out.join("runs.csv").exists(),
            "cut {cut}: a partial output"
        );
    }
    std::fs::write(&runs, &whole).unwrap();

    // fit's reader: the merged runs.csv cut inside its last row.
    let mr = merged.join("runs.csv");
    let m = bytes(&mr);
    std::fs::write(&mr, &m[..m.len() - 3]).unwrap();
    let o = rollsweep(&["fit", merged.to_str().unwrap(), "--bootstrap", "0"], &[]);
    bad(&o, &["runs.csv", "truncated"]);
    assert!(!merged.join("rsm.json").exists());

    // The journal: a chunk file cut short is refused on --resume.
    let out = dir.path().join("j");
    let o = run(
        &scn,
        &out,
        &["--chunk-runs", "2"],
        &[("ROLLSWEEP_STOP_AFTER_CHUNKS", "2")],
    );
    assert_eq!(code(&o), Some(130), "{}", stderr(&o));
    let chunk = out.join(".rollsweep-partial/chunk-00000001.csv");
    let c = bytes(&chunk);
    std::fs::write(&chunk, &c[..c.len() - 3]).unwrap();
    let o = run(&scn, &out, &["--resume"], &[]);
    let e = stderr(&o);
    assert!(!o.status.success(), "{e}");
    assert!(
        e.contains("truncated") && e.contains("chunk-00000001.csv"),
        "{e}"
    );
    assert!(!out.join("runs.csv").exists());
}

// 3. Command-line ranges are bounded.
#[test]
fn tire_curve_and_road_ranges_are_bounded() {
    let tir = root().join("scenarios/tires/pac2002_205_60R15.tir");
    let t = tir.to_str().unwrap();
    let o = rollsweep(
        &[
            "tire-curve",
            t,
            "--fz",
            "4000",
            "--from",
            "-1e308",
            "--to",
            "1e308",
            "--step",
            "1e308",
        ],
        &[],
    );
    bad(&o, &["--from/--to/--step", "at most 1000000"]);
    let o = rollsweep(
        &[
            "tire-curve",
            t,
            "--fz",
            "4000",
            "--from",
            "-90",
            "--to",
            "90",
            "--step",
            "1e-9",
        ],
        &[],
    );
    bad(&o, &["at most 1000000"]);
    ok(&rollsweep(&["tire-curve", t, "--fz", "4000,6000"], &[]));
    let o = rollsweep(
        &[
            "road", "--class", "C", "--length", "1e308", "--dx", "1e-300",
        ],
        &[],
    );
    assert_eq!(code(&o), Some(2), "{}", stderr(&o));
}

// 4. A contact too stiff for dt is refused; a blow-up that stays finite is `diverged`.
#[test]
fn contact_stiffness_is_checked_against_dt() {
    let dir = tempfile::tempdir().unwrap();
    for k in ["1e15", "1e30"] {
        let scn = jeep(
            dir.path(),
            &[(
                "contact_stiffness = 1.0e6",
                &format!("contact_stiffness = {k}"),
            )],
            &[],
        );
        let o = rollsweep(&["check", scn.to_str().unwrap()], &[]);
        bad(
            &o,
            &[
                "body.contact_stiffness",
                "too stiff for simulation.dt_s",
                "use ≤",
            ],
        );
        let o = run(&scn, &dir.path().join("o"), &[], &[]);
        bad(&o, &["body.contact_stiffness"]);
    }
    // The bundled jeep passes.
    ok(&rollsweep(&["check", "scenarios/jeep_launch.toml"], &[]));
    // The curb.
    let curb = std::fs::read_to_string(root().join("scenarios/eger_curb_trip.toml")).unwrap();
    let curb = curb.replace(
        "vehicles/",
        &format!("{}/scenarios/vehicles/", root().display()),
    );
    let stiff = if curb.contains("stiffness =") {
        let start = curb.find("stiffness =").unwrap();
        let end = start + curb[start..].find('\n').unwrap();
        format!("{}stiffness = 1e16{}", &curb[..start], &curb[end..])
    } else {
        curb.replace("[curb]", "[curb]\nstiffness = 1e16")
    };
    let p = write(dir.path(), "curb.toml", &stiff);
    let o = rollsweep(&["check", p.to_str().unwrap()], &[]);
    bad(&o, &["curb.stiffness", "too stiff"]);
}

/// Params of the jeep with a body contact far too stiff for its dt (bypassing the scenario
/// check, as a sampled or hand-built block could): the run must end `diverged`, with a time.
#[test]
fn a_finite_blow_up_is_diverged_on_cpu_f64_f32_and_gpu() {
    use rollsweep::model::contact::RoadView;
    use rollsweep::model::params::Params;
    use rollsweep::model::run::run_one;
    use rollsweep::model::state::status;
    let scn = rollsweep::scenario::load(&root().join("scenarios/jeep_launch.toml")).unwrap();
    let mut p = scn.params_for(0.0, 0.0);
    p.body_contact_stiffness = 1e15;
    let o = run_one(&p, &RoadView::flat());
    assert_eq!(o.status, status::DIVERGED, "{o:?}");
    assert_eq!(o.status_name(), "diverged");
    let t = o.non_finite_s.expect("a time");
    assert!(t > 0.0 && t < p.t_end_s, "{t}");
    assert!(o.roll_max_deg.is_finite() && o.roll_max_deg < 1e5, "{o:?}");
    let p32: Params<f32> = p.cast();
    let o32 = run_one(&p32, &RoadView::flat());
    assert_eq!(o32.status, status::DIVERGED, "f32: {o32:?}");

    match rollsweep::backend::gpu::Gpu::new(Default::default()) {
        Err(e) => println!("SKIP the GPU case: no adapter ({e})"),
        Ok(g) => {
            use rollsweep::backend::{Backend, Batch, Job};
            let batch = Batch {
                jobs: vec![Job {
                    params: p,
                    road: None,
                }],
                ..Default::default()
            };
            let out = g.run(&batch).unwrap();
            assert_eq!(out[0].status, status::DIVERGED, "gpu: {:?}", out[0]);
            assert!(out[0].non_finite_s.is_some());
        }
    }
}

// 5. An unwritable --out is bad input naming --out; a shard without runs.csv too.
#[test]
fn unwritable_outputs_and_missing_shard_tables_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let scn = tiny(dir.path(), 1, "");
    let file = write(dir.path(), "a_file", "x");
    let o = run(&scn, &file, &[], &[]);
    bad(&o, &["--out", "not a folder"]);
    let o = run(&scn, Path::new("/proc/rollsweep-test/out"), &[], &[]);
    bad(&o, &["--out", "/proc/rollsweep-test/out"]);
    let o = rollsweep(
        &[
            "road",
            "--class",
            "C",
            "--length",
            "10",
            "--dx",
            "0.1",
            "--out",
            "/proc/x/road.csv",
        ],
        &[],
    );
    bad(&o, &["--out"]);
    let o = rollsweep(
        &[
            "road",
            "--class",
            "C",
            "--length",
            "10",
            "--dx",
            "0.1",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        &[],
    );
    bad(&o, &["--out", "a folder"]);
    // An immutable folder, where chattr works here.
    let frozen = dir.path().join("frozen");
    std::fs::create_dir(&frozen).unwrap();
    let froze = Command::new("chattr")
        .args(["+i", frozen.to_str().unwrap()])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if froze {
        let o = run(&scn, &frozen, &[], &[]);
        let _ = Command::new("chattr")
            .args(["-i", frozen.to_str().unwrap()])
            .status();
        bad(&o, &["--out", "cannot write"]);
    } else {
        println!("SKIP the immutable-folder case: chattr +i failed here");
    }
    // merge: a shard folder without its runs.csv.
    let shard = dir.path().join("s0");
    ok(&run(&scn, &shard, &[], &[]));
    std::fs::remove_file(shard.join("runs.csv")).unwrap();
    let o = rollsweep(
        &[
            "merge",
            "--out",
            dir.path().join("m").to_str().unwrap(),
            shard.to_str().unwrap(),
        ],
        &[],
    );
    bad(&o, &["runs.csv"]);
}

// 6. An overflowing derived value names the input field, never NaN.
#[test]
fn overflowing_inputs_are_named_not_their_derived_values() {
    let dir = tempfile::tempdir().unwrap();
    for (edit, field) in [
        (
            ("spring_rate_npm = 20200.0", "spring_rate_npm = 1e308"),
            "axle[0].suspension.spring_rate_npm",
        ),
        (
            ("unsprung_mass_kg = 110.0", "unsprung_mass_kg = 5e-324"),
            "axle[0].unsprung_mass_kg",
        ),
        (
            ("sprung_mass_kg = 1250.0", "sprung_mass_kg = 1e308"),
            "body.sprung_mass_kg",
        ),
    ] {
        let scn = jeep(dir.path(), &[edit], &[]);
        let o = rollsweep(&["check", scn.to_str().unwrap()], &[]);
        let e = bad(&o, &[field]);
        assert!(!e.contains("NaN"), "{e}");
    }
    let scn = jeep(
        dir.path(),
        &[],
        &[("t_end_s = 14.0", "t_end_s = 14.0\ngravity_mps2 = 1e308")],
    );
    let o = rollsweep(&["check", scn.to_str().unwrap()], &[]);
    let e = bad(&o, &["gravity_mps2"]);
    assert!(!e.contains("NaN"), "{e}");
}

// 7. Inputs are regular files only, capped; a FIFO does not hang.
#[test]
fn special_and_huge_inputs_are_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("vehicle_fifo.toml");
    let fifo_ok = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let mut vehicles = vec![PathBuf::from("/dev/zero")];
    if fifo_ok {
        vehicles.push(fifo.clone());
    } else {
        println!("SKIP the FIFO case: mkfifo failed");
    }
    for v in &vehicles {
        let s = std::fs::read_to_string(root().join("scenarios/jeep_launch.toml"))
            .unwrap()
            .replace("vehicles/m151a2_jeep.toml", v.to_str().unwrap());
        let scn = write(dir.path(), "s.toml", &s);
        let mut child = Command::new(env!("CARGO_BIN_EXE_rollsweep"))
            .args(["check", scn.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if t0.elapsed() > Duration::from_secs(60) {
                let _ = child.kill();
                panic!("check hung on {}", v.display());
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let o = child.wait_with_output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(status.code(), Some(2), "{e}");
        assert!(e.contains("not a regular file"), "{e}");
    }
    // The scenario file itself as a device; a file over the cap.
    let o = rollsweep(&["check", "/dev/zero"], &[]);
    bad(&o, &["not a regular file"]);
    let big = dir.path().join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(rollsweep::fsio::MAX_TEXT_INPUT_BYTES + 1)
        .unwrap();
    let o = rollsweep(&["check", big.to_str().unwrap()], &[]);
    bad(&o, &["input limit"]);
}

// 8. `check` refuses what `run` refuses (per-run rules on the sampled runs and their extremes).
#[test]
fn check_applies_the_per_run_rules_of_run() {
    let dir = tempfile::tempdir().unwrap();
    // A lateral CG offset beyond the track for most draws: `run` refuses it, so must `check`.
    let wide = r#"
[[sampling.param]]
param = "body.cg_lateral_m"
dist = "uniform"
lower = 1.0
upper = 1.5
"#;
    let scn = tiny(dir.path(), 3, wide);
    let o = run(&scn, &dir.path().join("o"), &[], &[]);
    bad(&o, &["body.cg_lateral_m"]);
    let o = rollsweep(&["check", scn.to_str().unwrap()], &[]);
    bad(&o, &["body.cg_lateral_m"]);
    // Draws all near 0, but the distribution reaches 5 m: its upper end is checked.
    let tail = r#"
[[sampling.param]]
param = "body.cg_lateral_m"
dist = "truncated_normal"
mean = 0.0
sd = 0.01
lower = -0.01
upper = 5.0
"#;
    let scn = tiny(dir.path(), 1, tail);
    let o = rollsweep(&["check", scn.to_str().unwrap()], &[]);
    bad(&o, &["body.cg_lateral_m", "upper end"]);
    ok(&rollsweep(
        &["check", tiny(dir.path(), 3, "").to_str().unwrap()],
        &[],
    ));
}

// 9. trace --sample beyond the samples; partial Slurm/Kubernetes environments; sbatch resumes.
#[test]
fn sample_and_shard_environments_are_checked_and_sbatch_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let scn = tiny(dir.path(), 3, "");
    let s = scn.to_str().unwrap();
    let o = rollsweep(
        &["trace", s, "--speed", "15", "--swa", "90", "--sample", "7"],
        &[],
    );
    bad(&o, &["--sample", "3 samples"]);
    ok(&rollsweep(
        &["trace", s, "--speed", "15", "--swa", "90", "--sample", "2"],
        &[],
    ));
    let out = dir.path().join("o");
    let out_s = out.to_str().unwrap();
    let o = rollsweep(
        &["run", s, "--backend", "cpu", "--out", out_s],
        &[("SLURM_ARRAY_TASK_ID", "1")],
    );
    bad(&o, &["SLURM_ARRAY_TASK_COUNT"]);
    let o = rollsweep(
        &["run", s, "--backend", "cpu", "--out", out_s],
        &[("SLURM_ARRAY_TASK_COUNT", "4")],
    );
    bad(&o, &["SLURM_ARRAY_TASK_ID"]);
    let o = rollsweep(
        &["run", s, "--backend", "cpu", "--out", out_s],
        &[("JOB_COMPLETION_INDEX", "1")],
    );
    bad(&o, &["JOB_COMPLETION_INDEX", "--shard-count"]);
    assert!(!out.join("runs.csv").exists());

    // sweep.sbatch run by hand as array task 1 of 2: interrupted, then requeued.
    let sbatch = root().join("scripts/slurm/sweep.sbatch");
    let job = dir.path().join("job");
    let go = |stop: Option<&str>| {
        let mut c = Command::new("bash");
        c.arg(&sbatch)
            .args([
                s,
                "2",
                job.to_str().unwrap(),
                "--quiet",
                "--chunk-runs",
                "1",
            ])
            .env("ROLLSWEEP", env!("CARGO_BIN_EXE_rollsweep"))
            .env("ROLLSWEEP_BACKEND", "cpu")
            .env("SLURM_ARRAY_TASK_ID", "1")
            .env_remove("SLURM_ARRAY_TASK_COUNT")
            .env_remove("ROLLSWEEP_STOP_AFTER_CHUNKS");
        if let Some(n) = stop {
            c.env("ROLLSWEEP_STOP_AFTER_CHUNKS", n);
        }
        c.output().unwrap()
    };
    let first = go(Some("2"));
    assert_eq!(first.status.code(), Some(130), "{}", stderr(&first));
    let again = go(None);
    ok(&again);
    let summary = std::fs::read_to_string(job.join("shard_1/summary.json")).unwrap();
    assert!(summary.contains("\"resumed_chunks\": 2"), "{summary}");
}

// 10. A shard checks its own runs only (its setup costs what its runs cost).
#[test]
fn a_shard_checks_only_its_own_runs() {
    let dir = tempfile::tempdir().unwrap();
    // The second speed's cells carry a lateral CG offset beyond the track: an axis value.
    let text = format!(
        r#"vehicle = "{}"
[grid]
speed_mps = [15.0, 20.0]
swa_deg = [90.0]
[[grid.axis]]
param = "body.cg_lateral_m"
values = [0.0, 0.01]
[maneuver]
kind = "j_turn"
start_s = 0.01
[simulation]
t_end_s = 0.05
"#,
        sweep_support::bmw()
    );
    let scn = write(dir.path(), "axis.toml", &text);
    ok(&run(&scn, &dir.path().join("whole"), &[], &[]));
    let bad_text = text.replace("values = [0.0, 0.01]", "values = [0.0, 0.01, 0.02, 5.0]");
    let scn = write(dir.path(), "axis_bad.toml", &bad_text);
    // Cells: speed-major, then angle, then the axis: cell 3 (15 m/s, 5.0) and 7 (20 m/s, 5.0)
    // are bad; 8 shards of one cell each: shard 0 holds cell 0 only.
    ok(&run(&scn, &dir.path().join("s0"), &["--shard", "0/8"], &[]));
    let o = run(&scn, &dir.path().join("s3"), &["--shard", "3/8"], &[]);
    bad(&o, &["body.cg_lateral_m", "in cell 3"]);
    let o = run(&scn, &dir.path().join("w"), &[], &[]);
    bad(&o, &["body.cg_lateral_m", "2 of 8 runs"]);
}

// 11. A second SIGINT stops at once, and says how to continue.
#[test]
fn a_double_sigint_says_resume() {
    use std::io::BufRead;
    let dir = tempfile::tempdir().unwrap();
    // Eight chunks of 100 runs of 2 s: both signals arrive while a chunk is in flight.
    let scn = tiny(dir.path(), 200, "");
    let text = std::fs::read_to_string(&scn).unwrap();
    let scn = write(
        dir.path(),
        "slow.toml",
        &text.replace("t_end_s = 0.05", "t_end_s = 2.0"),
    );
    let out = dir.path().join("o");
    let mut child = Command::new(env!("CARGO_BIN_EXE_rollsweep"))
        .args([
            "run",
            scn.to_str().unwrap(),
            "--backend",
            "cpu",
            "--chunk-runs",
            "100",
            "--out",
            out.to_str().unwrap(),
        ])
        .env("RAYON_NUM_THREADS", "1")
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut err = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut text = String::new();
    // The chunk plan line is printed after the handler is installed.
    loop {
        let mut l = String::new();
        if err.read_line(&mut l).unwrap() == 0 {
            panic!("ended early: {text}");
        }
        text.push_str(&l);
        if l.contains("chunks of") {
            break;
        }
    }
    let pid = child.id() as i32;
    // Into the chunk loop (a signal before the first chunk stops it before it starts).
    std::thread::sleep(Duration::from_millis(500));
    unsafe {
        libc::kill(pid, libc::SIGINT);
    }
    std::thread::sleep(Duration::from_millis(20));
    unsafe {
        libc::kill(pid, libc::SIGINT);
    }
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut err, &mut rest).unwrap();
    text.push_str(&rest);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{text}");
    assert!(
        text.contains("second signal") && text.contains("--resume"),
        "{text}"
    );
    assert!(text.contains(".rollsweep-partial"), "{text}");
    // And the run continues from there.
    ok(&run(&scn, &out, &["--resume"], &[]));
}

/// A reader that stops early (`rollsweep … | head`) ends the command quietly, as any Unix filter:
/// no panic message from `println!` on a closed pipe.
#[test]
fn a_closed_pipe_downstream_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_rollsweep"))
        .args([
            "tire-curve",
            "scenarios/tires/pac2002_205_60R15.tir",
            "--fz",
            "4000",
            "--from",
            "-20",
            "--to",
            "20",
            "--step",
            "0.0001",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("rollsweep");
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The reader is dropped here: the pipe closes with most of the 400 001 rows unwritten.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(first.starts_with("fz_n"), "{first}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
