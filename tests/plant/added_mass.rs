//! Anisotropic added mass (`added_mass.anisotropic = true`): a hull with surge ≠ sway added
//! mass accelerates along its two axes as (m + surge) and (m + sway), although Rapier has one
//! scalar mass, and the explicit scheme's stability rule |Δ| ≤ (m + m_a)/2 rejects worlds beyond
//! it, naming the field. Off by default, where the mean stays folded into the mass.

use crate::support;

use flotilla::world::{validate, AddedMass, BodyRef, LoadName, ScheduledGust, World};

/// Speed of the free load after pushing it along world x for 2 s, facing `heading`.
fn pushed(heading: f64, added: AddedMass) -> f64 {
    let mut w: World = support::free_load(heading);
    w.load.added_mass = added;
    w.simulation.duration = 2.0;
    w.disturbances.gusts_at = vec![ScheduledGust {
        t: 0.0,
        body: BodyRef::Load(LoadName::Load),
        force: [0.01, 0.0],
        duration: 2.0,
    }];
    support::assert_valid(&w);
    let mut r = support::runner(&w, Box::new(support::Idle));
    while r.step() {}
    let s = r.plant().state().load;
    assert!(s.yaw_rate.abs() < 1e-6, "turned: r = {}", s.yaw_rate);
    s.velocity.norm()
}

#[test]
fn surge_and_sway_accelerate_with_their_own_added_mass() {
    let a = AddedMass {
        surge: 0.02,
        sway: 0.08,
        yaw: 0.0,
        anisotropic: true,
    };
    let m = 0.10;
    let surge = pushed(0.0, a);
    let sway = pushed(std::f64::consts::FRAC_PI_2, a);
    assert!(
        (surge - 0.01 * 2.0 / (m + 0.02)).abs() < 0.02 * surge,
        "surge speed {surge}"
    );
    assert!(
        (sway - 0.01 * 2.0 / (m + 0.08)).abs() < 0.02 * sway,
        "sway speed {sway}"
    );
    let ratio = surge / sway;
    let expect = (m + 0.08) / (m + 0.02);
    assert!(
        (ratio - expect).abs() < 0.02 * expect,
        "ratio {ratio} vs {expect}"
    );
    // off: the mean is folded, both axes alike
    let off = AddedMass {
        anisotropic: false,
        ..a
    };
    let (s0, s1) = (pushed(0.0, off), pushed(std::f64::consts::FRAC_PI_2, off));
    assert!((s0 - s1).abs() < 1e-6 * s0, "{s0} vs {s1}");
}

#[test]
fn the_stability_rule_rejects_too_much_anisotropy() {
    let mut w = support::paper();
    w.vehicles[1].added_mass = AddedMass {
        surge: 0.0,
        sway: 0.5,
        yaw: 0.0,
        anisotropic: true,
    };
    let p = validate(&w);
    assert!(
        p.iter()
            .any(|(f, r)| f == "vehicles[1].added_mass.anisotropic"
                && r.contains("stable only for |surge − sway|/2")),
        "{p:?}"
    );
    // the same numbers without the anisotropic force are fine, and so is a milder hull
    w.vehicles[1].added_mass.anisotropic = false;
    assert!(validate(&w).is_empty());
    w.vehicles[1].added_mass = AddedMass {
        surge: 0.005,
        sway: 0.045,
        yaw: 0.0,
        anisotropic: true,
    };
    assert!(validate(&w).is_empty(), "{:?}", validate(&w));
}
