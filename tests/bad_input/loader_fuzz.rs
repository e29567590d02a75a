//! The loader never panics: thousands of randomly mutated paper-tank worlds (deleted and
//! duplicated lines, swapped values, random numbers including nan/inf/huge, random strings)
//! either fail (to parse or to compile) with problems that name a field and a rule, or compile
//! into models that the plant can build and step.

use flotilla::control::registry::Registry;
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::{load_str, Model};
use proptest::prelude::*;

fn base() -> Vec<String> {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/worlds/paper_tank.toml"
    ))
    .unwrap()
    .lines()
    .map(String::from)
    .collect()
}

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Number(usize, usize, f64),
    Word(usize, usize, String),
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1e300),
        Just(1e30),
        Just(0.0),
        Just(-1.0),
        -10.0..10.0f64,
        0.0..1e-3f64,
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0..80usize).prop_map(Mutation::Delete),
        (0..80usize).prop_map(Mutation::Duplicate),
        (0..80usize, 0..80usize).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (0..80usize, 0..8usize, number()).prop_map(|(l, k, x)| Mutation::Number(l, k, x)),
        (0..80usize, 0..8usize, "[a-z\"\\[\\]{}=., ]{0,8}")
            .prop_map(|(l, k, s)| Mutation::Word(l, k, s)),
    ]
}

/// Replaces the k-th number-like token of a line.
fn replace_token(line: &str, k: usize, with: &str) -> String {
    let mut out = String::new();
    let mut n = 0;
    let mut rest = line;
    while let Some(pos) = rest.find(|c: char| c.is_ascii_digit() || c == '-') {
        let end = rest[pos..]
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+'))
            .map(|e| pos + e)
            .unwrap_or(rest.len());
        out.push_str(&rest[..pos]);
        if n == k {
            out.push_str(with);
        } else {
            out.push_str(&rest[pos..end]);
        }
        n += 1;
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn apply(lines: &mut Vec<String>, m: &Mutation) {
    let n = lines.len();
    match m {
        Mutation::Delete(i) => {
            lines.remove(i % n);
        }
        Mutation::Duplicate(i) => {
            let l = lines[i % n].clone();
            lines.insert(i % n, l);
        }
        Mutation::Swap(a, b) => lines.swap(a % n, b % n),
        Mutation::Number(l, k, x) => {
            let s = if x.is_nan() {
                "nan".to_string()
            } else if x.is_infinite() {
                "inf".into()
            } else {
                format!("{x:?}")
            };
            lines[l % n] = replace_token(&lines[l % n], *k, &s);
        }
        Mutation::Word(l, k, s) => lines[l % n] = replace_token(&lines[l % n], *k, s),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]
    #[test]
    fn mutated_worlds_error_or_load(muts in prop::collection::vec(mutation(), 1..4)) {
        let mut lines = base();
        for m in &muts {
            apply(&mut lines, m);
        }
        let text = lines.join("\n");
        match load_str(&text, "fuzz.toml").and_then(|w| Model::compile(&w, &Registry::builtin())) {
            Err(e) => {
                prop_assert!(!e.problems.is_empty());
                for p in &e.problems {
                    prop_assert!(!p.rule.is_empty() && !p.field.is_empty(), "{p:?}");
                }
            }
            Ok(m) => {
                let mut p = RapierPlant::new(&m);
                let cmd = vec![flotilla::control::Wrench::default(); m.vehicle_count()];
                for _ in 0..5 {
                    if p.step(&cmd).is_err() {
                        break;
                    }
                }
            }
        }
    }
}
