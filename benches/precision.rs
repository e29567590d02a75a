//! rapier2d (f32) against rapier2d-f64: the same star scene (N 45 g vehicles on rope joints to
//! one 0.1 kg load, body-frame drag re-applied every step, dt = 1/240, 4 substeps) stepped in
//! both precisions: the engine's own cost of the plant's choice of f64 (docs/plant.md,
//! "Precision"; the tension figures are `examples/tension_precision.rs`). Run: `cargo bench --bench precision --features precision-bench`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

macro_rules! scene {
    ($modname:ident, $krate:ident, $real:ty) => {
        mod $modname {
            use $krate::prelude::*;
            type R = $real;

            pub struct Scene {
                pipeline: PhysicsPipeline,
                params: IntegrationParameters,
                islands: IslandManager,
                broad: DefaultBroadPhase,
                narrow: NarrowPhase,
                bodies: RigidBodySet,
                colliders: ColliderSet,
                joints: ImpulseJointSet,
                multibody: MultibodyJointSet,
                soft: SoftBodySet,
                ccd: CCDSolver,
                handles: Vec<RigidBodyHandle>,
                t: R,
            }

            impl Scene {
                pub fn star(n: usize) -> Self {
                    let params = IntegrationParameters {
                        dt: 1.0 / 240.0,
                        num_solver_iterations: 4,
                        ..Default::default()
                    };
                    let mut bodies = RigidBodySet::new();
                    let mut joints = ImpulseJointSet::new();
                    let load = bodies.insert(
                        RigidBodyBuilder::dynamic()
                            .additional_mass_properties(MassProperties::new(
                                Vector::ZERO,
                                0.1,
                                1e-4,
                            ))
                            .can_sleep(false),
                    );
                    let mut handles = vec![load];
                    for i in 0..n {
                        let a = -0.5 + i as R / (n.max(2) - 1) as R;
                        let p = Vector::new(0.05 + 0.36 * a.cos(), 0.36 * a.sin());
                        let h = bodies.insert(
                            RigidBodyBuilder::dynamic()
                                .translation(p)
                                .rotation(a)
                                .additional_mass_properties(MassProperties::new(
                                    Vector::ZERO,
                                    0.045,
                                    5.4e-5,
                                ))
                                .can_sleep(false),
                        );
                        joints.insert(
                            h,
                            load,
                            RopeJointBuilder::new(0.3)
                                .local_anchor1(Vector::new(-0.06, 0.0))
                                .local_anchor2(Vector::new(0.05, 0.0))
                                .contacts_enabled(false),
                            true,
                        );
                        handles.push(h);
                    }
                    Scene {
                        pipeline: PhysicsPipeline::new(),
                        params,
                        islands: IslandManager::new(),
                        broad: DefaultBroadPhase::default(),
                        narrow: NarrowPhase::new(),
                        bodies,
                        colliders: ColliderSet::new(),
                        joints,
                        multibody: MultibodyJointSet::new(),
                        soft: SoftBodySet::new(),
                        ccd: CCDSolver::new(),
                        handles,
                        t: 0.0,
                    }
                }

                pub fn step(&mut self) {
                    self.t += self.params.dt;
                    for (k, h) in self.handles.iter().enumerate() {
                        let b = &mut self.bodies[*h];
                        let rot = *b.rotation();
                        let vb = rot.inverse_transform_vector(b.linvel());
                        let r = b.angvel();
                        let thrust = if k == 0 {
                            0.0
                        } else {
                            0.02 + 0.01 * (self.t + k as R).sin()
                        };
                        let f = Vector::new(
                            thrust - (0.02 * vb.x + 0.1 * vb.x.abs() * vb.x),
                            -(0.4 * vb.y + 2.0 * vb.y.abs() * vb.y),
                        );
                        b.reset_forces(false);
                        b.reset_torques(false);
                        b.add_force(rot.transform_vector(f), false);
                        b.add_torque(-(1e-5 * r + 1e-4 * r.abs() * r), false);
                    }
                    self.pipeline.step(
                        Vector::ZERO,
                        &self.params,
                        &mut self.islands,
                        &mut self.broad,
                        &mut self.narrow,
                        &mut self.bodies,
                        &mut self.colliders,
                        &mut self.joints,
                        &mut self.multibody,
                        &mut self.soft,
                        &mut self.ccd,
                        &(),
                        &(),
                    );
                }

                /// Largest rope stretch (d − L)/L, in f64.
                pub fn max_stretch(&self) -> f64 {
                    let load = &self.bodies[self.handles[0]];
                    let pl = load.position().transform_point(Vector::new(0.05, 0.0));
                    self.handles[1..]
                        .iter()
                        .map(|h| {
                            let b = &self.bodies[*h];
                            let pv = b.position().transform_point(Vector::new(-0.06, 0.0));
                            ((pv - pl).length() as f64 - 0.3) / 0.3
                        })
                        .fold(0.0, f64::max)
                }
            }
        }
    };
}

scene!(single, rapier2d, f32);
scene!(double, rapier2d_f64, f64);

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("precision_star_step");
    for n in [2usize, 8, 32] {
        g.throughput(Throughput::Elements(1));
        g.bench_with_input(BenchmarkId::new("f32", n), &n, |b, &n| {
            let mut s = single::Scene::star(n);
            for _ in 0..2400 {
                s.step();
            }
            b.iter(|| s.step());
        });
        g.bench_with_input(BenchmarkId::new("f64", n), &n, |b, &n| {
            let mut s = double::Scene::star(n);
            for _ in 0..2400 {
                s.step();
            }
            b.iter(|| s.step());
        });
        // stretch after 60 s of the same forcing, printed next to the timings
        let (mut a, mut d) = (single::Scene::star(n), double::Scene::star(n));
        let (mut sa, mut sd) = (0f64, 0f64);
        for _ in 0..14_400 {
            a.step();
            d.step();
            sa = sa.max(a.max_stretch());
            sd = sd.max(d.max_stretch());
        }
        println!("N = {n}: max rope stretch over 60 s: f32 {sa:.2e}, f64 {sd:.2e}");
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
