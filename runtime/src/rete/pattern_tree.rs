//! The order CLIPS's pattern network hands a fact to its pattern nodes. CLIPS keeps one tree
//! of field tests per deftemplate (fields that test nothing have no node; a pattern that
//! tests nothing gets a node of its own at the top). A fact walks the tree depth first: at
//! each node that matches, the node's own alpha memory first (if a pattern ends there), then
//! the node's children, newest first. So a pattern whose tests are a prefix of another's is
//! matched first, whatever their age, and two patterns that part ways are ordered by the
//! age of the nodes where they part.
//!
//! Each pattern-node group of the [`super::Matcher`] (numbered in creation order) has its
//! path of node segments; [`PatternTree::rank`] is its place in that walk.

use rustc_hash::FxHashMap;

#[derive(Default)]
pub(crate) struct PatternTree {
    /// Each group's path: the relation (its network), then one segment per node.
    paths: Vec<Vec<String>>,
    /// Each group's place in the walk; stale while `dirty`.
    ranks: Vec<usize>,
    dirty: bool,
}

impl PatternTree {
    /// Adds the next group, with its path.
    pub(crate) fn add(&mut self, path: Vec<String>) {
        self.paths.push(path);
        self.dirty = true;
    }

    /// Group `group`'s place in the walk (smaller first).
    pub(crate) fn rank(&mut self, group: usize) -> usize {
        if self.dirty {
            self.rerank();
        }
        self.ranks[group]
    }

    /// Whether group `a`'s node is an ancestor of group `b`'s (its path a proper prefix).
    pub(crate) fn is_ancestor(&self, a: usize, b: usize) -> bool {
        let (pa, pb) = (&self.paths[a], &self.paths[b]);
        pa.len() < pb.len() && pb.starts_with(pa)
    }

    fn rerank(&mut self) {
        // A node was made with the first group through it: the oldest group below it.
        let mut made: FxHashMap<&[String], usize> = FxHashMap::default();
        for (g, path) in self.paths.iter().enumerate() {
            for k in 1..=path.len() {
                made.entry(&path[..k]).or_insert(g);
            }
        }
        let mut order: Vec<usize> = (0..self.paths.len()).collect();
        order.sort_by(|&x, &y| {
            let (px, py) = (&self.paths[x], &self.paths[y]);
            let common = px.iter().zip(py).take_while(|(a, b)| a == b).count();
            match (common == px.len(), common == py.len()) {
                (true, true) => x.cmp(&y),
                // A node's own memory before its children.
                (true, false) => std::cmp::Ordering::Less,
                (false, true) => std::cmp::Ordering::Greater,
                // Siblings: the newer node first.
                (false, false) => made[&py[..=common]].cmp(&made[&px[..=common]]),
            }
        });
        self.ranks = vec![0; self.paths.len()];
        for (rank, g) in order.into_iter().enumerate() {
            self.ranks[g] = rank;
        }
        self.dirty = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(segments: &[&str]) -> Vec<String> {
        segments.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_prefix_comes_before_the_longer_pattern_and_siblings_newest_first() {
        let mut tree = PatternTree::default();
        tree.add(path(&["a", "(0:x)"])); // 0
        tree.add(path(&["a", "(0:y)"])); // 1
        tree.add(path(&["a", "(0:x)", "(1:z)"])); // 2
        tree.add(path(&["a", "nothing tested"])); // 3
        tree.add(path(&["b", "nothing tested"])); // 4
        let mut order: Vec<usize> = (0..5).collect();
        order.sort_by_key(|&g| tree.rank(g));
        // b's network is newer than a's; in a's, the top node that tests nothing (3) is the
        // newest, then (0:y), then (0:x) with its memory before its child (1:z).
        assert_eq!(order, vec![4, 3, 1, 0, 2]);
    }
}
