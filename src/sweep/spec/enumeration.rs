//! A plan's run enumeration (controller fastest, then replicate, draw, cell), the world seeds
//! and the parameters' values of a (cell, draw) with their overrides, a family's grid
//! positions, and the plan's stable hash.

use std::path::{Path, PathBuf};

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution;

use super::{Axis, Family, Param, Plan, RunId, Success};

/// Streams with this bit set give the random draws; the others the world seeds.
const DRAW_STREAM: u64 = 1 << 63;

impl Plan {
    /// The path of a family's base world (relative to the spec file).
    pub fn world_path(&self, family: &Family) -> PathBuf {
        self.spec_file
            .parent()
            .unwrap_or(Path::new(""))
            .join(&family.world)
    }

    /// Runs in the whole plan: cells × draws × seeds × controllers.
    pub fn total_runs(&self) -> Option<u64> {
        self.cells
            .checked_mul(self.draws)?
            .checked_mul(self.seeds)?
            .checked_mul(self.controllers.len() as u64)
    }

    /// Run `index` of the enumeration: controller fastest, then replicate, draw, cell.
    pub fn run(&self, index: u64) -> RunId {
        let nc = self.controllers.len() as u64;
        let sample = index / nc;
        RunId {
            index,
            cell: sample / (self.seeds * self.draws),
            draw: sample / self.seeds % self.draws,
            replicate: sample % self.seeds,
            controller: (index % nc) as usize,
        }
    }

    /// The world seed of run `index`: the first word of ChaCha8 stream `index / controllers`
    /// of the sweep seed, so every controller of a sample meets the same world. Kept below 2^63
    /// so the seed fits a TOML integer: any run is reproduced by `flotilla run --seed`.
    pub fn world_seed(&self, index: u64) -> u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index / self.controllers.len() as u64);
        rng.next_u64() >> 1
    }

    /// What counts as success in plan-wide `cell`: its family's `[family.success]`, or the
    /// plan's `[success]`.
    pub fn success_of(&self, cell: u64) -> &Success {
        self.family_of(cell)
            .0
            .success
            .as_ref()
            .unwrap_or(&self.success)
    }

    /// The family of plan-wide `cell` and the cell's number within it.
    pub fn family_of(&self, cell: u64) -> (&Family, u64) {
        let f = self
            .families
            .iter()
            .rev()
            .find(|f| f.first_cell <= cell)
            .expect("cell 0 is in the first family");
        (f, cell - f.first_cell)
    }

    /// Every parameter's value in (cell, draw), in the family's order. Random parameters come
    /// from ChaCha8 stream 2^63 + cell·draws + draw of the sweep seed, drawn in spec order.
    pub fn values(&self, cell: u64, draw: u64) -> Vec<toml::Value> {
        let (fam, local) = self.family_of(cell);
        let pos = fam.cell_position(local);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(DRAW_STREAM | (cell * self.draws + draw));
        let mut g = 0;
        fam.params
            .iter()
            .map(|p| match &p.axis {
                Axis::Grid(v) => {
                    g += 1;
                    v[pos[g - 1]].clone()
                }
                Axis::Uniform(b) => toml::Value::Float(
                    (b.low + (b.high - b.low) * rng.random::<f64>()).clamp(b.low, b.high),
                ),
                Axis::LogUniform(b) => {
                    let (a, z) = (b.low.ln(), b.high.ln());
                    toml::Value::Float(
                        (a + (z - a) * rng.random::<f64>())
                            .exp()
                            .clamp(b.low, b.high),
                    )
                }
                Axis::Normal(n) => toml::Value::Float(
                    rand_distr::Normal::new(n.mean, n.std)
                        .map(|d| d.sample(&mut rng))
                        .unwrap_or(n.mean),
                ),
            })
            .collect()
    }

    /// The overrides of (cell, draw): a `team.size=N` first when the family sets the team,
    /// then the family's `set`, then every other parameter's keys. Keys may hold `vehicles.*.`
    /// (every vehicle), which the world loader expands, the team size first.
    pub fn overrides(&self, cell: u64, draw: u64) -> Vec<String> {
        let (fam, _) = self.family_of(cell);
        let values = self.values(cell, draw);
        let mut o: Vec<String> = fam
            .params
            .iter()
            .zip(&values)
            .filter(|(p, _)| p.is_team())
            .flat_map(|(p, v)| p.overrides(v))
            .collect();
        o.extend(fam.set.iter().cloned());
        for (p, v) in fam.params.iter().zip(&values) {
            if !p.is_team() {
                o.extend(p.overrides(v));
            }
        }
        o
    }

    /// A stable hash of the spec's meaning and the base worlds' texts (in family order): two
    /// outputs with the same hash come from the same sweep or suite.
    pub fn hash(&self, world_texts: &[String]) -> String {
        let json = serde_json::to_string(&self.source).expect("spec serializes");
        let mut parts: Vec<&[u8]> = vec![json.as_bytes()];
        parts.extend(world_texts.iter().map(|t| t.as_bytes()));
        format!("{:016x}", fnv1a(&parts))
    }
}

impl Family {
    /// The grid position of each grid parameter in the family's `cell` (last fastest).
    pub fn cell_position(&self, cell: u64) -> Vec<usize> {
        let mut rest = cell;
        let mut pos = vec![0; self.grid.len()];
        for (k, &i) in self.grid.iter().enumerate().rev() {
            let n = grid_len(&self.params[i]);
            pos[k] = (rest % n) as usize;
            rest /= n;
        }
        pos
    }

    /// The grid values of a grid parameter.
    pub fn grid_values(&self, param: usize) -> &[toml::Value] {
        match &self.params[param].axis {
            Axis::Grid(v) => v,
            _ => &[],
        }
    }
}

pub(super) fn grid_len(p: &Param) -> u64 {
    match &p.axis {
        Axis::Grid(v) => v.len() as u64,
        _ => 1,
    }
}

/// 64-bit FNV-1a over the parts, each followed by a zero byte.
fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in p.iter().chain(&[0u8]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}
