//! `qmep graph`: build the transition graph around a prepared (optionally trained) sample, analyse
//! it and export it as DOT or JSON with a summary.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use serde_json::json;

use super::CliError;
use super::model_args::ModelArgs;
use super::validate::{amplitude, cycles};
use crate::graph::{
    BuildOptions, Components, Explorer, Graph, GraphError, component_info, components,
    cycle_agrees, export, rpm_check, rpm_check_on, simulate_training, subloops, subloops_on,
    training_cycle, training_cycle_on,
};

/// Turning strains per side in the sub-loop RPM survey.
const SUBLOOPS: usize = 8;
use crate::model::{NoObserver, Physics, prepare};
use crate::protocol::train;

/// Output format of the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum GraphFormat {
    /// Graphviz DOT.
    Dot,
    /// JSON (layout in `graph::export`).
    #[default]
    Json,
}

/// Arguments of `qmep graph`.
#[derive(Debug, Args, Clone)]
pub struct GraphArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Landscape seed of the sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Train at this amplitude ε_T first, then read the training cycle off the graph and check it
    /// against direct simulation.
    #[arg(long, allow_negative_numbers = true)]
    pub amp: Option<f64>,
    /// Training cycles (also the budget for finding the cycle on the graph).
    #[arg(long, default_value_t = 1000)]
    pub cycles: usize,
    /// Follow only transitions triggered strictly inside (−EPS, EPS) (default 1.25 ε_T, or 0.05).
    #[arg(long, allow_negative_numbers = true)]
    pub window: Option<f64>,
    /// Stop adding nodes at this many.
    #[arg(long, default_value_t = 100_000)]
    pub max_nodes: usize,
    /// Output format.
    #[arg(long, value_enum, default_value_t = GraphFormat::Json)]
    pub format: GraphFormat,
    /// Write the graph here (atomically) and the summary to stdout; without it the graph goes to
    /// stdout and the summary to stderr.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl Default for GraphArgs {
    fn default() -> Self {
        GraphArgs {
            model: ModelArgs::default(),
            seed: 1,
            amp: None,
            cycles: 1000,
            window: None,
            max_nodes: 100_000,
            format: GraphFormat::Json,
            out: None,
        }
    }
}

fn graph_error(e: GraphError) -> CliError {
    match e {
        GraphError::Invalid { .. } | GraphError::Amplitude(_) => CliError::input(e.to_string()),
        GraphError::Model(m) => m.into(),
        _ => CliError::run(e.to_string()),
    }
}

/// Runs `qmep graph`.
pub(super) fn run(args: GraphArgs) -> Result<(), CliError> {
    let params = args.model.params()?;
    let prep = args.model.preparation()?;
    if let Some(a) = args.amp {
        amplitude("--amp", a, &params)?;
        cycles("--cycles", args.cycles as i64)?;
    }
    let window = args.window.unwrap_or(args.amp.map_or(0.05, |a| 1.25 * a));
    if !(window.is_finite() && window > 0.0) {
        return Err(CliError::input(format!(
            "--window {window}: expected a positive strain such as 0.06"
        )));
    }
    if args.max_nodes == 0 {
        return Err(CliError::input(
            "--max-nodes 0: expected at least one node (default 100000)",
        ));
    }
    // Configurations take 2 bytes per cell per node (more if branches drift far): refuse budgets
    // that could not fit in memory rather than run out of it.
    let worst = args.max_nodes as f64 * params.cells() as f64 * 2.0;
    if worst > 16e9 {
        return Err(CliError::input(format!(
            "--max-nodes {} at N={} could need {:.0} GB for configurations; lower it (at most \
             {} here)",
            args.max_nodes,
            params.size,
            worst / 1e9,
            (16e9 / (2.0 * params.cells() as f64)) as u64
        )));
    }
    let mut lines: Vec<String> = Vec::new();
    let phys = Physics::new(params)?;
    let (mut lat, _rep) = prepare(&phys, args.seed, prep)?;
    let mut training = serde_json::Value::Null;
    let mut head = format!(
        "graph of N={} seed={} prep={}",
        params.size,
        args.seed,
        args.model.prep_label()
    );
    if let Some(a) = args.amp {
        let t0 = Instant::now();
        let o = train(&mut lat, a, args.cycles, &mut NoObserver)?;
        head.push_str(&format!(
            ", trained {} cycles at ε_T={a}: {} (transient {}, period {}), {:.2}s",
            o.cycles_run,
            o.limit.class.name(),
            o.limit.transient,
            o.limit.period,
            t0.elapsed().as_secs_f64()
        ));
        training = json!({
            "amp": a, "cycles_run": o.cycles_run, "max_cycles": args.cycles,
            "class": o.limit.class.name(), "transient": o.limit.transient,
            "period": o.limit.period,
        });
    }
    lines.push(head);

    let t0 = Instant::now();
    let options = BuildOptions {
        window: Some(window),
        max_nodes: args.max_nodes,
    };
    // With an amplitude, walk the training protocol and its RPM read-outs first so the budget
    // covers them, then fill breadth first.
    let mut ex = Explorer::new(&lat, options).map_err(graph_error)?;
    if let Some(a) = args.amp
        && let Ok(Some(gc)) = training_cycle_on(&mut ex, 0, a, args.cycles)
    {
        let _ = rpm_check_on(&mut ex, &gc);
        let _ = subloops_on(&mut ex, &gc, SUBLOOPS);
    }
    let g = ex.finish().map_err(graph_error)?;
    let secs = t0.elapsed().as_secs_f64();
    let st = g.stats();
    lines.push(format!(
        "  window ±{}, budget {} nodes: {} nodes, {} edges in the graph, {} leave the \
         window, {} past the budget, {} failed",
        short(window),
        args.max_nodes,
        st.nodes,
        st.edges,
        st.outside,
        st.truncated,
        st.failed
    ));
    lines.push(format!(
        "  built in {secs:.3}s ({:.0} nodes/s, {} slips), configurations {:.1} MB",
        st.nodes as f64 / secs.max(1e-9),
        st.slips,
        st.arena_bytes as f64 / 1e6
    ));
    let t1 = Instant::now();
    let comps: Components = components(&g);
    let start = component_info(&g, &comps, comps.of[g.start() as usize]);
    lines.push(format!(
        "  components: {} ({} with more than one node, largest {}), found in {:.3}s",
        comps.count(),
        comps.nontrivial(),
        comps.largest(),
        t1.elapsed().as_secs_f64()
    ));
    lines.push(format!(
        "  start component C{}: {} nodes, strain range [{:.5}, {:.5}], {} edges leave it",
        start.id, start.size, start.eps_min, start.eps_max, start.exits
    ));
    let mut analysis = json!({});
    if let Some(a) = args.amp {
        analysis = analyse_cycle(&g, &lat, a, args.cycles, &mut lines);
    }
    let summary = json!({
        "nodes": st.nodes, "edges": st.edges, "outside": st.outside,
        "truncated": st.truncated, "failed": st.failed, "slips": st.slips,
        "build_seconds": secs, "window": window, "max_nodes": args.max_nodes,
        "components": comps.count(), "nontrivial_components": comps.nontrivial(),
        "largest_component": comps.largest(),
        "start_component": {
            "id": start.id, "size": start.size, "eps_min": start.eps_min,
            "eps_max": start.eps_max, "exits": start.exits,
        },
        "cycle": analysis,
    });
    let meta = json!({
        "size": params.size, "seed": args.seed, "prep": args.model.prep_label(),
        "params": params, "training": training,
    });
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        match args.format {
            GraphFormat::Json => export::write_json(&g, &comps, &meta, &summary, w),
            GraphFormat::Dot => export::write_dot(&g, &comps, w),
        }
    };
    let text = lines.join("\n");
    match &args.out {
        Some(path) => {
            crate::io::write_atomic_with(path, |w| write(w)).map_err(CliError::run)?;
            outln!("{text}\n  written to {}", path.display());
        }
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            write(&mut lock)
                .map_err(|e| CliError::run(format!("could not write the graph: {e}")))?;
            errln!("{text}");
        }
    }
    Ok(())
}

/// A strain with at most 6 decimals and no trailing zeros (0.0625, not 0.06250000000000001).
fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Reads the training cycle off the graph, checks it by direct simulation, and runs the RPM tests.
fn analyse_cycle(
    g: &Graph,
    lat: &crate::model::Lattice,
    amp: f64,
    max_cycles: usize,
    lines: &mut Vec<String>,
) -> serde_json::Value {
    let gc = match training_cycle(g, g.start(), amp, max_cycles) {
        Ok(Some(gc)) => gc,
        Ok(None) => {
            lines.push(format!(
                "  training cycle at ε_T={amp}: none on the graph within {max_cycles} cycles"
            ));
            return json!({"amp": amp, "found": false});
        }
        Err(e) => {
            lines.push(format!(
                "  training cycle at ε_T={amp}: cannot be read off the graph: {e}"
            ));
            return json!({"amp": amp, "found": false, "error": e.to_string()});
        }
    };
    let states = gc.limit_nodes();
    let agrees = match simulate_training(lat, amp, max_cycles) {
        Ok(Some(sim)) => Some(cycle_agrees(g, &gc, &sim)),
        _ => None,
    };
    lines.push(format!(
        "  training cycle at ε_T={amp} on the graph: transient {}, period {}, {} distinct \
         turning/zero states; direct simulation {}",
        gc.transient,
        gc.period,
        states.len(),
        match agrees {
            Some(true) => "agrees",
            Some(false) => "DISAGREES",
            None => "found no cycle",
        }
    ));
    let mut out = json!({
        "amp": amp, "found": true, "transient": gc.transient, "period": gc.period,
        "limit_nodes": states, "simulation_agrees": agrees,
    });
    match rpm_check(g, &gc) {
        Ok(r) => {
            lines.push(format!(
                "  RPM: d(X,X′) = {:.4}, d(Y,Y′) = {:.4} (X={} before T, X′={}, Y={}, Y′={})",
                r.d_xx, r.d_yy, r.x_before, r.x_prime, r.states.y, r.y_prime
            ));
            out["d_xx"] = json!(r.d_xx);
            out["d_yy"] = json!(r.d_yy);
        }
        Err(e) => lines.push(format!("  RPM check not possible on this graph: {e}")),
    }
    match subloops(g, &gc, SUBLOOPS) {
        Ok(v) => {
            let ok = v.iter().filter(|s| s.returned).count();
            let worst = v.iter().map(|s| s.distance).fold(0.0, f64::max);
            lines.push(format!(
                "  sub-loops from X and Y ({SUBLOOPS} turning strains each): {ok}/{} return to \
                 their switch-back state, largest d = {worst:.4}",
                v.len()
            ));
            out["subloops_returned"] = json!(ok);
            out["subloops"] = json!(v.len());
        }
        Err(e) => lines.push(format!("  sub-loop tests not possible on this graph: {e}")),
    }
    out
}
