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

impl SpatialGrid {
    /// Buckets items given as `(index, (min, max))` into cells of `cell_m`.
    pub fn build(cell_m: f64, items: impl IntoIterator<Item = (usize, (Vec2, Vec2))>) -> Self {
        let cell_m = if cell_m.is_finite() && cell_m > 0.0 { cell_m } else { 1.0 };
        let mut grid = SpatialGrid { cell_m, entries: Vec::new(), large: Vec::new() };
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
        grid
    }

    fn cell_of(&self, p: Vec2) -> (i64, i64) {
        let c = |v: f64| (v / self.cell_m).floor().clamp(-1e9, 1e9) as i64;
        (c(p.x), c(p.y))
    }

    /// Indices of the items whose cells meet the disc about `center`, ascending, each once
    /// (a superset of the items within `radius_m`).
    pub fn query(&self, center: Vec2, radius_m: f64) -> Vec<usize> {
        let (x0, y0) = self.cell_of(center - Vec2::splat(radius_m));
        let (x1, y1) = self.cell_of(center + Vec2::splat(radius_m));
        let mut out = self.large.clone();
        for ix in x0..=x1 {
            for iy in y0..=y1 {
                let key = cell_key(ix, iy);
                let start = self.entries.partition_point(|e| e.0 < key);
                out.extend(self.entries[start..].iter().take_while(|e| e.0 == key).map(|e| e.1));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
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
}
