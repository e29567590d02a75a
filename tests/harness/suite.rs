//! `flotilla suite` on a tiny suite (two families, one with a team-size axis, 3 s runs, two
//! controllers, two seeds): it writes results.csv, scorecard.md, scorecard.svg and suite.json;
//! the scorecard's counts per controller, family and scenario are those of results.csv; a rerun
//! resumes with nothing to do; shards 0/2 and 1/2 merged equal the unsharded suite; the
//! team-size axis gives N vehicles on the default fan, cable length unchanged (N cables in
//! the results), and `vehicles.*` keys set every vehicle; and the standard suite parses,
//! has at least 48 scenarios over every registered controller and 3 seeds, and every one of its
//! scenarios passes the checks before any run, its 24 chain scenarios with the heavy line set on
//! every vehicle of a team, its field families judged by their own `[family.success]`; the
//! slow suite's 30 tows each drag less than the tank's load at its curve's speed; the gusts
//! suite's 36 tows each meet one scheduled push of 2–3.5 mN on the load, none of them
//! load_drift's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::common::flotilla;
use flotilla::control::default_cable_angles;
use flotilla::control::registry::Registry;
use flotilla::sweep::scenario::blames;
use flotilla::sweep::spec::TEAM_KEY;
use flotilla::sweep::Plan;
use flotilla::world::{load_world, VehicleStart};

const PAPER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");

const STANDARD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/suites/standard.toml");

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("suite")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

/// The tiny suite: `team` (N = 2, 3 × stern/centre hitch: 4 scenarios) and `circle` (1).
/// Written per test (`tag`), so that tests running at once never read a half-written file.
fn tiny(tag: &str) -> PathBuf {
    let text = format!(
        "name = \"tiny\"\ncontrollers = [\"geometric\", \"formation_pd\"]\nseeds = 2\nseed = 5\n\
         [success]\nsettled_rms_max = 0.07\nslack_fraction_settled_max = 0.05\n\
         [[family]]\nname = \"team\"\nworld = \"{w}\"\n\
         set = [\"simulation.duration=3.0\", \"simulation.settle_time=1.0\"]\n\
         [[family.param]]\nname = \"vehicles\"\nkey = \"team.size\"\nvalues = [2, 3]\n\
         [[family.param]]\nname = \"hitch\"\nkey = \"vehicles.*.cable.vehicle_attach\"\n\
         template = \"[{{}}, 0.0]\"\nvalues = [-0.06, 0.0]\n\
         [[family]]\nname = \"circle\"\nworld = \"{w}\"\n\
         set = [\"simulation.duration=3.0\", \"simulation.settle_time=1.0\", \
         \"reference={{kind=\\\"circle\\\",center=[0.0,0.0],radius=0.8,speed=0.06}}\"]\n",
        w = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml")
    );
    let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("tiny_{tag}.suite.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

const SCENARIOS: usize = 5;
const RUNS: usize = SCENARIOS * 2 * 2;

fn suite(spec: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "suite",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, stdout, stderr) = flotilla(&args);
    assert_eq!(code, 0, "suite {extra:?}\n{stdout}\n{stderr}");
    stdout
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// results.csv as maps of column → value.
fn rows(out: &Path) -> Vec<BTreeMap<String, String>> {
    let text = read(&out.join("results.csv"));
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|x| {
            header
                .iter()
                .cloned()
                .zip(x.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn a_tiny_suite_writes_a_scorecard_that_agrees_with_its_results() {
    let spec = tiny("scorecard");
    let out = dir("tiny");
    let stdout = suite(&spec, &out, &[]);
    assert!(
        stdout.contains(&format!("{RUNS} runs in the suite")),
        "{stdout}"
    );
    for f in ["results.csv", "scorecard.md", "scorecard.svg", "suite.json"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let rows = rows(&out);
    assert_eq!(rows.len(), RUNS);
    // both outcomes occur, so the counts below are not all zeros (measured: geometric 6 of 10,
    // formation_pd 4 of 10)
    let ok = rows.iter().filter(|r| r["success"] == "true").count();
    assert!(0 < ok && ok < RUNS, "{ok} of {RUNS} succeeded");
    let md = read(&out.join("scorecard.md"));
    // per controller: runs and successes as counted from results.csv
    for c in ["geometric", "formation_pd"] {
        let mine: Vec<_> = rows.iter().filter(|r| r["controller"] == c).collect();
        let ok = mine.iter().filter(|r| r["success"] == "true").count();
        let line = format!("| {c} | {} | {ok} |", mine.len());
        assert!(md.contains(&line), "`{line}` missing from:\n{md}");
        // per family
        for (fam, n) in [("team", 4), ("circle", 1)] {
            let f: Vec<_> = mine.iter().filter(|r| r["family"] == fam).collect();
            assert_eq!(f.len(), n * 2, "{fam}");
            let ok = f.iter().filter(|r| r["success"] == "true").count();
            assert!(
                md.lines()
                    .find(|l| l.starts_with(&format!("| {fam} | {n} |")))
                    .is_some_and(|l| l.contains(&format!(" {ok} / {} |", f.len()))),
                "{fam}/{c}: {ok} / {} missing from:\n{md}",
                f.len()
            );
        }
    }
    // a row per scenario in the scorecard, a cell per scenario and controller in the SVG
    assert!(md.contains("| 3 | team: vehicles=3 hitch=0.0 |"), "{md}");
    assert!(md.contains("| 4 | circle:  |"), "{md}");
    let svg = read(&out.join("scorecard.svg"));
    assert_eq!(svg.matches("<rect").count(), 1 + SCENARIOS * 2);
    let m: serde_json::Value = serde_json::from_str(&read(&out.join("suite.json"))).unwrap();
    assert_eq!(
        (m["runs_total"].as_u64(), m["cells"].as_u64()),
        (Some(RUNS as u64), Some(5))
    );
    assert_eq!(m["complete"], true);

    // a rerun has nothing to do and changes nothing
    let csv = read(&out.join("results.csv"));
    let again = suite(&spec, &out, &["--jobs", "1"]);
    assert!(
        again.contains(&format!("{RUNS} already done, 0 executed")),
        "{again}"
    );
    assert_eq!(read(&out.join("results.csv")), csv);
    assert_eq!(read(&out.join("scorecard.md")), md);
}

#[test]
fn merged_suite_shards_equal_the_unsharded_suite() {
    let spec = tiny("shards");
    let full = dir("shard_full");
    suite(&spec, &full, &["--jobs", "2"]);
    let root = dir("shards");
    let (s0, s1) = (root.join("s0"), root.join("s1"));
    suite(&spec, &s0, &["--shard", "0/2"]);
    suite(&spec, &s1, &["--shard", "1/2"]);
    let merged = root.join("merged");
    let (code, stdout, stderr) = flotilla(&[
        "merge",
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("runs in the suite"), "{stdout}");
    for f in ["results.csv", "scorecard.md", "scorecard.svg"] {
        assert_eq!(read(&merged.join(f)), read(&full.join(f)), "{f}");
    }
    assert!(merged.join("suite.json").exists());
}

#[test]
fn the_team_size_axis_gives_n_vehicles() {
    let spec = tiny("team");
    let out = dir("team");
    suite(&spec, &out, &["--shard", "0/1"]);
    for r in rows(&out).iter().filter(|r| r["family"] == "team") {
        let n: usize = r["vehicles"].parse().unwrap();
        // cable k has metrics exactly when vehicle k exists (the header holds 3 cables)
        for k in 0..3 {
            let v = &r[&format!("c{k}_peak_tension_n")];
            assert_eq!(!v.is_empty(), k < n, "N = {n}, cable {k}: `{v}`");
        }
    }
    // the family without the axis keeps the base world's two vehicles
    for r in rows(&out).iter().filter(|r| r["family"] == "circle") {
        assert!(!r["c1_peak_tension_n"].is_empty() && r["c2_peak_tension_n"].is_empty());
    }
}

#[test]
fn the_standard_suite_has_at_least_48_valid_scenarios() {
    let reg = Registry::builtin();
    let plan = Plan::load_suite(Path::new(STANDARD), &reg).unwrap_or_else(|e| panic!("{e}"));
    // 157 scenarios (50 reference × N × hitch, 6 circle sizes, 38 perturbed, 24 on chains,
    // 6 with every imperfection, 6 wide fans, 8 loads that coast, 19 at field scale)
    assert_eq!(plan.cells, 157, "{} scenarios", plan.cells);
    assert!(plan.seeds >= 3);
    let names: Vec<String> = reg.names().split(", ").map(String::from).collect();
    assert_eq!(
        plan.controllers.len(),
        names.len(),
        "every registered controller"
    );
    assert_eq!(plan.success.settled_rms_max, 0.02);
    assert_eq!(plan.success.slack_fraction_settled_max, Some(0.05));
    // the field families judge at their own scale
    let field: Vec<_> = plan
        .families
        .iter()
        .filter(|f| f.name.starts_with("field_"))
        .collect();
    assert_eq!(field.len(), 3);
    assert!(field
        .iter()
        .all(|f| f.success.as_ref().map(|s| s.settled_rms_max) == Some(0.5)));
    // every scenario is a valid world whose reference fits the tank: checked before the one
    // run of this shard
    let out = dir("standard_one");
    let total = plan.total_runs().unwrap();
    let stdout = suite(
        Path::new(STANDARD),
        &out,
        &["--shard", &format!("0/{total}")],
    );
    assert!(
        stdout.contains(&format!("{total} runs in the suite, 1 in this shard")),
        "{stdout}"
    );
}

/// The registry, the path and the plan of `suites/<name>.toml`.
fn bundled(name: &str) -> (Registry, PathBuf, Plan) {
    let reg = Registry::builtin();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("suites/{name}.toml"));
    let plan = Plan::load_suite(&path, &reg).unwrap_or_else(|e| panic!("{e}"));
    (reg, path, plan)
}

#[test]
fn the_loads_suites_plan_72_coasting_loads_each() {
    let (reg, _, plan) = bundled("loads");
    // four paths × N = 2, 3 × three masses × three inertias
    assert_eq!(plan.cells, 72, "{} scenarios", plan.cells);
    assert_eq!(plan.families.len(), 4);
    assert_eq!(plan.controllers.len(), reg.names().split(", ").count());
    assert_eq!(plan.success.settled_rms_max, 0.02);
    // and its realistic twin: N = 2, 4, the geometric family, two seeds
    let (_, _, plan) = bundled("loads_realism");
    assert_eq!(plan.cells, 72, "{} scenarios", plan.cells);
    assert_eq!((plan.controllers.len(), plan.seeds), (2, 2));
}

#[test]
fn the_heavy_lines_suite_plans_28_chains_off_the_standard_suites() {
    let (reg, _, plan) = bundled("heavy_lines");
    // tan: three weights × N = 2, 3 × two hitches; circle and line: two weights each
    assert_eq!(plan.cells, 28, "{} scenarios", plan.cells);
    assert_eq!(plan.families.len(), 3);
    assert_eq!(plan.controllers.len(), reg.names().split(", ").count());
    assert_eq!(plan.seeds, 1);
}

#[test]
fn the_drawn_chains_suite_gives_every_vehicle_one_drawn_line() {
    let (_, _, plan) = bundled("chain_drawn");
    // three paths × N = 2..4 × two hitches, two draws each, five controllers
    assert_eq!(plan.cells, 18, "{} scenarios", plan.cells);
    assert_eq!(plan.draws, 2);
    assert_eq!(plan.families.len(), 3);
    assert_eq!(plan.controllers.len(), 5);
    let mut weights = Vec::new();
    for cell in 0..plan.cells {
        let (fam, _) = plan.family_of(cell);
        for draw in 0..plan.draws {
            let w = load_world(&plan.world_path(fam), &plan.overrides(cell, draw))
                .unwrap_or_else(|e| panic!("{e}"));
            let first = &w.vehicles[0];
            let flotilla::world::CableModel::Chain {
                mass_per_length,
                diameter,
                ..
            } = first.cable.model
            else {
                panic!("{:?}", first.cable.model)
            };
            assert!(
                (0.002..=0.08).contains(&mass_per_length),
                "{mass_per_length}"
            );
            assert!((0.0015..=0.005).contains(&diameter), "{diameter}");
            assert!((0.25..=0.45).contains(&first.cable.length));
            // the draw is every vehicle's, not only the replicated first one's
            assert!(w.vehicles.len() >= 2);
            assert!(w.vehicles.iter().all(|v| v.cable == first.cable));
            weights.push(mass_per_length);
        }
    }
    // log-uniform over 40×: the draws span most of it
    let (lo, hi) = weights
        .iter()
        .fold((1.0f64, 0.0f64), |(a, b), m| (a.min(*m), b.max(*m)));
    assert!(lo < 0.005 && hi > 0.04, "{lo} {hi}");
}

#[test]
fn the_slow_suite_plans_30_tows_whose_load_drags_less_than_the_tanks() {
    let (_, path, plan) = bundled("slow");
    // five paths × N = 2..4 × two hitches, geometric and mpc
    assert_eq!(plan.cells, 30, "{} scenarios", plan.cells);
    assert_eq!(plan.families.len(), 5);
    assert_eq!(plan.controllers, ["geometric", "mpc"]);
    // what the suite checks: a tow whose load's drag at the reference's speed is below the
    // tank's on its curve, where mpc's tension floor is lowered
    let drag = |w: &flotilla::world::World| {
        let (d, v) = (w.load.drag, w.reference.nominal_speed());
        (d.xu + d.xuu * v) * v
    };
    let tank = drag(
        &load_world(
            Path::new(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/worlds/paper_tank.toml"
            )),
            &[],
        )
        .unwrap(),
    );
    for f in &plan.families {
        let world = path.parent().unwrap().join(&f.world);
        let w = load_world(&world, &f.set).unwrap_or_else(|e| panic!("{e}"));
        let ratio = drag(&w) / tank;
        // measured: 0.29 (the circle at 3 cm/s), 0.40, 0.52, 0.41, 0.50 (the halved drag)
        assert!(
            ratio > 0.25 && ratio < 0.55,
            "{}: drag ratio {ratio}",
            f.name
        );
    }
}

#[test]
fn the_gusts_suite_plans_36_tows_each_pushed_once_on_the_load() {
    let (reg, path, plan) = bundled("gusts");
    // six pushes × N = 2..4 × two hitches, every controller
    assert_eq!(plan.cells, 36, "{} scenarios", plan.cells);
    assert_eq!(plan.families.len(), 6);
    assert_eq!(plan.controllers.len(), reg.names().split(", ").count());
    let standard = [0.00127, 0.00272]; // load_drift's, in the standard suite
    for f in &plan.families {
        let world = path.parent().unwrap().join(&f.world);
        let w = load_world(&world, &f.set).unwrap_or_else(|e| panic!("{e}"));
        let gusts = &w.disturbances.gusts_at;
        assert_eq!(gusts.len(), 1, "{}: {} gusts", f.name, gusts.len());
        let g = &gusts[0];
        assert!(
            matches!(g.body, flotilla::world::BodyRef::Load(_)),
            "{}: not on the load",
            f.name
        );
        let push = g.force[0].hypot(g.force[1]);
        assert!((0.0019..=0.0036).contains(&push), "{}: {push} N", f.name);
        assert!(
            g.force != standard || g.t != 5.0,
            "{}: load_drift's gust",
            f.name
        );
        assert!(
            g.t + g.duration < w.simulation.duration,
            "{}: the push outlasts the run",
            f.name
        );
    }
}

#[test]
fn the_standard_suite_plans_24_chain_scenarios_with_every_line_set() {
    let reg = Registry::builtin();
    let plan = Plan::load_suite(Path::new(STANDARD), &reg).unwrap_or_else(|e| panic!("{e}"));
    let chain: Vec<_> = plan
        .families
        .iter()
        .filter(|f| f.world.ends_with("paper_tank_chain.toml"))
        .collect();
    let names: Vec<&str> = chain.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "chain_light_tan",
            "chain_heavy_tan",
            "chain_light_circle",
            "chain_light_line"
        ]
    );
    assert_eq!(chain.iter().map(|f| f.cells).sum::<u64>(), 24);
    // the heavy family's line is every vehicle's, not only the replicated first one's
    let o = [
        "team.size=4".to_string(),
        "vehicles.*.cable.model.mass_per_length=0.05".to_string(),
    ];
    let w = load_world(
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/worlds/paper_tank_chain.toml"
        )),
        &o,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(w.vehicles.len(), 4);
    for v in &w.vehicles {
        match v.cable.model {
            flotilla::world::CableModel::Chain {
                mass_per_length, ..
            } => assert_eq!(mass_per_length, 0.05),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn a_team_of_four_on_the_default_fan_all_hitched_at_the_centre() {
    let o = [
        "team.size=4".to_string(),
        "vehicles.*.cable.vehicle_attach=[0.0, 0.0]".to_string(),
        "vehicles.0.start.slack=0.1".to_string(),
    ];
    let w = load_world(std::path::Path::new(PAPER), &o).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(w.vehicles.len(), 4);
    for (i, (v, a)) in w.vehicles.iter().zip(default_cable_angles(4)).enumerate() {
        assert_eq!(v.cable.length, 0.30, "cable length unchanged");
        assert_eq!(v.cable.vehicle_attach, [0.0, 0.0]);
        assert_eq!(v.mass, 0.045);
        let slack = if i == 0 { 0.1 } else { 0.0 };
        assert_eq!(
            v.start,
            VehicleStart::Cable {
                angle: a,
                heading: a,
                slack
            }
        );
    }
}

#[test]
fn a_star_key_follows_the_base_world_without_a_team() {
    let w = load_world(Path::new(PAPER), &["vehicles.*.mass=0.05".into()]).unwrap();
    assert_eq!(w.vehicles.len(), 2);
    assert!(w.vehicles.iter().all(|v| v.mass == 0.05));
    assert!(blames("vehicles[3].cable.length", "vehicles.*.cable"));
    assert!(!blames("vehicles[3].start", "vehicles.*.cable"));
    assert!(blames("vehicles[1].start", TEAM_KEY));
}
