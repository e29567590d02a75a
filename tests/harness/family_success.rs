//! A suite family may state its own success criterion (`[family.success]`), in place of the
//! suite's `[success]`: its rows are judged by it (in the run and again by `merge`), the
//! scorecard says so, and a bound no run could meet is refused by its path before any run.

use std::path::PathBuf;

use crate::common::flotilla;

/// Two families on the same 3 s tank run: `tank` judged by the suite's loose bound, `strict` by
/// its own bound no run meets (a settled RMS below 1 nm).
fn two_families(tag: &str, strict_rms: &str) -> PathBuf {
    let w = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let set = "set = [\"simulation.duration=3.0\", \"simulation.settle_time=1.0\"]";
    let text = format!(
        "name = \"own_success\"\ncontrollers = [\"geometric\"]\nseeds = 1\nseed = 5\n\
         [success]\nsettled_rms_max = 1.0\n\
         [[family]]\nname = \"tank\"\nworld = \"{w}\"\n{set}\n\
         [[family]]\nname = \"strict\"\nworld = \"{w}\"\n{set}\n\
         [family.success]\nsettled_rms_max = {strict_rms}\n"
    );
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("own_{tag}.suite.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_family_is_judged_by_its_own_success_criterion() {
    let spec = two_families("judged", "1e-9");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("own_success_out");
    let _ = std::fs::remove_dir_all(&out);
    let (code, stdout, stderr) = flotilla(&[
        "suite",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (fam, ok) = (col("family"), col("success"));
    let judged: Vec<(String, String)> = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            (rec[fam].to_string(), rec[ok].to_string())
        })
        .collect();
    // the same run: a success by the suite's 1 m, a failure by the family's 1 nm
    assert_eq!(
        judged,
        vec![
            ("tank".to_string(), "true".to_string()),
            ("strict".to_string(), "false".to_string())
        ]
    );
    let md = std::fs::read_to_string(out.join("scorecard.md")).unwrap();
    assert!(
        md.contains("- family `strict`: termination `completed`, no cable broken, settled RMS < 0.000000001 m"),
        "{md}"
    );
}

#[test]
fn a_family_bound_no_run_could_meet_is_refused_by_its_path() {
    let spec = two_families("refused", "0.0");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("own_success_refused");
    let (code, stdout, stderr) = flotilla(&[
        "suite",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(
        stderr.contains("family[1].success.settled_rms_max") && stderr.contains("must be > 0"),
        "{stderr}"
    );
    assert!(!out.join("results.csv").exists());
}
