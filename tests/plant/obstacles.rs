//! Static obstacles (`[[obstacles]]`, `src/world/obstacles.rs`): a hull's clearance to a
//! circle, a box and a polygon matches plane geometry (1e-12 m); an obstacle on the path is a
//! collider the tow hits (counted as `obstacle_hits` and among the `collisions`, the smallest
//! clearance 0; each hull's clearance in the log, whose smallest is the metric's), which ends
//! the run as `hit_obstacle` when `monitors.end_on_obstacle_hit` is set; the controllers are
//! told the obstacles; the file form parses; bad obstacles, and a hull that starts on one, are
//! refused by name, and the ideal plant refuses obstacles.

use crate::support;

use flotilla::ideal::tow_model;
use flotilla::world::{clearance, load_str, Hull, Obstacle, ObstacleShape, Pose2};

fn pose(x: f64, y: f64, heading: f64) -> Pose2 {
    Pose2 { x, y, heading }
}

#[test]
fn clearance_to_an_obstacle_matches_plane_geometry() {
    let buoy = Obstacle::Circle {
        center: [0.4, -0.3],
        radius: 0.07,
    };
    let pier = Obstacle::Box {
        center: [2.0, 1.0],
        size: [1.0, 0.2],
        angle: 0.5,
    };
    let wedge = Obstacle::Polygon {
        // clockwise on purpose: either way round is a polygon
        points: vec![[-2.0, 0.0], [-2.0, 1.0], [-1.0, 0.0]],
    };
    let shapes: Vec<ObstacleShape> = [&buoy, &pier, &wedge]
        .iter()
        .map(|o| ObstacleShape::new(o))
        .collect();
    let disc = Hull::Circle { radius: 0.05 };
    let mut worst: f64 = 0.0;
    for (x, y) in [(1.0, 0.2), (0.4, 0.9), (-0.3, -1.1), (0.47, -0.41)] {
        // a disc to the buoy: the centres' distance less both radii
        let want = ((x - 0.4f64).powi(2) + (y + 0.3f64).powi(2)).sqrt() - 0.05 - 0.07;
        let got = shapes[0].distance(&disc, &pose(x, y, 0.3));
        worst = worst.max((got - want.max(0.0)).abs());
    }
    // a disc to the pier, in the pier's frame: the point's distance to the rectangle
    let (s, c) = 0.5f64.sin_cos();
    for (x, y) in [(2.0, 1.8), (3.2, 1.5), (1.0, 0.0), (2.9, 2.0)] {
        let (dx, dy) = (x - 2.0, y - 1.0);
        let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
        let (ou, ov) = ((u.abs() - 0.5).max(0.0), (v.abs() - 0.1).max(0.0));
        let want = (ou.hypot(ov) - 0.05).max(0.0);
        let got = shapes[1].distance(&disc, &pose(x, y, 0.0));
        worst = worst.max((got - want).abs());
    }
    // a box hull square on the wedge's vertical side: the gap along x
    let hull = Hull::Box {
        length: 0.2,
        width: 0.1,
    };
    let got = shapes[2].distance(&hull, &pose(-2.5, 0.5, 0.0));
    worst = worst.max((got - (2.5 - 2.0 - 0.1)).abs());
    eprintln!("worst clearance error {worst:e} m");
    // measured 1.1e-16
    assert!(worst <= 1e-12, "worst clearance error {worst:e} m");
    // the nearest of them
    let near = clearance(&shapes, &disc, &pose(0.4, 0.0, 0.0));
    assert!((near - (0.3 - 0.12)).abs() <= 1e-12, "{near}");
    assert_eq!(clearance(&[], &disc, &pose(0.0, 0.0, 0.0)), f64::INFINITY);
}

/// The paper tank with a buoy of radius 5 cm on the load's path at x = 0.2 m.
fn buoy_on_the_path() -> flotilla::world::World {
    let mut w = support::paper();
    let y = (2.0 * 0.2 / std::f64::consts::PI).tan();
    w.obstacles = vec![Obstacle::Circle {
        center: [0.2, y],
        radius: 0.05,
    }];
    support::assert_valid(&w);
    w
}

#[test]
fn a_tow_through_a_buoy_hits_it_and_the_monitor_can_end_the_run() {
    let w = buoy_on_the_path();
    let run = |w: &flotilla::world::World| {
        support::runner(w, support::world_controller(w))
            .run(None::<&mut Vec<u8>>)
            .expect("run")
    };
    let m = run(&w);
    eprintln!(
        "hits {}, collisions {}, min clearance {:?}, termination {}",
        m.obstacle_hits,
        m.collisions,
        m.min_clearance_m,
        m.termination.as_str()
    );
    assert_eq!(m.termination.as_str(), "completed");
    assert!(m.obstacle_hits >= 1, "{m:?}");
    assert!(m.collisions >= m.obstacle_hits);
    assert_eq!(m.min_clearance_m, Some(0.0));
    // the log carries each hull's clearance at every row; its smallest is the metric's
    let mut log = Vec::new();
    let m2 = support::runner(&w, support::world_controller(&w))
        .run(Some(&mut log))
        .expect("run");
    let text = String::from_utf8(log).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cols: Vec<usize> = ["load_clearance", "v0_clearance", "v1_clearance"]
        .iter()
        .map(|c| header.iter().position(|h| h == c).expect(c))
        .collect();
    let logged = lines
        .flat_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            cols.iter()
                .map(|&c| f[c].parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .fold(f64::INFINITY, f64::min);
    assert_eq!(Some(logged), m2.min_clearance_m);
    // the calm tank: no obstacle figures
    let calm = run(&support::paper());
    assert_eq!((calm.obstacle_hits, calm.min_clearance_m), (0, None));
    // with the monitor on, the first hit ends the run
    let mut stop = w.clone();
    stop.monitors.end_on_obstacle_hit = true;
    let m = run(&stop);
    assert_eq!(m.termination.as_str(), "hit_obstacle", "{m:?}");
    assert!(m.termination_detail.contains("touched an obstacle"));
    assert!(m.sim_time_s < w.simulation.duration);
    // and the controller is told where the buoy is
    let model = support::model(&w);
    assert_eq!(model.plant_info().obstacles, w.obstacles);
}

#[test]
fn obstacles_parse_from_the_file_and_bad_ones_are_refused_by_name() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/worlds/paper_tank.toml"
    ))
    .unwrap();
    let with = format!(
        "{text}\n[[obstacles]]\nshape = \"circle\"\ncenter = [0.0, 1.2]\nradius = 0.1\n\n\
         [[obstacles]]\nshape = \"box\"\ncenter = [0.0, -1.3]\nsize = [2.0, 0.1]\nangle = 0.1\n\n\
         [[obstacles]]\nshape = \"polygon\"\npoints = [[1.2, 1.2], [1.4, 1.2], [1.3, 1.4]]\n"
    );
    let w = load_str(&with, "channel.toml").expect("parses");
    assert_eq!(w.obstacles.len(), 3);
    assert_eq!(w.obstacles[1].kind(), "box");
    // bad values
    let mut w = support::paper();
    w.obstacles = vec![
        Obstacle::Circle {
            center: [f64::NAN, 0.0],
            radius: -1.0,
        },
        Obstacle::Box {
            center: [0.0, 1.2],
            size: [0.0, 1.0],
            angle: 0.0,
        },
        Obstacle::Polygon {
            // a dart: concave at its second corner
            points: vec![[0.0, 1.0], [0.5, 1.2], [1.0, 1.0], [0.5, 1.5]],
        },
        Obstacle::Polygon {
            points: vec![[0.0, 1.0], [0.5, 1.0]],
        },
    ];
    let problems = flotilla::world::validate(&w);
    let find = |f: &str, says: &str| {
        problems
            .iter()
            .any(|(field, rule)| field == f && rule.contains(says))
    };
    assert!(find("obstacles[0].center", "finite"), "{problems:?}");
    assert!(find("obstacles[0].radius", "> 0"), "{problems:?}");
    assert!(find("obstacles[1].size", "> 0"), "{problems:?}");
    assert!(find("obstacles[2].points", "convex"), "{problems:?}");
    assert!(find("obstacles[3].points", "3 to 64"), "{problems:?}");
    // a hull that starts on a buoy
    let mut w = support::paper();
    let p = w.load_start();
    w.obstacles = vec![Obstacle::Circle {
        center: [p.x + 0.02, p.y],
        radius: 0.03,
    }];
    let problems = flotilla::world::validate(&w);
    assert!(
        problems
            .iter()
            .any(|(f, r)| f == "load.start" && r.contains("touches obstacles[0]")),
        "{problems:?}"
    );
    let e = tow_model(&support::model(&buoy_on_the_path())).unwrap_err();
    assert!(e.to_string().contains("obstacles"), "{e}");
}
