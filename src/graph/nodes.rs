//! The transition graph as data: nodes (stable configurations with their stability interval),
//! their U and D edges, and what can be read off them. Built by [`super::build`].

use super::BuildOptions;
use super::store::{ConfigArena, HashIndex};
use crate::model::fixed::Scale;
use crate::model::{Lattice, ModelError};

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
    pub(super) cells_at: u32,
    pub(super) cells_len: u32,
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
    pub(super) scale: Scale,
    pub(super) size: usize,
    pub(super) options: BuildOptions,
    pub(super) arena: ConfigArena,
    pub(super) index: HashIndex,
    pub(super) nodes: Vec<Node>,
    pub(super) up: Vec<Edge>,
    pub(super) down: Vec<Edge>,
    pub(super) cells: Vec<u32>,
    pub(super) failures: Vec<ModelError>,
    pub(super) slips: u64,
}

impl Graph {
    pub(super) fn add_node(&mut self, lat: &Lattice) -> u32 {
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
