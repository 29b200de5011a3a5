//! docs/state-format.md stays current: every field name and every named value that real state
//! files hold (both preparations, both bulk moduli, every strength and rule, every field of the preparation) is named on it.

use std::collections::BTreeSet;

use serde_json::Value;

use crate::common::command;

/// Object keys, and string values that are names (enum variants such as `cont`), of `v`.
fn names(v: &Value, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                out.insert(k.clone());
                names(x, out);
            }
        }
        Value::Array(a) => a.iter().for_each(|x| names(x, out)),
        Value::String(s) if s.chars().all(|c| c.is_ascii_lowercase() || c == '-') => {
            out.insert(s.clone());
        }
        _ => {}
    }
}

fn state(args: &[&str]) -> Value {
    let out = command()
        .args(["state", "--size", "4", "--seed", "3"])
        .args(args)
        .output()
        .expect("qmep runs");
    assert!(
        out.status.success(),
        "qmep state {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("qmep state prints JSON")
}

#[test]
fn the_state_format_page_names_every_field_of_a_state_file() {
    let doc = std::fs::read_to_string("docs/state-format.md").expect("docs/state-format.md");
    let mut found = BTreeSet::new();
    for args in [
        &["--amp", "0.05", "--cycles", "2"][..],
        &["--prep", "fresh", "--bulk", "3", "--strength", "physical"],
        &["--strength", "full-release", "--rule", "synchronous"],
        &["--discretization", "sin", "--strength", "0.5"],
        &["--prep", "thermal:0.1:law:1.1:1.5:0.5", "--rule", "hybrid"],
    ] {
        names(&state(args), &mut found);
    }
    // No flag sets the cutoff (scenario files and `qmep bench accuracy` do); its field is
    // written as null, so its name is among those above.
    for name in ["cutoff", "relax", "law", "thermal", "ratio", "hybrid"] {
        assert!(found.contains(name), "no state file above holds {name}");
    }
    let missing: Vec<&String> = found
        .iter()
        .filter(|k| !doc.contains(&format!("`{k}`")) && !doc.contains(&format!("\"{k}\"")))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/state-format.md does not name {missing:?}"
    );
}
