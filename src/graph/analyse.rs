//! Reading protocols off a transition graph: monotone drives, the training cycle at amplitude
//! ε_T, its check against direct simulation, and return-point-memory tests (docs/model.md §8,
//! §11).
//!
//! A drive to strain t from a node follows U edges while ε⁺ < t (or D edges while ε⁻ > t),
//! exactly as [`Lattice::drive_to`] triggers an avalanche only strictly before its target.

use std::collections::HashMap;

use super::scc::Components;
use super::{Dir, Explorer, Graph, GraphError, Target};
use crate::model::{Lattice, NoObserver};
use crate::protocol::{LightTick, TrainingRun, check_amplitude};

/// Something a protocol can be walked on: a finished [`Graph`] (through [`Fixed`]) or an
/// [`Explorer`], which computes the edges it is asked for.
pub trait Walk {
    /// The graph as far as it is known.
    fn graph(&self) -> &Graph;
    /// The node the `dir` edge of `n` leads to, or why there is none.
    fn follow(&mut self, n: u32, dir: Dir) -> Result<u32, GraphError>;
}

/// A finished graph, walked as it is.
#[derive(Debug, Clone, Copy)]
pub struct Fixed<'a>(pub &'a Graph);

fn follow_in(g: &Graph, n: u32, dir: Dir) -> Result<u32, GraphError> {
    let e = g.edge(n, dir);
    match e.to {
        Target::Node(m) => Ok(m),
        _ => Err(GraphError::Unexplored {
            node: n,
            dir,
            strain: g.strain_of(e.strain),
            why: g.missing_reason(e).unwrap_or_default(),
        }),
    }
}

impl Walk for Fixed<'_> {
    fn graph(&self) -> &Graph {
        self.0
    }
    fn follow(&mut self, n: u32, dir: Dir) -> Result<u32, GraphError> {
        follow_in(self.0, n, dir)
    }
}

impl Walk for Explorer {
    fn graph(&self) -> &Graph {
        Explorer::graph(self)
    }
    fn follow(&mut self, n: u32, dir: Dir) -> Result<u32, GraphError> {
        self.expand(n)?;
        follow_in(Explorer::graph(self), n, dir)
    }
}

/// Follows the graph from `node` as the strain is driven monotonically to `target` (a strain).
pub fn drive(g: &Graph, node: u32, target: f64) -> Result<u32, GraphError> {
    drive_on(&mut Fixed(g), node, target)
}

/// [`drive`] on any [`Walk`].
pub fn drive_on<W: Walk + ?Sized>(w: &mut W, node: u32, target: f64) -> Result<u32, GraphError> {
    let t = w.graph().scale().strain_to_fixed(target);
    let mut n = node;
    // A chain longer than the graph must be going round a cycle at one strain.
    let mut steps = 0usize;
    loop {
        let nd = *w.graph().node(n);
        let dir = if nd.eps_plus < t {
            Dir::Up
        } else if nd.eps_minus > t {
            Dir::Down
        } else {
            return Ok(n);
        };
        n = w.follow(n, dir)?;
        steps += 1;
        if steps > w.graph().len() {
            return Err(GraphError::Runaway { node: n });
        }
    }
}

/// The states of one training cycle 0 → ε_T → 0 → −ε_T → 0 (the paper's Fig. 4A names).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CycleStates {
    /// At ε = 0 at the start of the cycle.
    pub t: u32,
    /// At +ε_T.
    pub y: u32,
    /// At ε = 0 on the way down.
    pub t_prime: u32,
    /// At −ε_T.
    pub x: u32,
}

/// One training cycle read off the graph, starting from `t`; returns its states and the next T.
pub fn cycle(g: &Graph, t: u32, amp: f64) -> Result<(CycleStates, u32), GraphError> {
    cycle_on(&mut Fixed(g), t, amp)
}

/// [`cycle`] on any [`Walk`]: one training cycle from `t`; returns its states and the next T.
pub fn cycle_on<W: Walk + ?Sized>(
    w: &mut W,
    t: u32,
    amp: f64,
) -> Result<(CycleStates, u32), GraphError> {
    let y = drive_on(w, t, amp)?;
    let t_prime = drive_on(w, y, 0.0)?;
    let x = drive_on(w, t_prime, -amp)?;
    let end = drive_on(w, x, 0.0)?;
    Ok((CycleStates { t, y, t_prime, x }, end))
}

/// Training at amplitude ε_T as a walk on the graph: the limit cycle of the stroboscopic map.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphCycle {
    /// ε_T.
    pub amplitude: f64,
    /// Cycles before the limit cycle is entered.
    pub transient: usize,
    /// Cycles per period of the limit cycle.
    pub period: usize,
    /// The states of every cycle walked, transient first; the last `period` form the limit cycle.
    pub cycles: Vec<CycleStates>,
}

impl GraphCycle {
    /// The cycles of the limit cycle proper.
    pub fn limit(&self) -> &[CycleStates] {
        &self.cycles[self.transient..]
    }

    /// The distinct nodes visited on the limit cycle at its turning points and zero crossings.
    pub fn limit_nodes(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self
            .limit()
            .iter()
            .flat_map(|c| [c.t, c.y, c.t_prime, c.x])
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}

/// Walks training cycles from `start` (a node at ε = 0 or whose interval holds 0) until the
/// stroboscopic state repeats, for at most `max_cycles` cycles.
pub fn training_cycle(
    g: &Graph,
    start: u32,
    amp: f64,
    max_cycles: usize,
) -> Result<Option<GraphCycle>, GraphError> {
    training_cycle_on(&mut Fixed(g), start, amp, max_cycles)
}

/// [`training_cycle`] on any [`Walk`].
pub fn training_cycle_on<W: Walk + ?Sized>(
    w: &mut W,
    start: u32,
    amp: f64,
    max_cycles: usize,
) -> Result<Option<GraphCycle>, GraphError> {
    check_graph_amplitude(w.graph(), amp)?;
    let mut seen: HashMap<u32, usize> = HashMap::new();
    let mut cycles = Vec::new();
    let mut t = drive_on(w, start, 0.0)?;
    for k in 0..=max_cycles {
        if let Some(&m) = seen.get(&t) {
            return Ok(Some(GraphCycle {
                amplitude: amp,
                transient: m,
                period: k - m,
                cycles,
            }));
        }
        if k == max_cycles {
            break;
        }
        seen.insert(t, k);
        let (states, end) = cycle_on(w, t, amp)?;
        cycles.push(states);
        t = end;
    }
    Ok(None)
}

fn check_graph_amplitude(g: &Graph, amp: f64) -> Result<(), GraphError> {
    check_amplitude("amplitude", amp, g.scale())?;
    Ok(())
}

/// The same protocol simulated directly on a replica of the lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct SimCycle {
    /// Cycles before the limit cycle.
    pub transient: usize,
    /// Period in cycles.
    pub period: usize,
    /// Configuration at the start of every cycle walked, then the repeated one.
    pub strobes: Vec<Vec<i32>>,
    /// Configurations at +ε_T, 0 (down) and −ε_T of every cycle.
    pub turning: Vec<[Vec<i32>; 3]>,
}

/// Trains a replica of `lat` (driven first to ε = 0) by direct simulation, through the one
/// training loop ([`TrainingRun`]), until the stroboscopic configuration repeats, for at most
/// `max_cycles` cycles.
pub fn simulate_training(
    lat: &Lattice,
    amp: f64,
    max_cycles: usize,
) -> Result<Option<SimCycle>, GraphError> {
    let mut l = lat.clone();
    let a = l
        .scale()
        .strain_to_fixed(check_amplitude("amplitude", amp, l.scale())?);
    let mut training = TrainingRun::new(&mut l, a, max_cycles, &mut NoObserver)?;
    let mut strobes = vec![l.configuration().to_vec()];
    let mut turning = Vec::new();
    let mut legs: Vec<Vec<i32>> = Vec::with_capacity(3);
    while let Some(s) = training.step(&mut l, &mut NoObserver)? {
        if let LightTick::LegEnd { quarter } = s {
            let c = l.configuration().to_vec();
            if quarter < 3 {
                legs.push(c);
            } else {
                let [y, tp, x]: [Vec<i32>; 3] = std::mem::take(&mut legs)
                    .try_into()
                    .expect("three legs before the cycle end");
                turning.push([y, tp, x]);
                strobes.push(c);
            }
        }
    }
    let limit = training.outcome(&l).limit;
    Ok(limit.class.is_cycle().then_some(SimCycle {
        transient: limit.transient,
        period: limit.period,
        strobes,
        turning,
    }))
}

/// Whether a cycle read off the graph is the one direct simulation follows: same transient and
/// period, and the same configuration at every turning point and zero crossing.
pub fn cycle_agrees(g: &Graph, gc: &GraphCycle, sim: &SimCycle) -> bool {
    if gc.transient != sim.transient || gc.period != sim.period {
        return false;
    }
    gc.cycles.iter().enumerate().all(|(k, c)| {
        let a = g.arena();
        a.equals(c.t as usize, &sim.strobes[k])
            && a.equals(c.y as usize, &sim.turning[k][0])
            && a.equals(c.t_prime as usize, &sim.turning[k][1])
            && a.equals(c.x as usize, &sim.turning[k][2])
    })
}

/// The paper's return-point-memory check on a limit cycle (Fig. 5D): X′ is reached from T by the
/// quarter cycle 0 → −ε_T, Y′ from T′ by 0 → +ε_T. RPM implies X₋ = X′ and Y = Y′, where X₋ is
/// the switch-back state just before T (the −ε_T state of the last cycle of the period, which
/// ends at T) and Y the one just before T′ (docs/model.md §7.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RpmCheck {
    /// The limit-cycle states used (the first cycle of the limit cycle, from T).
    pub states: CycleStates,
    /// X₋: the −ε_T state of the cycle that ends at T (the last cycle of the period; `states.x`
    /// on a period-1 cycle).
    pub x_before: u32,
    /// X′.
    pub x_prime: u32,
    /// Y′.
    pub y_prime: u32,
    /// d(X₋, X′).
    pub d_xx: f64,
    /// d(Y, Y′).
    pub d_yy: f64,
}

/// Computes [`RpmCheck`] on the first cycle of a limit cycle.
pub fn rpm_check(g: &Graph, gc: &GraphCycle) -> Result<RpmCheck, GraphError> {
    rpm_check_on(&mut Fixed(g), gc)
}

/// [`rpm_check`] on any [`Walk`].
pub fn rpm_check_on<W: Walk + ?Sized>(w: &mut W, gc: &GraphCycle) -> Result<RpmCheck, GraphError> {
    let limit = gc.limit();
    let states = limit[0];
    let x_before = limit[limit.len() - 1].x;
    let x_prime = drive_on(w, states.t, -gc.amplitude)?;
    let y_prime = drive_on(w, states.t_prime, gc.amplitude)?;
    let g = w.graph();
    Ok(RpmCheck {
        states,
        x_before,
        x_prime,
        y_prime,
        d_xx: g.distance(x_before, x_prime),
        d_yy: g.distance(states.y, y_prime),
    })
}

/// One sub-loop test: from a switch-back state S at strain `s`, drive to `r` and back to `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubLoop {
    /// Where the loop turns.
    pub turn: f64,
    /// The switch-back state reached at the turn.
    pub reached: u32,
    /// The state on coming back to the start strain.
    pub back: u32,
    /// Whether it is the starting switch-back state again (RPM).
    pub returned: bool,
    /// d(start, back).
    pub distance: f64,
}

/// Return-point memory inside a limit cycle: from the switch-back state X at −ε_T, loops up to
/// r_k = k ε_T / (K + 1) (k = 1..K) and back to −ε_T; and from Y at +ε_T, down to −r_k and back.
/// Under RPM every loop returns to its switch-back state.
pub fn subloops(g: &Graph, gc: &GraphCycle, k_max: usize) -> Result<Vec<SubLoop>, GraphError> {
    subloops_on(&mut Fixed(g), gc, k_max)
}

/// [`subloops`] on any [`Walk`].
pub fn subloops_on<W: Walk + ?Sized>(
    w: &mut W,
    gc: &GraphCycle,
    k_max: usize,
) -> Result<Vec<SubLoop>, GraphError> {
    let s = gc.limit()[0];
    let amp = gc.amplitude;
    let mut out = Vec::new();
    for k in 1..=k_max {
        let r = amp * k as f64 / (k_max + 1) as f64;
        for (from, at, turn) in [(s.x, -amp, r), (s.y, amp, -r)] {
            let reached = drive_on(w, from, turn)?;
            let back = drive_on(w, reached, at)?;
            out.push(SubLoop {
                turn,
                reached,
                back,
                returned: back == from,
                distance: w.graph().distance(from, back),
            });
        }
    }
    Ok(out)
}

/// The component holding a node: size and the strain range its states span, [min ε⁻, max ε⁺].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComponentInfo {
    /// Component number.
    pub id: u32,
    /// Nodes.
    pub size: u32,
    /// Smallest ε⁻ over its nodes.
    pub eps_min: f64,
    /// Largest ε⁺ over its nodes.
    pub eps_max: f64,
    /// Edges that leave it (to other components of the graph).
    pub exits: usize,
}

/// Describes component `c`.
pub fn component_info(g: &Graph, comps: &Components, c: u32) -> ComponentInfo {
    let mut info = ComponentInfo {
        id: c,
        size: comps.sizes[c as usize],
        eps_min: f64::INFINITY,
        eps_max: f64::NEG_INFINITY,
        exits: 0,
    };
    for n in 0..g.len() as u32 {
        if comps.of[n as usize] != c {
            continue;
        }
        let (lo, hi) = g.interval(n);
        info.eps_min = info.eps_min.min(lo);
        info.eps_max = info.eps_max.max(hi);
        for d in [Dir::Up, Dir::Down] {
            if let Some(m) = g.next(n, d)
                && comps.of[m as usize] != c
            {
                info.exits += 1;
            }
        }
    }
    info
}
