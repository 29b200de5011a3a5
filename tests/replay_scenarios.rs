//! Golden replays of every shipped scenario: each must replay with all checkpoint hashes equal,
//! tell the story it claims (checked on the final state), and match its snapshot summary.

use std::path::Path;

use qmep::model::{NoObserver, Preset, build};
use qmep::protocol::{CycleClass, train};
use qmep::scenario::{Scenario, replay};
use qmep::session::{CycleState, Session};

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
    let first = run("01-first-plastic-event.ron");
    assert!(first.avalanches().len() >= 4);
    assert_eq!(first.quarter(), 1, "ends at +ε_T");

    let el = run("02-elastic-limit-cycle.ron");
    assert!(matches!(
        el.cycle_state(),
        CycleState::Limit {
            period: 1,
            class: CycleClass::Elastic,
            transient: 1..,
        }
    ));
    // It slips a few times, then settles: every slip is in the first cycle, none after (the
    // session's hashes after each step: the first cycle changes the state, the last two not).
    let sc = Scenario::load(Path::new("scenarios/02-elastic-limit-cycle.ron")).unwrap();
    let slips: Vec<u64> = sc.checkpoints.iter().map(|c| c.slips.unwrap()).collect();
    assert_eq!(slips[0], 0);
    assert!(
        (3..=20).contains(&slips[1]),
        "a few slips in cycle 1: {slips:?}"
    );
    assert!(slips.iter().all(|&s| s == slips[1] || s == 0), "{slips:?}");
    assert_eq!(el.lattice().slips(), slips[1]);
    // Every caption of it names what to watch.
    assert!(sc.captions.iter().all(|c| !c.watch.is_empty()));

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
    assert_eq!(at(0.03), 0.0);
    assert!(at(0.035) > 0.0 && at(0.05) > at(0.035));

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
    assert_eq!(d_at(0, 0.03), 0.0);
    assert!(d_at(1, 0.03) > 0.0);
    assert_eq!(d_at(2, 0.03), 0.0);
}

#[test]
fn the_scenarios_run_the_default_model() {
    // What the captions say about the physics (ε_hys, ε_irr, which regime an amplitude is in)
    // is a statement about the default preset, so every shipped scenario must use it.
    for entry in std::fs::read_dir("scenarios").unwrap() {
        let path = entry.unwrap().path();
        let sc = Scenario::load(&path).unwrap();
        assert_eq!(
            Preset::matching(&sc.params, &sc.preparation),
            Some(Preset::default()),
            "{}",
            path.display()
        );
    }
}

#[test]
fn the_irreversible_tour_finds_no_cycle_within_the_papers_budget() {
    // Tour 05 says "beyond ε_irr": its glass must not reach a limit cycle within 𝒩_T = 10⁴
    // cycles either, not only within the tour's 40 (the paper's definition of irreversible).
    let sc = Scenario::load(Path::new("scenarios/05-irreversibility.ron")).unwrap();
    let (mut lat, _) = build(sc.params, sc.seed, sc.preparation).unwrap();
    let out = train(&mut lat, sc.protocol.amplitude, 10_000, &mut NoObserver).unwrap();
    assert_eq!(out.limit.class, CycleClass::None, "{:?}", out.limit);
    assert_eq!(out.cycles_run, 10_000);
}

#[test]
fn a_caption_that_asks_for_n_is_followed_by_one_of_its_own() {
    // `n` runs one tour step. A caption that asks for it ("Press n to pin this state") must not
    // stay on screen once that step ran, saying what was just done: the next position has a
    // caption of its own (the walk of issue 24 found five stale ones, in tours 02, 05, 07, 08).
    for entry in std::fs::read_dir("scenarios").unwrap() {
        let path = entry.unwrap().path();
        let sc = Scenario::load(&path).unwrap();
        for c in &sc.captions {
            let asks = c.text.contains("Press n") || c.text.contains("press n");
            if asks && c.at < sc.actions.len() {
                assert!(
                    sc.captions.iter().any(|d| d.at == c.at + 1),
                    "{}: the caption at {} asks for n, and step {} has none of its own",
                    path.display(),
                    c.at,
                    c.at + 1
                );
            }
        }
    }
}
