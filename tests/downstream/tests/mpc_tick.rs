//! A crate that depends on flotilla (the core alone) gets the allocation-free `mpc`: after
//! warm-up its control tick, with the rest of the loop on the ideal plant, performs no heap
//! allocation. Upstream clarabel 0.11 allocates on every solve (vendor/clarabel/PATCH.md), so
//! this fails if the patched solver stops reaching embedders.

use flotilla::control::registry::Registry;
use flotilla::runner::{Episode, PlantKind};
use flotilla::world::{load_world, Model};

// the root's test binaries' counting allocator, as this crate's own global allocator
#[path = "../../counting_alloc/mod.rs"]
mod counting_alloc;
use counting_alloc::allocations;

#[test]
fn the_mpc_tick_does_not_allocate_in_an_embedding_crate() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../worlds/paper_tank.toml");
    let world = load_world(path.as_ref(), &[]).expect("the bundled world loads");
    let registry = Registry::builtin();
    let model = Model::compile(&world, &registry).expect("the bundled world compiles");
    let mut episode = Episode::of(&model);
    episode.controller = "mpc".into();
    episode.plant = PlantKind::Ideal;
    let mut runner = episode
        .runner(&model, &registry)
        .expect("mpc runs the paper tank");
    for _ in 0..600 {
        assert!(
            runner.step(),
            "the warm-up ended: {:?}",
            runner.termination()
        );
    }
    let before = allocations();
    let probe = std::hint::black_box(vec![0u8; 16]);
    assert!(allocations() > before, "the counting allocator counts");
    drop(probe);
    let before = allocations();
    for _ in 0..2000 {
        assert!(runner.step(), "the run ended: {:?}", runner.termination());
    }
    assert_eq!(
        allocations() - before,
        0,
        "allocations in 2000 steps of mpc"
    );
}
