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

use std::fmt;

use super::cursor::move_to;
use super::store::{ConfigArena, HashIndex};
use crate::model::fixed::Scale;
use crate::model::{Advance, Lattice, ModelError, Observer, SlipEvent};
use crate::protocol::AmplitudeError;

/// Driving direction of an edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dir {
    /// Strain increasing: the transition at ε⁺.
    Up,
    /// Strain decreasing: the transition at ε⁻.
    Down,
}

impl Dir {
    /// "U" or "D".
    pub fn letter(self) -> &'static str {
        match self {
            Dir::Up => "U",
            Dir::Down => "D",
        }
    }
}

/// Where an edge leads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A node of the graph.
    Node(u32),
    /// The trigger strain lies outside the window (or the representable range): not followed.
    Outside,
    /// The avalanche was relaxed but led to a new state past the node budget.
    Truncated,
    /// The avalanche never settled; the error is [`Graph::failure`] of this index.
    Failed(u32),
}

/// One stable configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Node {
    /// ε⁻ in engine units (2μ ε).
    pub eps_minus: i64,
    /// ε⁺ in engine units.
    pub eps_plus: i64,
    /// The cell that slips backward at ε⁻.
    pub cell_minus: u32,
    /// The cell that slips forward at ε⁺.
    pub cell_plus: u32,
    /// The configuration hash.
    pub hash: u64,
}

/// One transition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Edge {
    /// Where it leads.
    pub to: Target,
    /// The trigger strain (ε⁺ for U, ε⁻ for D) in engine units.
    pub strain: i64,
    /// The cell that becomes unstable first.
    pub trigger: u32,
    /// Slips in the avalanche, trigger included (0 when not computed).
    pub slips: u64,
    cells_at: u32,
    cells_len: u32,
}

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

/// Why a graph could not be built or read.
#[derive(Debug, Clone, PartialEq)]
pub enum GraphError {
    /// The engine stopped (landscape full, stress out of range, …).
    Model(ModelError),
    /// The start state is mid-avalanche.
    StartUnstable,
    /// A bad option.
    Invalid {
        /// Which option.
        what: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        expected: &'static str,
    },
    /// A bad driving amplitude.
    Amplitude(AmplitudeError),
    /// A walk on the graph needed an edge that was not explored.
    Unexplored {
        /// The node the walk was at.
        node: u32,
        /// The edge it needed.
        dir: Dir,
        /// The edge's trigger strain.
        strain: f64,
        /// Why it is missing: "outside the window", "past the node budget", or the avalanche error.
        why: String,
    },
    /// A walk went round a cycle of transitions at one strain (the drive would never end).
    Runaway {
        /// A node on the cycle.
        node: u32,
    },
}

impl fmt::Display for GraphError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GraphError::Model(e) => write!(f, "{e}"),
            GraphError::Amplitude(e) => write!(f, "{e}"),
            GraphError::StartUnstable => write!(
                f,
                "the start state is mid-avalanche; relax it before building its graph"
            ),
            GraphError::Invalid {
                what,
                value,
                expected,
            } => write!(f, "invalid {what} = {value}: expected {expected}"),
            GraphError::Unexplored {
                node,
                dir,
                strain,
                why,
            } => write!(
                f,
                "the walk needs the {} edge of node {node} (strain {strain:.6}), which is {why}; \
                 widen --window or raise --max-nodes",
                dir.letter()
            ),
            GraphError::Runaway { node } => write!(
                f,
                "transitions cycle forever at one strain through node {node}; the drive would \
                 never settle"
            ),
        }
    }
}

impl std::error::Error for GraphError {}

impl From<ModelError> for GraphError {
    fn from(e: ModelError) -> Self {
        GraphError::Model(e)
    }
}

impl From<AmplitudeError> for GraphError {
    fn from(e: AmplitudeError) -> Self {
        GraphError::Amplitude(e)
    }
}

/// Counts of a built graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GraphStats {
    /// Nodes.
    pub nodes: usize,
    /// Edges between two nodes of the graph.
    pub edges: usize,
    /// Edges not followed because their trigger strain is outside the window.
    pub outside: usize,
    /// Edges that led past the node budget.
    pub truncated: usize,
    /// Edges whose avalanche never settled.
    pub failed: usize,
    /// Slips made while building (avalanches and moves between nodes).
    pub slips: u64,
    /// Bytes of configuration storage.
    pub arena_bytes: usize,
}

/// The transition graph.
#[derive(Debug, Clone)]
pub struct Graph {
    scale: Scale,
    size: usize,
    options: BuildOptions,
    arena: ConfigArena,
    index: HashIndex,
    nodes: Vec<Node>,
    up: Vec<Edge>,
    down: Vec<Edge>,
    cells: Vec<u32>,
    failures: Vec<ModelError>,
    slips: u64,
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

    fn add_node(&mut self, lat: &Lattice) -> u32 {
        let ((em, cm), (ep, cp)) = lat.stability_interval_fixed();
        let id = self.arena.push(lat.configuration()) as u32;
        self.index.insert(lat.hash(), id);
        self.nodes.push(Node {
            eps_minus: em,
            eps_plus: ep,
            cell_minus: cm as u32,
            cell_plus: cp as u32,
            hash: lat.hash(),
        });
        id
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no node (never true for a built graph).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The start node (always 0).
    pub fn start(&self) -> u32 {
        0
    }

    /// Lattice side N.
    pub fn size(&self) -> usize {
        self.size
    }

    /// Cells per configuration.
    pub fn cells(&self) -> usize {
        self.arena.cells()
    }

    /// The options it was built with.
    pub fn options(&self) -> BuildOptions {
        self.options
    }

    /// The fixed-point scale, to convert engine strains.
    pub fn scale(&self) -> Scale {
        self.scale
    }

    /// Engine units to a strain.
    pub fn strain_of(&self, v: i64) -> f64 {
        self.scale.strain_of(v)
    }

    /// Node `id`.
    pub fn node(&self, id: u32) -> &Node {
        &self.nodes[id as usize]
    }

    /// All nodes, by number.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The stability interval of node `id` as strains.
    pub fn interval(&self, id: u32) -> (f64, f64) {
        let n = self.node(id);
        (self.strain_of(n.eps_minus), self.strain_of(n.eps_plus))
    }

    /// The edge of node `id` in direction `dir`.
    pub fn edge(&self, id: u32, dir: Dir) -> &Edge {
        match dir {
            Dir::Up => &self.up[id as usize],
            Dir::Down => &self.down[id as usize],
        }
    }

    /// The node an edge leads to, if it is in the graph.
    pub fn next(&self, id: u32, dir: Dir) -> Option<u32> {
        match self.edge(id, dir).to {
            Target::Node(t) => Some(t),
            _ => None,
        }
    }

    /// The distinct cells that slipped in an edge's avalanche, ascending.
    pub fn edge_cells(&self, e: &Edge) -> &[u32] {
        &self.cells[e.cells_at as usize..][..e.cells_len as usize]
    }

    /// The error of a failed edge.
    pub fn failure(&self, k: u32) -> &ModelError {
        &self.failures[k as usize]
    }

    /// The configuration of node `id`.
    pub fn configuration(&self, id: u32) -> Vec<i32> {
        self.arena.get(id as usize)
    }

    /// Writes the configuration of node `id` into `out`.
    pub fn load(&self, id: u32, out: &mut [i32]) {
        self.arena.load(id as usize, out)
    }

    /// The configurations' storage.
    pub fn arena(&self) -> &ConfigArena {
        &self.arena
    }

    /// The node holding configuration `ell`, if any.
    pub fn find(&self, ell: &[i32]) -> Option<u32> {
        if ell.len() != self.cells() {
            return None;
        }
        let h = crate::model::config_hash(ell);
        self.index.find(h, |id| self.arena.equals(id as usize, ell))
    }

    /// The paper's d_st between two nodes.
    pub fn distance(&self, a: u32, b: u32) -> f64 {
        self.arena.hamming(a as usize, b as usize) as f64 / self.cells() as f64
    }

    /// Why an edge is not a graph edge, in words (None for a graph edge).
    pub fn missing_reason(&self, e: &Edge) -> Option<String> {
        match e.to {
            Target::Node(_) => None,
            Target::Outside => Some("outside the strain window".into()),
            Target::Truncated => Some("past the node budget".into()),
            Target::Failed(k) => Some(format!(
                "an avalanche that never settles ({})",
                self.failure(k)
            )),
        }
    }

    /// Counts.
    pub fn stats(&self) -> GraphStats {
        let mut s = GraphStats {
            nodes: self.nodes.len(),
            slips: self.slips,
            arena_bytes: self.arena.bytes(),
            ..Default::default()
        };
        for e in self.up.iter().chain(&self.down) {
            match e.to {
                Target::Node(_) => s.edges += 1,
                Target::Outside => s.outside += 1,
                Target::Truncated => s.truncated += 1,
                Target::Failed(_) => s.failed += 1,
            }
        }
        s
    }
}
