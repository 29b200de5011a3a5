//! Strongly connected components of a transition graph: Tarjan's algorithm with an explicit
//! stack, so a path of 10⁵ nodes cannot overflow the call stack.

use super::{Dir, Graph};

/// The strongly connected components.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Components {
    /// Component of every node.
    pub of: Vec<u32>,
    /// Size of every component.
    pub sizes: Vec<u32>,
}

impl Components {
    /// Number of components.
    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// Components with more than one node (the reversible regions).
    pub fn nontrivial(&self) -> usize {
        self.sizes.iter().filter(|&&s| s > 1).count()
    }

    /// The size of the largest component.
    pub fn largest(&self) -> u32 {
        self.sizes.iter().copied().max().unwrap_or(0)
    }

    /// The nodes of component `c`, ascending.
    pub fn members(&self, c: u32) -> Vec<u32> {
        (0..self.of.len() as u32)
            .filter(|&n| self.of[n as usize] == c)
            .collect()
    }
}

/// Successors of a node inside the graph (U first, then D).
fn successors(g: &Graph, n: u32) -> [Option<u32>; 2] {
    [g.next(n, Dir::Up), g.next(n, Dir::Down)]
}

/// Tarjan's algorithm. Components are numbered in the order they complete, which is a reverse
/// topological order: a component's edges lead only to components with smaller numbers.
pub fn components(g: &Graph) -> Components {
    components_of(g.len(), |n| successors(g, n))
}

/// Tarjan's algorithm on any graph of out-degree ≤ 2 given by `succ`.
pub(super) fn components_of(n: usize, succ: impl Fn(u32) -> [Option<u32>; 2]) -> Components {
    const UNSEEN: u32 = u32::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0u32; n];
    let mut on_stack = vec![false; n];
    let mut of = vec![UNSEEN; n];
    let mut sizes = Vec::new();
    let mut stack: Vec<u32> = Vec::new();
    // The explicit call stack: (node, next successor slot to look at).
    let mut calls: Vec<(u32, u8)> = Vec::new();
    let mut counter = 0u32;
    for root in 0..n as u32 {
        if index[root as usize] != UNSEEN {
            continue;
        }
        calls.push((root, 0));
        index[root as usize] = counter;
        low[root as usize] = counter;
        counter += 1;
        stack.push(root);
        on_stack[root as usize] = true;
        while let Some(&mut (v, ref mut slot)) = calls.last_mut() {
            let s = succ(v);
            if (*slot as usize) < s.len() {
                let w = s[*slot as usize];
                *slot += 1;
                if let Some(w) = w {
                    let wi = w as usize;
                    if index[wi] == UNSEEN {
                        index[wi] = counter;
                        low[wi] = counter;
                        counter += 1;
                        stack.push(w);
                        on_stack[wi] = true;
                        calls.push((w, 0));
                    } else if on_stack[wi] {
                        low[v as usize] = low[v as usize].min(index[wi]);
                    }
                }
                continue;
            }
            // All successors done: close v.
            calls.pop();
            if let Some(&(parent, _)) = calls.last() {
                low[parent as usize] = low[parent as usize].min(low[v as usize]);
            }
            if low[v as usize] == index[v as usize] {
                let c = sizes.len() as u32;
                let mut size = 0;
                loop {
                    let w = stack.pop().expect("Tarjan stack holds the component");
                    on_stack[w as usize] = false;
                    of[w as usize] = c;
                    size += 1;
                    if w == v {
                        break;
                    }
                }
                sizes.push(size);
            }
        }
    }
    Components { of, sizes }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_edges(n: usize, edges: &[(u32, u32)]) -> Components {
        let mut succ = vec![[None, None]; n];
        for &(a, b) in edges {
            let s: &mut [Option<u32>; 2] = &mut succ[a as usize];
            if s[0].is_none() {
                s[0] = Some(b);
            } else {
                s[1] = Some(b);
            }
        }
        components_of(n, |v| succ[v as usize])
    }

    /// Reference: u and v share a component iff each reaches the other.
    fn reach(n: usize, edges: &[(u32, u32)]) -> Vec<Vec<bool>> {
        let mut r = vec![vec![false; n]; n];
        for (i, row) in r.iter_mut().enumerate() {
            row[i] = true;
        }
        for &(a, b) in edges {
            r[a as usize][b as usize] = true;
        }
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    if r[i][k] && r[k][j] {
                        r[i][j] = true;
                    }
                }
            }
        }
        r
    }

    #[test]
    fn matches_mutual_reachability() {
        let edges = [
            (0, 1),
            (1, 2),
            (2, 0),
            (2, 3),
            (3, 4),
            (4, 3),
            (5, 5),
            (5, 6),
            (6, 7),
            (7, 6),
            (7, 0),
        ];
        let c = from_edges(8, &edges);
        let r = reach(8, &edges);
        for (i, ri) in r.iter().enumerate() {
            for (j, rj) in r.iter().enumerate() {
                assert_eq!(c.of[i] == c.of[j], ri[j] && rj[i], "{i} {j}");
            }
        }
        assert_eq!(c.count(), 4);
        assert_eq!(c.largest(), 3);
        // Reverse topological numbering: every edge goes to the same or a smaller component.
        for &(a, b) in &edges {
            assert!(c.of[b as usize] <= c.of[a as usize]);
        }
    }

    #[test]
    fn long_chain_does_not_recurse() {
        // 10⁶ nodes in one path and one big cycle: a recursive Tarjan would overflow.
        let n = 1_000_000u32;
        let chain = components_of(n as usize, |v| [(v + 1 < n).then_some(v + 1), None]);
        assert_eq!(chain.count(), n as usize);
        let ring = components_of(n as usize, |v| [Some((v + 1) % n), None]);
        assert_eq!(ring.sizes, vec![n]);
    }
}
