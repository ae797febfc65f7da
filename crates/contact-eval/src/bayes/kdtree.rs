//! A k-d tree for exact k-nearest-neighbour queries in `D` dimensions
//! (Euclidean distance), built once over a reference set.

/// Points per leaf.
const LEAF: usize = 12;

enum Node {
    Leaf {
        start: usize,
        end: usize,
    },
    Split {
        dim: usize,
        value: f64,
        left: usize,
        right: usize,
    },
}

/// A k-d tree over points of `D` coordinates.
pub struct KdTree<const D: usize> {
    /// Points in tree order.
    points: Vec<[f64; D]>,
    /// Original index of each point in tree order.
    index: Vec<usize>,
    nodes: Vec<Node>,
}

/// One neighbour: squared distance and the original index of the point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbour {
    /// Squared Euclidean distance.
    pub dist2: f64,
    /// Index of the point in the reference set.
    pub index: usize,
}

/// The `k` best found so far, sorted by (distance, index): ties are broken
/// by the lower index, so results do not depend on the tree's layout.
struct Best {
    k: usize,
    items: Vec<Neighbour>,
}

impl Best {
    fn worst(&self) -> f64 {
        if self.items.len() < self.k {
            f64::INFINITY
        } else {
            self.items[self.k - 1].dist2
        }
    }

    fn offer(&mut self, n: Neighbour) {
        let full = self.items.len() == self.k;
        if full {
            let w = self.items[self.k - 1];
            if (n.dist2, n.index) >= (w.dist2, w.index) {
                return;
            }
        }
        let pos = self
            .items
            .partition_point(|m| (m.dist2, m.index) < (n.dist2, n.index));
        if full {
            self.items.pop();
        }
        self.items.insert(pos, n);
    }
}

impl<const D: usize> KdTree<D> {
    /// Build over `points` (finite coordinates).
    pub fn build(points: &[[f64; D]]) -> Self {
        let mut order: Vec<usize> = (0..points.len()).collect();
        let mut nodes = Vec::new();
        build_node(points, &mut order, 0, &mut nodes);
        KdTree {
            points: order.iter().map(|&i| points[i]).collect(),
            index: order,
            nodes,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the tree has no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The `k` nearest points to `q`, nearest first (fewer if the tree has
    /// fewer points). `skip` excludes one original index (for
    /// leave-one-out queries of a reference point).
    pub fn nearest(&self, q: &[f64; D], k: usize, skip: Option<usize>) -> Vec<Neighbour> {
        let mut best = Best {
            k: k.max(1),
            items: Vec::with_capacity(k + 1),
        };
        if !self.nodes.is_empty() {
            self.search(0, q, skip, &mut best);
        }
        best.items.truncate(k);
        best.items
    }

    fn search(&self, node: usize, q: &[f64; D], skip: Option<usize>, best: &mut Best) {
        match self.nodes[node] {
            Node::Leaf { start, end } => {
                for i in start..end {
                    if Some(self.index[i]) == skip {
                        continue;
                    }
                    let p = &self.points[i];
                    let mut d2 = 0.0;
                    for j in 0..D {
                        let t = p[j] - q[j];
                        d2 += t * t;
                    }
                    if d2 <= best.worst() {
                        best.offer(Neighbour {
                            dist2: d2,
                            index: self.index[i],
                        });
                    }
                }
            }
            Node::Split {
                dim,
                value,
                left,
                right,
            } => {
                let diff = q[dim] - value;
                let (near, far) = if diff <= 0.0 {
                    (left, right)
                } else {
                    (right, left)
                };
                self.search(near, q, skip, best);
                if diff * diff <= best.worst() {
                    self.search(far, q, skip, best);
                }
            }
        }
    }
}

/// Build the subtree of `order` (a slice of indices into `points`) at
/// `offset` in tree order; returns its node index.
fn build_node<const D: usize>(
    points: &[[f64; D]],
    order: &mut [usize],
    offset: usize,
    nodes: &mut Vec<Node>,
) -> usize {
    let me = nodes.len();
    if order.len() <= LEAF {
        nodes.push(Node::Leaf {
            start: offset,
            end: offset + order.len(),
        });
        return me;
    }
    // split the dimension of largest spread at the median
    let spread_of = |j: usize| {
        let (lo, hi) = order
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                (lo.min(points[i][j]), hi.max(points[i][j]))
            });
        hi - lo
    };
    // the first dimension of the largest spread
    let dim = (0..D)
        .map(|j| (j, spread_of(j)))
        .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best })
        .0;
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        points[a][dim].total_cmp(&points[b][dim]).then(a.cmp(&b))
    });
    let value = points[order[mid]][dim];
    nodes.push(Node::Leaf { start: 0, end: 0 }); // placeholder
    let (lo, hi) = order.split_at_mut(mid);
    let left = build_node(points, lo, offset, nodes);
    let right = build_node(points, hi, offset + mid, nodes);
    nodes[me] = Node::Split {
        dim,
        value,
        left,
        right,
    };
    me
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute<const D: usize>(
        pts: &[[f64; D]],
        q: &[f64; D],
        k: usize,
        skip: Option<usize>,
    ) -> Vec<usize> {
        let mut d: Vec<(f64, usize)> = pts
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != skip)
            .map(|(i, p)| {
                (
                    p.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum::<f64>(),
                    i,
                )
            })
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        d.into_iter().take(k).map(|x| x.1).collect()
    }

    #[test]
    fn matches_brute_force_including_ties_and_skips() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // coarse grid values give many exact ties
        let pts: Vec<[f64; 3]> = (0..2000)
            .map(|_| [0, 1, 2].map(|_| (rng.random::<f64>() * 6.0).floor()))
            .collect();
        let tree = KdTree::build(&pts);
        assert_eq!(tree.len(), 2000);
        for t in 0..100 {
            let q = [0, 1, 2].map(|_| rng.random::<f64>() * 6.0);
            let skip = (t % 2 == 0).then_some(t * 7);
            for k in [1, 5, 17] {
                let got: Vec<usize> = tree.nearest(&q, k, skip).iter().map(|n| n.index).collect();
                assert_eq!(got, brute(&pts, &q, k, skip), "query {t}, k {k}");
            }
        }
    }

    #[test]
    fn small_and_empty_trees() {
        let empty: KdTree<2> = KdTree::build(&[]);
        assert!(empty.nearest(&[0.0, 0.0], 3, None).is_empty());
        let two = KdTree::build(&[[0.0, 0.0], [1.0, 0.0]]);
        assert_eq!(two.nearest(&[0.9, 0.0], 5, None).len(), 2);
        assert_eq!(two.nearest(&[0.9, 0.0], 5, Some(1))[0].index, 0);
    }
}
