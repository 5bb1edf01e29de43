//! A uniform grid over bounding boxes, so that sensing costs about linear time in the number
//! of robots. Entries are kept in a sorted `Vec`, so queries are deterministic.

use crate::Vec2;

/// Items bucketed by the grid cells their bounds overlap.
#[derive(Debug, Clone, Default)]
pub struct SpatialGrid {
    cell_m: f64,
    entries: Vec<(i64, usize)>,
    large: Vec<usize>,
}

const MAX_CELLS_PER_ITEM: i64 = 4096;

fn cell_key(ix: i64, iy: i64) -> i64 {
    (ix << 32) ^ (iy & 0xffff_ffff)
}

/// The cell of a key (cell indices are clamped to ±1e9, within `i32`).
fn cell_of_key(key: i64) -> (i64, i64) {
    (key >> 32, i64::from(key as i32))
}

impl SpatialGrid {
    /// Buckets items given as `(index, (min, max))` into cells of `cell_m`.
    pub fn build(cell_m: f64, items: impl IntoIterator<Item = (usize, (Vec2, Vec2))>) -> Self {
        let mut grid = SpatialGrid::default();
        grid.rebuild(cell_m, items);
        grid
    }

    /// As [`SpatialGrid::build`], in place: the grid's lists are cleared and reused.
    pub fn rebuild(&mut self, cell_m: f64, items: impl IntoIterator<Item = (usize, (Vec2, Vec2))>) {
        self.cell_m = if cell_m.is_finite() && cell_m > 0.0 { cell_m } else { 1.0 };
        self.entries.clear();
        self.large.clear();
        let grid = self;
        for (i, (lo, hi)) in items {
            let (x0, y0) = grid.cell_of(lo);
            let (x1, y1) = grid.cell_of(hi);
            if (x1 - x0 + 1).saturating_mul(y1 - y0 + 1) > MAX_CELLS_PER_ITEM {
                grid.large.push(i);
                continue;
            }
            for ix in x0..=x1 {
                for iy in y0..=y1 {
                    grid.entries.push((cell_key(ix, iy), i));
                }
            }
        }
        grid.entries.sort_unstable();
    }

    fn cell_of(&self, p: Vec2) -> (i64, i64) {
        let c = |v: f64| crate::geometry::floor_clamped(v / self.cell_m);
        (c(p.x), c(p.y))
    }

    /// Indices of the items whose cells meet the disc about `center`, ascending, each once
    /// (a superset of the items within `radius_m`).
    pub fn query(&self, center: Vec2, radius_m: f64) -> Vec<usize> {
        let mut out = Vec::new();
        self.query_into(center, radius_m, &mut out);
        out
    }

    /// As [`SpatialGrid::query`], into `out` (cleared first), so that a caller can reuse one
    /// buffer.
    pub fn query_into(&self, center: Vec2, radius_m: f64, out: &mut Vec<usize>) {
        let (x0, y0) = self.cell_of(center - Vec2::splat(radius_m));
        let (x1, y1) = self.cell_of(center + Vec2::splat(radius_m));
        out.clear();
        out.extend_from_slice(&self.large);
        let cells = (x1 - x0 + 1).saturating_mul(y1 - y0 + 1);
        if cells > self.entries.len() as i64 {
            // More cells than entries (a large radius): one pass over the entries costs less,
            // so a query never costs more than O(entries) whatever the radius.
            out.extend(
                self.entries
                    .iter()
                    .filter(|e| {
                        let (ix, iy) = cell_of_key(e.0);
                        (x0..=x1).contains(&ix) && (y0..=y1).contains(&iy)
                    })
                    .map(|e| e.1),
            );
        } else {
            // A column's cells are one run of keys (two where its rows cross from negative to
            // not: the row is the key's low 32 bits, unsigned): one binary search per run.
            let runs = if y0 < 0 && y1 >= 0 { [(y0, -1), (0, y1)] } else { [(y0, y1), (1, 0)] };
            for ix in x0..=x1 {
                for &(from, to) in runs.iter().filter(|r| r.0 <= r.1) {
                    let (first, last) = (cell_key(ix, from), cell_key(ix, to));
                    let start = self.entries.partition_point(|e| e.0 < first);
                    out.extend(self.entries[start..].iter().take_while(|e| e.0 <= last).map(|e| e.1));
                }
            }
        }
        out.sort_unstable();
        out.dedup();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_finds_near_items_only() {
        let items = (0..100).map(|i| {
            let p = Vec2::new(i as f64, 0.0);
            (i, (p - Vec2::splat(0.1), p + Vec2::splat(0.1)))
        });
        let g = SpatialGrid::build(1.5, items);
        let q = g.query(Vec2::new(50.0, 0.0), 1.5);
        assert!(q.contains(&49) && q.contains(&50) && q.contains(&51), "neighbours found: {q:?}");
        assert!(!q.contains(&10) && q.len() <= 6, "far ones left out: {q:?}");
    }

    #[test]
    fn huge_radius_scans_the_entries_and_finds_the_same() {
        // Items at negative and positive cells, so that keys of negative y are decoded too.
        let items: Vec<(usize, (Vec2, Vec2))> = (0..50)
            .map(|i| {
                let p = Vec2::new(3.0 * i as f64 - 70.0, 2.0 * i as f64 - 40.0);
                (i, (p - Vec2::splat(0.2), p + Vec2::splat(0.2)))
            })
            .collect();
        let g = SpatialGrid::build(1.0, items.clone());
        for (center, radius) in [
            (Vec2::new(-1.0, 6.0), 2.0),
            (Vec2::new(0.0, 0.0), 30.0),
            (Vec2::new(-40.0, -20.0), 12.0),
            (Vec2::ZERO, 1e12),
        ] {
            let fast = g.query(center, radius);
            let expected: Vec<usize> = items
                .iter()
                .filter(|(_, (lo, hi))| {
                    lo.x <= center.x + radius
                        && hi.x >= center.x - radius
                        && lo.y <= center.y + radius
                        && hi.y >= center.y - radius
                })
                .map(|(i, _)| *i)
                .collect();
            assert!(!expected.is_empty() || radius > 1e6, "each box about {center} holds an item");
            for i in &expected {
                assert!(fast.contains(i), "item {i} within the box about {center} (radius {radius}) is found");
            }
        }
        assert_eq!(g.query(Vec2::ZERO, 1e12).len(), 50, "an unbounded query returns every item once");
    }
}
