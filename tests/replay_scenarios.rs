//! Golden replays of every shipped scenario: each must replay with all checkpoint hashes equal,
//! tell the story it claims (checked on the final state), and match its snapshot summary.

use std::path::Path;

use qmep::scenario::{CycleState, Scenario, Session, replay};

#[test]
fn every_shipped_scenario_replays_exactly() {
    insta::glob!("../scenarios", "*.ron", |path| {
        let sc = Scenario::load(path).unwrap();
        assert!(
            !sc.captions.is_empty(),
            "{}: teaching scenarios are narrated",
            path.display()
        );
        assert_eq!(
            sc.checkpoints.len(),
            sc.actions.len() + 1,
            "{}: the prepared glass and every step",
            path.display()
        );
        assert_eq!(sc.checkpoints[0].after, 0, "{}", path.display());
        let rep = replay(&sc).unwrap();
        assert_eq!(rep.divergence, None, "{}", path.display());
        assert_eq!(rep.initial, qmep::scenario::replay::Initial::Matched);
        assert_eq!(rep.matched, sc.checkpoints.len());
        let summary = format!(
            "steps: {}\ncycles: {}\nstate: {}\nhash: {}\nnotes:\n{}",
            rep.steps,
            rep.cycles,
            rep.cycle_state,
            rep.final_hash,
            rep.notes.join("\n")
        );
        insta::assert_snapshot!(summary);
    });
}

fn run(name: &str) -> Session {
    let sc = Scenario::load(&Path::new("scenarios").join(name)).unwrap();
    let mut s = Session::new(sc.setup()).unwrap();
    for d in &sc.actions {
        s.apply(*d).unwrap();
    }
    s
}

#[test]
fn the_stories_show_what_their_captions_say() {
    use qmep::protocol::CycleClass;
    let first = run("01-first-plastic-event.ron");
    assert!(first.avalanches().len() >= 4);
    assert_eq!(first.quarter(), 1, "ends at +ε_T");

    let el = run("02-elastic-limit-cycle.ron");
    assert!(matches!(
        el.cycle_state(),
        CycleState::Limit {
            period: 1,
            class: CycleClass::Elastic,
            ..
        }
    ));

    let rp = run("03-reversible-plasticity.ron");
    assert!(matches!(
        rp.cycle_state(),
        CycleState::Limit {
            period: 1,
            class: CycleClass::Plastic1,
            ..
        }
    ));
    // Back at T after the four quarters: Δℓ = 0 against the pinned T.
    assert_eq!(rp.reference(), rp.lattice().configuration());

    let mp = run("04-multiperiodic-cycle.ron");
    assert!(matches!(
        mp.cycle_state(),
        CycleState::Limit { period: 2, .. }
    ));
    assert_eq!(mp.reference(), mp.lattice().configuration());

    let irr = run("05-irreversibility.ron");
    assert!(matches!(irr.cycle_state(), CycleState::NoLimit(40)));

    // Amplitude memory: the read-out returns exactly to T at ε_R = ε_T, not just above it.
    let am = run("06-amplitude-memory.ron");
    let pts = &am.readouts()[0].points;
    let at = |e: f64| pts.iter().find(|p| (p.0 - e).abs() < 1e-9).unwrap().1;
    assert_eq!(at(0.04), 0.0);
    assert!(at(0.045) > 0.0 && at(0.06) > at(0.045));

    // Directional memory: in phase from T dips at ε_T, in phase from T′ does not, out of
    // phase from T′ does.
    let dm = run("07-directional-memory.ron");
    let r = dm.readouts();
    assert_eq!(r.len(), 3);
    assert!(!r[0].antipode && r[1].antipode && r[2].antipode);
    let d_at = |k: usize, e: f64| {
        r[k].points
            .iter()
            .find(|p| (p.0 - e).abs() < 1e-9)
            .unwrap()
            .1
    };
    assert_eq!(d_at(0, 0.04), 0.0);
    assert!(d_at(1, 0.04) > 0.0);
    assert_eq!(d_at(2, 0.04), 0.0);
}
