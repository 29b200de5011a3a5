//! Writing a transition graph as Graphviz DOT or as JSON.
//!
//! JSON layout (`"format": "qmep-graph/1"`): `meta` (whatever the caller describes the run with),
//! `base` (the start configuration), `nodes` (id, stability interval as strains, the cells that
//! bound it, component, hash as 16 hex digits, and `delta`: the [cell, ℓ − ℓ_base] pairs where
//! the node differs from the base), `edges` (from, dir "U"/"D", to or null, kind
//! "node"/"outside"/"truncated"/"failed", trigger strain and cell, slips, distinct cells that
//! slipped, error text for a failed one), `components` (id, size, strain range, exits) and
//! `summary` (whatever the caller computed). Nodes and edges are streamed, not built in memory.

use std::io::{self, Write};

use serde::Serialize;
use serde::ser::Serializer;

use super::analyse::component_info;
use super::scc::Components;
use super::{Dir, Graph, Target};

#[derive(Serialize)]
struct NodeOut {
    id: u32,
    eps_minus: f64,
    eps_plus: f64,
    cell_minus: u32,
    cell_plus: u32,
    component: u32,
    hash: String,
    delta: Vec<(usize, i32)>,
}

#[derive(Serialize)]
struct EdgeOut<'a> {
    from: u32,
    dir: &'static str,
    to: Option<u32>,
    kind: &'static str,
    strain: f64,
    trigger: u32,
    slips: u64,
    cells: &'a [u32],
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

#[derive(Serialize)]
struct ComponentOut {
    id: u32,
    size: u32,
    eps_min: f64,
    eps_max: f64,
    exits: usize,
}

/// Streams an iterator as a JSON array.
struct Seq<F>(F);

impl<I, T, F> Serialize for Seq<F>
where
    F: Fn() -> I,
    I: Iterator<Item = T>,
    T: Serialize,
{
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq((self.0)())
    }
}

#[derive(Serialize)]
struct GraphOut<'a, N, E, C> {
    format: &'static str,
    meta: &'a serde_json::Value,
    size: usize,
    start: u32,
    base: &'a [i32],
    nodes: N,
    edges: E,
    components: C,
    summary: &'a serde_json::Value,
}

fn kind(t: Target) -> &'static str {
    match t {
        Target::Node(_) => "node",
        Target::Outside => "outside",
        Target::Truncated => "truncated",
        Target::Failed(_) => "failed",
    }
}

/// Writes the graph as JSON.
pub fn write_json<W: Write>(
    g: &Graph,
    comps: &Components,
    meta: &serde_json::Value,
    summary: &serde_json::Value,
    w: W,
) -> io::Result<()> {
    let nodes = Seq(|| {
        (0..g.len() as u32).map(|id| {
            let n = g.node(id);
            let (lo, hi) = g.interval(id);
            NodeOut {
                id,
                eps_minus: lo,
                eps_plus: hi,
                cell_minus: n.cell_minus,
                cell_plus: n.cell_plus,
                component: comps.of[id as usize],
                hash: format!("{:016x}", n.hash),
                delta: g.arena().delta_from_base(id as usize),
            }
        })
    });
    let edges = Seq(|| {
        (0..g.len() as u32).flat_map(move |id| {
            [Dir::Up, Dir::Down].into_iter().map(move |d| {
                let e = g.edge(id, d);
                EdgeOut {
                    from: id,
                    dir: d.letter(),
                    to: g.next(id, d),
                    kind: kind(e.to),
                    strain: g.strain_of(e.strain),
                    trigger: e.trigger,
                    slips: e.slips,
                    cells: g.edge_cells(e),
                    error: match e.to {
                        Target::Failed(k) => Some(g.failure(k).to_string()),
                        _ => None,
                    },
                }
            })
        })
    });
    let components = Seq(|| {
        (0..comps.count() as u32).map(|c| {
            let i = component_info(g, comps, c);
            ComponentOut {
                id: c,
                size: i.size,
                eps_min: i.eps_min,
                eps_max: i.eps_max,
                exits: i.exits,
            }
        })
    });
    let out = GraphOut {
        format: "qmep-graph/1",
        meta,
        size: g.size(),
        start: g.start(),
        base: g.arena().base(),
        nodes,
        edges,
        components,
        summary,
    };
    let mut w = io::BufWriter::new(w);
    serde_json::to_writer(&mut w, &out).map_err(io::Error::other)?;
    w.write_all(b"\n")?;
    w.flush()
}

/// Writes the graph as Graphviz DOT: U edges black, D edges red, each labelled with its trigger
/// strain and avalanche size; nodes labelled with their number and stability interval, the start
/// node doubled, nodes of non-trivial components filled. Edges that were not followed are listed
/// as comments.
pub fn write_dot<W: Write>(g: &Graph, comps: &Components, w: W) -> io::Result<()> {
    let mut w = io::BufWriter::new(w);
    writeln!(w, "digraph qmep {{")?;
    writeln!(
        w,
        "  // {} nodes; U edges black, D edges red; label: trigger strain (slips)",
        g.len()
    )?;
    writeln!(w, "  node [shape=box, fontsize=10];")?;
    for id in 0..g.len() as u32 {
        let (lo, hi) = g.interval(id);
        let c = comps.of[id as usize];
        let mut attrs = format!("label=\"{id}\\n[{lo:.5}, {hi:.5}]\\nC{c}\"");
        if comps.sizes[c as usize] > 1 {
            // A pastel colour per component, stable across runs.
            let hue = (c as f64 * 0.618_033_988_749_895).fract();
            attrs.push_str(&format!(", style=filled, fillcolor=\"{hue:.3} 0.25 1.0\""));
        }
        if id == g.start() {
            attrs.push_str(", peripheries=2");
        }
        writeln!(w, "  n{id} [{attrs}];")?;
    }
    for id in 0..g.len() as u32 {
        for d in [Dir::Up, Dir::Down] {
            let e = g.edge(id, d);
            let colour = if d == Dir::Up { "black" } else { "red" };
            let label = format!("{} {:.5} ({})", d.letter(), g.strain_of(e.strain), e.slips);
            match e.to {
                Target::Node(t) => {
                    writeln!(w, "  n{id} -> n{t} [color={colour}, label=\"{label}\"];")?
                }
                other => writeln!(w, "  // n{id} {label}: {}", kind(other))?,
            }
        }
    }
    writeln!(w, "}}")?;
    w.flush()
}
