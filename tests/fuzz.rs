//! Fuzzing the case files: mutated shipped cases must load to a simulation or to an
//! `InputError`, never panic, and a case that loads must run a few steps or stop with a
//! `RunError`, each case within 10 s. `SABLIER_FUZZ_CASES=N` sets the number of cases
//! (default 2000) and `SABLIER_FUZZ_SEED` the first seed, for a longer search:
//! `SABLIER_FUZZ_CASES=100000 cargo test --release --test fuzz`.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::Duration;

use sablier::framework::config::CaseSource;
use sablier::framework::rng::SplitMix64;

/// Small shipped cases, dry and with a fluid, with walls, generators and scenarios.
const CORPUS: [&str; 7] = [
    "cases/stress/stack_10.toml",
    "cases/inclined_plane.toml",
    "cases/box_pile.toml",
    "cases/rotating_drum.toml",
    "cases/settling_grain.toml",
    "cases/poiseuille.toml",
    "cases/settled_bed.toml",
];

/// Values a mutation writes: wrong types, signs, zeros, extremes and non-finite numbers.
fn replacement(rng: &mut SplitMix64) -> toml::Value {
    use toml::Value;
    let pick = (rng.next_u64() % 16) as usize;
    match pick {
        0 => Value::Integer(0),
        1 => Value::Integer(-1),
        2 => Value::Integer(i64::MAX),
        3 => Value::Float(f64::NAN),
        4 => Value::Float(f64::INFINITY),
        5 => Value::Float(-1e-300),
        6 => Value::Float(1e300),
        7 => Value::Float(0.0),
        8 => Value::String(String::new()),
        9 => Value::String("none".into()),
        10 => Value::Boolean(true),
        11 => Value::Array(Vec::new()),
        12 => Value::Array(vec![Value::Float(f64::NAN), Value::Integer(1)]),
        13 => Value::Table(toml::Table::new()),
        14 => Value::Float(1.0 + rng.uniform()),
        _ => Value::Integer(3),
    }
}

/// Every value's path in `value`, as indices into tables (by key) and arrays.
fn paths(value: &toml::Value, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    out.push(prefix.clone());
    let children: Vec<(String, &toml::Value)> = match value {
        toml::Value::Table(t) => t.iter().map(|(k, v)| (k.clone(), v)).collect(),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
        _ => Vec::new(),
    };
    for (key, child) in children {
        prefix.push(key);
        paths(child, prefix, out);
        prefix.pop();
    }
}

fn at<'v>(value: &'v mut toml::Value, path: &[String]) -> &'v mut toml::Value {
    path.iter().fold(value, |v, key| match v {
        toml::Value::Table(t) => t.get_mut(key).expect("a listed key"),
        toml::Value::Array(a) => &mut a[key.parse::<usize>().expect("an index")],
        _ => unreachable!("paths lead through tables and arrays"),
    })
}

/// One to three structural mutations: a value replaced, removed, or a key added.
fn mutate_structure(text: &str, rng: &mut SplitMix64) -> String {
    let mut root = toml::Value::Table(text.parse::<toml::Table>().expect("shipped case"));
    for _ in 0..1 + rng.next_u64() % 3 {
        let mut all = Vec::new();
        paths(&root, &mut Vec::new(), &mut all);
        let path = &all[1 + (rng.next_u64() as usize) % (all.len() - 1)];
        let (parent, last) = path.split_at(path.len() - 1);
        let action = rng.next_u64() % 4;
        match at(&mut root, parent) {
            toml::Value::Table(t) if action == 0 => {
                t.remove(&last[0]);
            }
            toml::Value::Table(t) if action == 1 => {
                t.insert("unexpected_key".into(), replacement(rng));
            }
            toml::Value::Array(a) if action == 0 => {
                a.remove(last[0].parse::<usize>().unwrap());
            }
            _ => *at(&mut root, path) = replacement(rng),
        }
    }
    // NaN and inf print as TOML's nan and inf, which the loader must refuse by name.
    toml::to_string(&root).expect("a table serialises")
}

/// A byte-level mutation: a line cut short, duplicated or deleted, or a byte replaced.
fn mutate_text(text: &str, rng: &mut SplitMix64) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let k = (rng.next_u64() as usize) % lines.len();
    match rng.next_u64() % 4 {
        0 => {
            let cut = lines[k].len() / 2;
            lines[k] = lines[k].chars().take(cut).collect();
        }
        1 => lines.insert(k, lines[k].clone()),
        2 => {
            lines.remove(k);
        }
        _ => {
            let junk = ["=", "[", "]", "\"", "{", ",", "#", "0x", "é"];
            lines[k].push_str(junk[(rng.next_u64() as usize) % junk.len()]);
        }
    }
    lines.join("\n")
}

/// Loads and, if it loads, runs a few steps of the mutated case `text`.
fn try_case(path: &Path, text: &str, out: &Path) -> &'static str {
    let Ok(source) = CaseSource::from_text(path, text, &[]) else {
        return "refused at parse";
    };
    let Ok(mut sim) = sablier::framework::build(&source, &sablier::builtin_registry()) else {
        return "refused at build";
    };
    // A mutation can make a legitimately large scene (a drum of 3 m holds 1.3e6 grains):
    // its load is under test, not its speed.
    if sim.state.grains.len() > 20_000 {
        return "loaded, too large to run";
    }
    // A few steps: the run's own checks are under test, not its length.
    let step = sim.settings.dt_max.max(sim.settings.fluid_dt).min(1e-3);
    sim.settings.end_time = sim.settings.end_time.min(3.0 * step);
    sim.settings.vtk = false;
    let _ = std::fs::remove_dir_all(out);
    match sablier::framework::run::run(&mut sim, out, path, &mut |_| {}) {
        Ok(_) => "ran",
        Err(_) => "stopped",
    }
}

/// Runs [`try_case`] on a thread of its own: a case that hangs is reported by its seed
/// rather than stalling the test (its thread ends with the process).
fn within_ten_seconds(path: PathBuf, text: String, out: PathBuf) -> Result<&'static str, String> {
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let outcome = catch_unwind(AssertUnwindSafe(|| try_case(&path, &text, &out)));
        let _ = send.send(outcome);
    });
    match receive.recv_timeout(Duration::from_secs(10)) {
        Ok(Ok(outcome)) => Ok(outcome),
        Ok(Err(_)) => Err("panicked".into()),
        Err(_) => Err("took more than 10 s".into()),
    }
}

#[test]
fn mutated_cases_never_panic_and_finish_within_ten_seconds() {
    let cases: u64 = std::env::var("SABLIER_FUZZ_CASES").map_or(2000, |v| v.parse().unwrap());
    let first: u64 = std::env::var("SABLIER_FUZZ_SEED").map_or(1, |v| v.parse().unwrap());
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let texts: Vec<(PathBuf, String)> = CORPUS
        .iter()
        .map(|c| (root.join(c), std::fs::read_to_string(root.join(c)).unwrap()))
        .collect();
    let out = common::scratch("fuzz");
    let mut outcomes = std::collections::BTreeMap::new();
    for seed in first..first + cases {
        let mut rng = SplitMix64::new(seed);
        let (path, original) = &texts[(rng.next_u64() as usize) % texts.len()];
        let text = match rng.next_u64() % 4 {
            0 => mutate_text(original, &mut rng),
            _ => mutate_structure(original, &mut rng),
        };
        let outcome = within_ten_seconds(path.clone(), text.clone(), out.clone())
            .unwrap_or_else(|e| panic!("seed {seed} {e} on {}:\n{text}", path.display()));
        *outcomes.entry(outcome).or_insert(0u64) += 1;
    }
    println!("{cases} cases: {outcomes:?}");
    // A fuzzer whose every case fails to parse tests nothing past the parser.
    assert!(
        outcomes.get("ran").copied().unwrap_or(0) > cases / 20,
        "{outcomes:?}"
    );
    assert!(
        outcomes.get("refused at build").copied().unwrap_or(0) > cases / 10,
        "{outcomes:?}"
    );
}
