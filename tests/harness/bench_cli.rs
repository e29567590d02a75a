//! `flotilla bench --steps 2000` runs and prints finite figures for every N it was given, in the
//! documented JSON shape: rates as the median of batches with the slowest and fastest beside
//! it, and the verdict that the timed scene was a valid tow. (Speed itself is reported, never
//! asserted.)

use std::process::Command;

#[test]
fn bench_prints_finite_figures_for_every_n() {
    let o = Command::new(env!("CARGO_BIN_EXE_flotilla"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "bench",
            "--vehicles",
            "1,2,8",
            "--steps",
            "2000",
            "--mc-runs",
            "2",
            "--json",
        ])
        .output()
        .expect("run");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let results = v["results"].as_array().expect("results");
    let ns: Vec<u64> = results
        .iter()
        .map(|r| r["vehicles"].as_u64().unwrap())
        .collect();
    assert_eq!(ns, [1, 2, 8]);
    for r in results {
        for k in [
            "steps_per_s",
            "us_per_step",
            "real_time_factor",
            "bare_rapier_steps_per_s",
            "overhead_ratio",
        ] {
            let x = r[k].as_f64().unwrap_or(f64::NAN);
            assert!(
                x.is_finite() && x > 0.0,
                "{k} = {x} for N = {}",
                r["vehicles"]
            );
        }
        for k in ["physics", "hydro", "controller", "metrics"] {
            let x = r["split_us"][k].as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite() && x >= 0.0, "split {k} = {x}");
        }
        assert_eq!(r["steps"].as_u64(), Some(2000));
        let lo = r["steps_per_s_min"].as_f64().unwrap_or(f64::NAN);
        let hi = r["steps_per_s_max"].as_f64().unwrap_or(f64::NAN);
        let mid = r["steps_per_s"].as_f64().unwrap();
        assert!(lo <= mid && mid <= hi, "median {mid} outside ({lo}, {hi})");
        // the timed scene is a valid tow (tests/harness/bench_scene.rs pins it at N = 2, 8, 32)
        assert_eq!(r["tow"]["holds"].as_bool(), Some(true), "{}", r["tow"]);
    }
    assert!(v["machine"].as_str().is_some() && v["dt"].as_f64().is_some());
    assert!(v["monte_carlo"]["speedup"]
        .as_f64()
        .is_some_and(f64::is_finite));
}
