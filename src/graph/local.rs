//! The graph around one state, as the explorer's graph panel shows it: the stability interval,
//! the U and D transitions, the limit cycle training at ε_T would follow from here, and the
//! strongly connected component, computed on a small budget-limited graph.

use super::analyse::{component_info, rpm_check_on, training_cycle_on};
use super::scc::components;
use super::{BuildOptions, Dir, Explorer, GraphError, Target};
use crate::model::Lattice;

/// One transition out of the current state.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// Trigger strain.
    pub strain: f64,
    /// The cell that becomes unstable first.
    pub trigger: u32,
    /// Slips in the avalanche.
    pub slips: u64,
    /// Distinct cells that slip, ascending.
    pub cells: Vec<u32>,
    /// Stability interval of the state it leads to.
    pub next_interval: (f64, f64),
    /// Whether the opposite transition of that state leads straight back here.
    pub reversible: bool,
}

/// The limit cycle training at ε_T reaches from the current state (after driving it to ε = 0).
#[derive(Debug, Clone, PartialEq)]
pub struct LocalCycle {
    /// ε_T.
    pub amplitude: f64,
    /// Cycles before the limit cycle.
    pub transient: usize,
    /// Period in cycles.
    pub period: usize,
    /// Distinct states at its turning points and zero crossings.
    pub states: usize,
    /// Whether the current state is one of them.
    pub here_on_cycle: bool,
    /// d(X, X′) and d(Y, Y′) when they could be read.
    pub rpm: Option<(f64, f64)>,
}

/// Why the neighbourhood has no training cycle.
#[derive(Debug, Clone, PartialEq)]
pub enum NoCycle {
    /// None within this many cycles.
    NotWithin(u32),
    /// The walk could not go on (an edge outside the states explored, an engine error).
    Failed(GraphError),
}

/// Cycles the walk of the training cycle may take.
pub const CYCLE_WALK: u32 = 1000;

/// What the panel shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Neighbourhood {
    /// [ε⁻, ε⁺] of the current state.
    pub interval: (f64, f64),
    /// The U transition (None when outside the window or not settled).
    pub up: Option<Transition>,
    /// The D transition.
    pub down: Option<Transition>,
    /// The training cycle at the amplitude asked for, if it fits in the budget.
    pub cycle: Option<LocalCycle>,
    /// Why the cycle is missing, if it is.
    pub no_cycle: Option<NoCycle>,
    /// Size of the current state's component and its strain range (within the local graph, so a
    /// lower bound on the full component).
    pub component: (u32, f64, f64),
    /// Nodes in the local graph.
    pub nodes: usize,
    /// Whether the budget was reached (components may then be cut short).
    pub truncated: bool,
}

/// Explores the states around the stable state `lat`: with `amp`, the training cycle at that
/// amplitude and its RPM read-outs are walked first (at most `walk_nodes` states), then the graph
/// is filled breadth first up to `max_nodes` states (or stops there if the walk took more). The
/// window is 1.25 × max(ε_T, |ε|), at least 0.01.
pub fn neighbourhood(
    lat: &Lattice,
    amp: Option<f64>,
    max_nodes: usize,
    walk_nodes: usize,
) -> Result<Neighbourhood, GraphError> {
    let reach = amp.unwrap_or(0.0).max(lat.strain().abs());
    let options = BuildOptions {
        window: Some((1.25 * reach).max(0.01)),
        max_nodes: walk_nodes.max(max_nodes),
    };
    let mut ex = Explorer::new(lat, options)?;
    let mut cycle = None;
    let mut no_cycle = None;
    if let Some(a) = amp {
        match training_cycle_on(&mut ex, 0, a, CYCLE_WALK as usize) {
            Ok(Some(gc)) => {
                let rpm = rpm_check_on(&mut ex, &gc).ok().map(|r| (r.d_xx, r.d_yy));
                let nodes = gc.limit_nodes();
                cycle = Some(LocalCycle {
                    amplitude: a,
                    transient: gc.transient,
                    period: gc.period,
                    states: nodes.len(),
                    here_on_cycle: nodes.contains(&0),
                    rpm,
                });
            }
            Ok(None) => no_cycle = Some(NoCycle::NotWithin(CYCLE_WALK)),
            Err(e) => no_cycle = Some(NoCycle::Failed(e)),
        }
    }
    let g = ex.finish_within(max_nodes)?;
    let step = |dir: Dir| -> Option<Transition> {
        let e = g.edge(0, dir);
        let Target::Node(t) = e.to else { return None };
        let back = match dir {
            Dir::Up => Dir::Down,
            Dir::Down => Dir::Up,
        };
        Some(Transition {
            strain: g.strain_of(e.strain),
            trigger: e.trigger,
            slips: e.slips,
            cells: g.edge_cells(e).to_vec(),
            next_interval: g.interval(t),
            reversible: g.next(t, back) == Some(0),
        })
    };
    let comps = components(&g);
    let info = component_info(&g, &comps, comps.of[0]);
    let st = g.stats();
    Ok(Neighbourhood {
        interval: g.interval(0),
        up: step(Dir::Up),
        down: step(Dir::Down),
        cycle,
        no_cycle,
        component: (info.size, info.eps_min, info.eps_max),
        nodes: g.len(),
        truncated: st.truncated > 0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{What, preview};
    use crate::model::{ModelParams, NoObserver, Preparation, build};
    use crate::protocol::train;

    #[test]
    fn neighbourhood_agrees_with_previews_and_training() {
        let (mut lat, _) = build(ModelParams::with_size(8), 2, Preparation::POORLY_AGED).unwrap();
        let o = train(&mut lat, 0.04, 500, &mut NoObserver).unwrap();
        assert!(o.limit.class.is_cycle());
        let nb = neighbourhood(&lat, Some(0.04), 500, 5000).unwrap();
        assert_eq!(nb.interval, lat.stability_interval());
        let c = nb.cycle.as_ref().unwrap();
        assert_eq!((c.transient, c.period), (0, o.limit.period));
        assert!(c.here_on_cycle);
        let up = nb.up.as_ref().unwrap();
        let p = preview(&lat, What::Next(Dir::Up)).unwrap();
        let mut cells: Vec<u32> = p.cells.iter().map(|&c| c as u32).collect();
        cells.sort_unstable();
        assert_eq!(up.cells, cells);
        assert_eq!(up.slips as usize, p.slips.len());
        assert!(nb.component.0 >= 1 && nb.nodes <= 5000);
        // The same with a walk budget too small for the cycle: reported, not wrong.
        let small = neighbourhood(&lat, Some(0.04), 3, 3).unwrap();
        assert!(small.nodes <= 3);
        if small.cycle.is_none() {
            assert!(
                matches!(small.no_cycle, Some(NoCycle::Failed(ref e)) if e.to_string().contains("budget"))
            );
        } else {
            assert_eq!(small.cycle, nb.cycle);
        }
    }
}
