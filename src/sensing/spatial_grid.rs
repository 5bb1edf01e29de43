//! A uniform grid over bounding boxes, so that sensing costs about linear time in the number
//! of robots. Entries are grouped by cell in a deterministic order, and queries return their
//! items sorted, so queries are deterministic.

use crate::Vec2;

/// Items bucketed by the grid cells their bounds overlap.
#[derive(Debug, Clone, Default)]
pub struct SpatialGrid {
    cell_m: f64,
    /// `(cell key, item)` for every cell an item's bounds overlap, grouped by cell (each cell's
    /// run in the cell table, its entries in the order made).
    entries: Vec<(i64, usize)>,
    /// The entries as made, before [`SpatialGrid::group_by_cell`] (kept for its buffer).
    made: Vec<(i64, usize)>,
    large: Vec<usize>,
    /// Each occupied cell's run of `entries`, by cell key: an open-addressing table (linear
    /// probing, a power of two at least twice the entries), so that a query looks a cell up in
    /// constant time instead of searching the entries.
    cells: Vec<CellRun>,
}

/// One slot of [`SpatialGrid`]'s cell table: the cell's key and its run `entries[start..end]`
/// (`end == 0`: an empty slot; an occupied cell's run is never empty).
#[derive(Debug, Clone, Copy, Default)]
struct CellRun {
    key: i64,
    start: u32,
    end: u32,
}

/// The first slot to probe for `key` in a table of `mask + 1` slots.
fn slot_of(key: i64, mask: usize) -> usize {
    ((key as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as usize & mask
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
        self.made.clear();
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
                    grid.made.push((cell_key(ix, iy), i));
                }
            }
        }
        grid.group_by_cell();
    }

    /// The slot of cell `key` in a table of `mask + 1` slots: its own, or the empty one where
    /// it would go.
    fn slot_for(cells: &[CellRun], key: i64, mask: usize) -> usize {
        let mut slot = slot_of(key, mask);
        while cells[slot].end != 0 && cells[slot].key != key {
            slot = (slot + 1) & mask;
        }
        slot
    }

    /// Groups the entries made by cell, a counting sort through the cell table, and leaves the
    /// table with each cell's run: the cells in the table's slot order, each cell's entries in
    /// the order made (so the same items give the same grid). Without a table (no entries, or
    /// more than a `u32` counts) the entries stay as made, and queries scan them.
    fn group_by_cell(&mut self) {
        self.cells.clear();
        let n = self.made.len();
        if n == 0 || u32::try_from(n).is_err() {
            std::mem::swap(&mut self.entries, &mut self.made);
            return;
        }
        let mask = (2 * n).next_power_of_two() - 1;
        self.cells.resize(mask + 1, CellRun::default());
        // Each cell's count, in `end` (a slot of count 0 is empty).
        for &(key, _) in &self.made {
            let slot = Self::slot_for(&self.cells, key, mask);
            self.cells[slot].key = key;
            self.cells[slot].end += 1;
        }
        // Each run's place, in slot order: `end` its end, `start` the next entry's place.
        let mut at = 0;
        for run in self.cells.iter_mut().filter(|r| r.end != 0) {
            run.start = at;
            at += run.end;
            run.end = at;
        }
        self.entries.clear();
        self.entries.resize(n, (0, 0));
        for &e in &self.made {
            let slot = Self::slot_for(&self.cells, e.0, mask);
            let place = &mut self.cells[slot].start;
            self.entries[*place as usize] = e;
            *place += 1;
        }
        // Every `start` is now its run's end, which is the next run's start: put them back.
        let mut at = 0;
        for run in self.cells.iter_mut().filter(|r| r.end != 0) {
            run.start = at;
            at = run.end;
        }
    }

    /// The entries of the cell `key` (none where it holds no item).
    fn cell_entries(&self, key: i64) -> &[(i64, usize)] {
        let mask = self.cells.len() - 1;
        let mut slot = slot_of(key, mask);
        loop {
            let run = self.cells[slot];
            if run.end == 0 {
                return &[];
            }
            if run.key == key {
                return &self.entries[run.start as usize..run.end as usize];
            }
            slot = (slot + 1) & mask;
        }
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
        if cells > self.entries.len() as i64 || self.cells.is_empty() {
            // More cells than entries (a large radius): one pass over the entries costs less,
            // so a query never costs more than O(entries) whatever the radius. (Without a cell
            // table, too.)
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
            // Each cell of the box looked up in the table.
            for ix in x0..=x1 {
                for iy in y0..=y1 {
                    out.extend(self.cell_entries(cell_key(ix, iy)).iter().map(|e| e.1));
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
    fn a_query_returns_exactly_the_items_whose_cells_meet_its_box() {
        // Random items (small and large, on both sides of both axes) in random grids: every
        // query returns, ascending and each once, the large items and those whose box of cells
        // meets the query's box of cells, as the definition says, by the cell table and by the
        // scan of the entries alike.
        let mut next = crate::test_support::uniform(3);
        for case in 0..200 {
            let cell = 0.3 + 2.0 * next();
            let items: Vec<(usize, (Vec2, Vec2))> = (0..1 + case % 40)
                .map(|i| {
                    let p = Vec2::new(60.0 * next() - 30.0, 60.0 * next() - 30.0);
                    let half = Vec2::new(next(), next()) * if i % 13 == 0 { 200.0 * cell } else { 1.5 * cell };
                    (i, (p - half, p + half))
                })
                .collect();
            let g = SpatialGrid::build(cell, items.clone());
            let cells_of = |(lo, hi): (Vec2, Vec2)| (g.cell_of(lo), g.cell_of(hi));
            for _ in 0..20 {
                let center = Vec2::new(70.0 * next() - 35.0, 70.0 * next() - 35.0);
                let radius = if next() < 0.1 { 100.0 * next() } else { 3.0 * next() };
                let ((qx0, qy0), (qx1, qy1)) = cells_of((center - Vec2::splat(radius), center + Vec2::splat(radius)));
                let expected: Vec<usize> = items
                    .iter()
                    .filter(|(_, b)| {
                        let ((x0, y0), (x1, y1)) = cells_of(*b);
                        let large = (x1 - x0 + 1) * (y1 - y0 + 1) > MAX_CELLS_PER_ITEM;
                        large || (x0 <= qx1 && qx0 <= x1 && y0 <= qy1 && qy0 <= y1)
                    })
                    .map(|(i, _)| *i)
                    .collect();
                assert_eq!(g.query(center, radius), expected, "case {case}: query about {center}, radius {radius}");
            }
        }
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
