//! Criterion cost of one chain cable's outer step, the plant's hot path on chain worlds: the
//! bench star's line (K = 20, 0.30 m, EA = 100 N, the paper tank's light line) towed taut at
//! 0.1 m/s by a hull whose mobility it answers (a 0.3 kg body), with the implicit integrator
//! at its default snap sub-steps (19 at 1/240 s) and with the explicit one, timed per step
//! (`Throughput::Elements(1)`). A held tow keeps every implicit step on its coarse try, as
//! the bench star does on 99.9 % of its chain steps (measured with a counter, stop 37).
//! Run: `cargo bench --bench chain`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use flotilla::chain::{Chain, ChainEnd, ChainSpec, Integrator};
use nalgebra::{Matrix2, Vector2};

const DT: f64 = 1.0 / 240.0;

fn line() -> ChainSpec {
    ChainSpec {
        segments: 20,
        length: 0.30,
        mass_per_length: 0.002,
        ea: 100.0,
        damping: 0.002,
        diameter: 0.0015,
        cdn: 1.2,
        cdt: 0.008,
        added_mass_n: 1.0,
    }
}

/// A taut line (chord 0.1 % over its length) whose two ends move east at 0.1 m/s, each on a
/// body of 0.3 kg that the chain's pull decelerates.
fn towed(integrator: Integrator) -> (Chain, [ChainEnd; 2]) {
    let spec = line();
    let (a, b) = (Vector2::new(0.3003, 0.0), Vector2::zeros());
    let substeps = match integrator {
        Integrator::Explicit => Chain::substeps_for(&spec, DT) as usize,
        Integrator::Implicit => 19,
    };
    let chain = Chain::new(spec, a, b, substeps)
        .with_integrator(integrator)
        .with_body_substeps(4);
    // the pull of the line at that stretch, T = EA·ε: the bodies' other forces balance it
    let pull = Vector2::new(spec.ea * 1e-3, 0.0);
    let end = |position, force| ChainEnd {
        position,
        velocity: Vector2::new(0.1, 0.0),
        acceleration: Vector2::zeros(),
        mobility: Matrix2::identity() / 0.3,
        force,
    };
    (chain, [end(a, -pull), end(b, pull)])
}

fn chain_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("chain_step");
    group.throughput(Throughput::Elements(1));
    for (name, integrator) in [
        ("implicit", Integrator::Implicit),
        ("explicit", Integrator::Explicit),
    ] {
        let (mut chain, mut ends) = towed(integrator);
        let still = |_: Vector2<f64>| Vector2::zeros();
        // the ends carried along at constant speed: the line stays taut and calm
        let advance = |chain: &mut Chain, ends: &mut [ChainEnd; 2]| {
            let out = chain.step_coupled(ends, DT, &still);
            for e in ends.iter_mut() {
                e.position += e.velocity * DT;
            }
            out
        };
        for _ in 0..2400 {
            advance(&mut chain, &mut ends);
        }
        group.bench_function(BenchmarkId::new(name, 20), |bch| {
            bch.iter(|| advance(&mut chain, &mut ends))
        });
    }
    group.finish();
}

criterion_group!(benches, chain_step);
criterion_main!(benches);
