//! The explorer's training (`t`: the session's "until limit cycle") and `qmep train` are one
//! training loop: on the same sample they find the same transient, period and class, and end on
//! the same T-state.

use qmep::model::{ModelParams, Preparation};
use qmep::session::{CycleState, Protocol, Session, Setup, Step};

use crate::common::command;

fn field<'a>(v: &'a serde_json::Value, k: &str) -> &'a serde_json::Value {
    v.get(k).unwrap_or_else(|| panic!("no {k} in {v}"))
}

#[test]
fn explorer_training_equals_qmep_train() {
    let mut classes = Vec::new();
    for (size, seed, amp, cycles) in [
        (8, 3, 0.03, 500),
        (16, 1, 0.05, 1000),
        (16, 4, 0.07, 1000),
        (16, 2, 0.12, 40),
    ] {
        let out = command()
            .args(["train", "--json", "--size", &size.to_string()])
            .args(["--seed", &seed.to_string(), "--amp", &amp.to_string()])
            .args(["--cycles", &cycles.to_string()])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let mut s = Session::new(Setup {
            params: ModelParams::with_size(size),
            seed,
            // The preparation `qmep train` uses when given none: the default preset's.
            preparation: Preparation::default(),
            protocol: Protocol {
                amplitude: amp,
                max_cycles: cycles as u32,
                ..Protocol::default()
            },
        })
        .unwrap();
        s.run(Step::UntilLimitCycle).unwrap();
        let what = format!("N={size} seed={seed} ε_T={amp}");
        let (class, transient, period) = match s.cycle_state() {
            CycleState::Limit {
                transient,
                period,
                class,
            } => (class.name(), transient, period),
            CycleState::NoLimit(c) => ("none", c, 0),
            other => panic!("{what}: training did not finish: {other:?}"),
        };
        assert_eq!(field(&cli, "class"), class, "{what}");
        assert_eq!(field(&cli, "transient"), transient, "{what}");
        assert_eq!(field(&cli, "period"), period, "{what}");
        assert_eq!(field(&cli, "cycles_run"), s.cycle(), "{what}");
        assert_eq!(
            field(&cli, "hash"),
            &format!("{:016x}", s.lattice().hash()),
            "{what}"
        );
        classes.push(class);
    }
    // The samples cover a cycle with plastic activity and a run out of budget.
    assert!(
        classes.iter().any(|c| *c != "elastic" && *c != "none"),
        "{classes:?}"
    );
    assert!(classes.contains(&"none"), "{classes:?}");
}
