//! Breadth-first construction of the transition graph of stable configurations
//! (docs/model.md §11).
//!
//! A node is a stable configuration ℓ with its stability interval [ε⁻(ℓ), ε⁺(ℓ)]. Its U edge is
//! what the engine does when the strain reaches ε⁺: the cell bounding the interval slips forward
//! and the avalanche relaxes at fixed strain. Its D edge is the same at ε⁻. Exploration starts from
//! a given stable state and visits nodes in discovery order, within a strain window (an edge is
//! followed only if its trigger strain lies strictly inside (−w, w), as a drive to ±w would take
//! it) and a node budget. The landscape is keyed by (cell, ℓ), so every path sees the same
//! disorder; one working lattice walks between nodes by slipping the cells that differ
//! (see `cursor`).

use super::cursor::move_to;
use super::store::{ConfigArena, HashIndex};
use super::{Dir, Edge, Graph, GraphError, Node, Target};
use crate::model::{Advance, Lattice, ModelError, Observer, SlipEvent};

/// How far to explore.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildOptions {
    /// Follow only transitions triggered strictly inside (−w, w); None: any representable strain.
    pub window: Option<f64>,
    /// Stop adding nodes at this many.
    pub max_nodes: usize,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            window: Some(0.05),
            max_nodes: 100_000,
        }
    }
}

/// Collects the cells that slip.
#[derive(Debug, Clone)]
struct CellLog(Vec<u32>);

impl Observer for CellLog {
    fn slip(&mut self, e: &SlipEvent) {
        self.0.push(e.cell as u32);
    }
}

/// A graph under construction: it owns the working lattice and computes the edges of a node
/// when first asked ([`Explorer::expand`]), so a walk (a training protocol, a read-out) can be
/// followed first and the rest filled in breadth first up to the budget.
#[derive(Debug, Clone)]
pub struct Explorer {
    g: Graph,
    lat: Lattice,
    w_fixed: Option<i64>,
    done: Vec<bool>,
    next_fill: usize,
    slips0: u64,
    here: Vec<i32>,
    diff: Vec<(usize, i32)>,
    log: CellLog,
}

impl Explorer {
    /// Starts a graph at the stable state `start` (which is not modified): one node, no edges.
    pub fn new(start: &Lattice, options: BuildOptions) -> Result<Explorer, GraphError> {
        if !start.is_stable() {
            return Err(GraphError::StartUnstable);
        }
        if options.max_nodes == 0 || options.max_nodes > u32::MAX as usize / 2 {
            return Err(GraphError::Invalid {
                what: "max-nodes",
                value: options.max_nodes.to_string(),
                expected: "a node count from 1 to 2³⁰",
            });
        }
        let scale = start.scale();
        let w_fixed = match options.window {
            None => None,
            Some(w) => {
                if !(w.is_finite() && w > 0.0) {
                    return Err(GraphError::Invalid {
                        what: "window",
                        value: w.to_string(),
                        expected: "a positive strain",
                    });
                }
                start.params().check_strain("window", w)?;
                Some(scale.strain_to_fixed(w))
            }
        };
        let lat = start.clone();
        let g = Graph {
            scale,
            size: start.size(),
            options,
            arena: ConfigArena::new(start.configuration()),
            index: HashIndex::new(),
            nodes: Vec::new(),
            up: Vec::new(),
            down: Vec::new(),
            cells: Vec::new(),
            failures: Vec::new(),
            slips: 0,
        };
        let mut ex = Explorer {
            g,
            slips0: lat.slips(),
            here: lat.configuration().to_vec(),
            lat,
            w_fixed,
            done: Vec::new(),
            next_fill: 0,
            diff: Vec::new(),
            log: CellLog(Vec::new()),
        };
        add_to(&mut ex.g, &mut ex.done, &ex.lat);
        Ok(ex)
    }

    /// The graph so far (edges of unexpanded nodes are placeholders: check [`Explorer::is_expanded`]).
    pub fn graph(&self) -> &Graph {
        &self.g
    }

    /// Whether the edges of node `id` have been computed.
    pub fn is_expanded(&self, id: u32) -> bool {
        self.done[id as usize]
    }

    /// Computes both edges of node `id` (nothing if already done). New nodes are added while the
    /// budget lasts.
    pub fn expand(&mut self, id: u32) -> Result<(), GraphError> {
        let k = id as usize;
        if self.done[k] {
            return Ok(());
        }
        self.g.arena.load(k, &mut self.here);
        let node = self.g.nodes[k];
        for dir in [Dir::Up, Dir::Down] {
            move_to(&mut self.lat, &self.here, &mut self.diff)?;
            let edge = self.explore(&node, dir)?;
            match dir {
                Dir::Up => self.g.up[k] = edge,
                Dir::Down => self.g.down[k] = edge,
            }
        }
        self.done[k] = true;
        Ok(())
    }

    /// The edge of node `id` in direction `dir`, computing it first if needed.
    pub fn edge(&mut self, id: u32, dir: Dir) -> Result<Edge, GraphError> {
        self.expand(id)?;
        Ok(*self.g.edge(id, dir))
    }

    /// Expands every node in numbering order until none is left (new nodes stop at the budget).
    pub fn fill(&mut self) -> Result<(), GraphError> {
        while self.next_fill < self.g.nodes.len() {
            self.expand(self.next_fill as u32)?;
            self.next_fill += 1;
        }
        Ok(())
    }

    /// Fills the graph and hands it over.
    pub fn finish(mut self) -> Result<Graph, GraphError> {
        self.fill()?;
        self.g.slips = self.lat.slips() - self.slips0;
        Ok(self.g)
    }

    /// Expands nodes in numbering order only until the graph holds `nodes` nodes, then hands it
    /// over. The edges of nodes left unexpanded are marked [`Target::Truncated`] (labelled with
    /// their trigger strain and cell), so a walk that needs them reports the budget.
    pub fn finish_within(mut self, nodes: usize) -> Result<Graph, GraphError> {
        while self.next_fill < self.g.nodes.len() && self.g.nodes.len() < nodes {
            self.expand(self.next_fill as u32)?;
            self.next_fill += 1;
        }
        for k in 0..self.g.nodes.len() {
            if !self.done[k] {
                let n = self.g.nodes[k];
                let cut = |strain, trigger| Edge {
                    to: Target::Truncated,
                    strain,
                    trigger,
                    slips: 0,
                    cells_at: 0,
                    cells_len: 0,
                };
                self.g.up[k] = cut(n.eps_plus, n.cell_plus);
                self.g.down[k] = cut(n.eps_minus, n.cell_minus);
            }
        }
        self.g.slips = self.lat.slips() - self.slips0;
        Ok(self.g)
    }

    /// Computes one edge of `node`; the working lattice is at the node's configuration.
    fn explore(&mut self, node: &Node, dir: Dir) -> Result<Edge, GraphError> {
        let g = &mut self.g;
        let lat = &mut self.lat;
        let log = &mut self.log;
        let (strain, trigger) = match dir {
            Dir::Up => (node.eps_plus, node.cell_plus),
            Dir::Down => (node.eps_minus, node.cell_minus),
        };
        let mut edge = Edge {
            to: Target::Outside,
            strain,
            trigger,
            slips: 0,
            cells_at: g.cells.len() as u32,
            cells_len: 0,
        };
        let inside = match (self.w_fixed, dir) {
            (Some(w), Dir::Up) => strain < w,
            (Some(w), Dir::Down) => strain > -w,
            (None, _) => true,
        };
        // Leave room past the trigger for the target strain handed to `advance`.
        if !inside || !g.scale.strain_in_range(g.scale.strain_of(strain) * 1.001) {
            return Ok(edge);
        }
        lat.set_strain_fixed(strain)?;
        log.0.clear();
        let target = match dir {
            Dir::Up => strain + 1,
            Dir::Down => strain - 1,
        };
        match lat.advance(target, log)? {
            Advance::Triggered(c) => debug_assert_eq!(c as u32, trigger),
            Advance::Reached => unreachable!("the interval bound is an instability"),
        }
        let settled = lat.relax(log);
        edge.slips = log.0.len() as u64;
        log.0.sort_unstable();
        log.0.dedup();
        g.cells.extend_from_slice(&log.0);
        edge.cells_len = log.0.len() as u32;
        match settled {
            Ok(_) => {}
            Err(e @ (ModelError::AvalancheLoop { .. } | ModelError::AvalancheCap { .. })) => {
                edge.to = Target::Failed(g.failures.len() as u32);
                g.failures.push(e);
                return Ok(edge);
            }
            Err(e) => return Err(e.into()),
        }
        let ell = lat.configuration();
        let arena = &g.arena;
        edge.to = match g
            .index
            .find(lat.hash(), |id| arena.equals(id as usize, ell))
        {
            Some(id) => Target::Node(id),
            None if g.nodes.len() < g.options.max_nodes => {
                Target::Node(add_to(g, &mut self.done, lat))
            }
            None => Target::Truncated,
        };
        Ok(edge)
    }
}

/// Adds the node `lat` is at, with placeholder edges.
fn add_to(g: &mut Graph, done: &mut Vec<bool>, lat: &Lattice) -> u32 {
    let id = g.add_node(lat);
    let placeholder = Edge {
        to: Target::Outside,
        strain: 0,
        trigger: 0,
        slips: 0,
        cells_at: 0,
        cells_len: 0,
    };
    g.up.push(placeholder);
    g.down.push(placeholder);
    done.push(false);
    id
}

impl Graph {
    /// Builds the graph reachable from the stable state `start` (which is not modified), breadth
    /// first: nodes are numbered in discovery order.
    pub fn build(start: &Lattice, options: BuildOptions) -> Result<Graph, GraphError> {
        Explorer::new(start, options)?.finish()
    }
}
