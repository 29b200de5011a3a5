//! The transition graph of a tiny lattice against brute-force enumeration by direct simulation.
//!
//! Brute force: from every state found, drive the strain to +w and to −w with the engine's own
//! `avalanche` loop on a replica, recording every configuration the drive settles in. Every state
//! reachable by some strain history inside (−w, w) shows up this way. The graph, built by a
//! different route (one working lattice moved between stored configurations, edges computed at
//! the interval bounds), must hold exactly these states, and its U/D edges must be the first
//! avalanche of each drive.

use std::collections::{BTreeMap, VecDeque};

use qmep::graph::{BuildOptions, Dir, Graph, Target, components};
use qmep::model::{Lattice, ModelParams, NoObserver, Preparation, build};

/// First avalanche up and down from each state (None when the drive reaches ±w first).
type Succ = (Option<Vec<i32>>, Option<Vec<i32>>);

fn brute_force(start: &Lattice, w: f64) -> BTreeMap<Vec<i32>, Succ> {
    let mut seen: BTreeMap<Vec<i32>, Succ> = BTreeMap::new();
    let mut queue = VecDeque::new();
    seen.insert(start.configuration().to_vec(), (None, None));
    queue.push_back(start.clone());
    while let Some(lat) = queue.pop_front() {
        let key = lat.configuration().to_vec();
        let mut succ: Succ = (None, None);
        for (k, eps) in [w, -w].into_iter().enumerate() {
            let target = lat.strain_target(eps).unwrap();
            let mut l = lat.clone();
            let mut first = true;
            while l.avalanche(target, &mut NoObserver).unwrap().is_some() {
                let c = l.configuration().to_vec();
                if first {
                    if k == 0 {
                        succ.0 = Some(c.clone());
                    } else {
                        succ.1 = Some(c.clone());
                    }
                    first = false;
                }
                if let std::collections::btree_map::Entry::Vacant(v) = seen.entry(c) {
                    v.insert((None, None));
                    queue.push_back(l.clone());
                }
            }
        }
        seen.insert(key, succ);
    }
    seen
}

fn check(seed: u64, prep: Preparation, w: f64) -> usize {
    let (mut lat, _) = build(ModelParams::with_size(4), seed, prep).unwrap();
    lat.drive_to(0.0, &mut NoObserver).unwrap();
    let brute = brute_force(&lat, w);
    let g = Graph::build(
        &lat,
        BuildOptions {
            window: Some(w),
            max_nodes: 1_000_000,
        },
    )
    .unwrap();
    let st = g.stats();
    assert_eq!(st.truncated, 0);
    assert_eq!(st.failed, 0);
    assert_eq!(g.len(), brute.len(), "seed {seed}: node count");
    for (config, (up, down)) in &brute {
        let id = g
            .find(config)
            .unwrap_or_else(|| panic!("seed {seed}: state {config:?} missing from the graph"));
        for (dir, want) in [(Dir::Up, up), (Dir::Down, down)] {
            let e = g.edge(id, dir);
            match (e.to, want) {
                (Target::Node(t), Some(c)) => {
                    assert_eq!(&g.configuration(t), c, "seed {seed}: {dir:?} edge of {id}")
                }
                (Target::Outside, None) => {}
                (t, c) => panic!("seed {seed}: {dir:?} edge of {id} is {t:?}, brute force {c:?}"),
            }
        }
    }
    // Each node's stability interval is the engine's for that configuration.
    let mut probe = lat.clone();
    for id in 0..g.len() as u32 {
        probe.set_configuration(&g.configuration(id)).unwrap();
        let ((em, cm), (ep, cp)) = probe.stability_interval_fixed();
        let n = g.node(id);
        assert_eq!(
            (n.eps_minus, n.cell_minus, n.eps_plus, n.cell_plus, n.hash),
            (em, cm as u32, ep, cp as u32, probe.hash())
        );
        assert!(em <= ep, "a node must be stable somewhere");
    }
    // Every edge's trigger is inside the window, every missing one outside.
    let wf = lat.scale().strain_to_fixed(w);
    for id in 0..g.len() as u32 {
        let up = g.edge(id, Dir::Up);
        assert_eq!(matches!(up.to, Target::Node(_)), up.strain < wf);
        let down = g.edge(id, Dir::Down);
        assert_eq!(matches!(down.to, Target::Node(_)), down.strain > -wf);
    }
    let comps = components(&g);
    assert_eq!(comps.of.len(), g.len());
    g.len()
}

#[test]
fn tiny_lattice_graph_equals_brute_force() {
    let mut total = 0;
    for (seed, prep, w) in [
        (1, Preparation::POORLY_AGED, 0.04),
        (2, Preparation::POORLY_AGED, 0.035),
        (3, Preparation::Fresh, 0.04),
    ] {
        let n = check(seed, prep, w);
        assert!(
            n > 5,
            "seed {seed}: only {n} states, the test would be too weak"
        );
        total += n;
    }
    eprintln!("{total} states checked");
}
