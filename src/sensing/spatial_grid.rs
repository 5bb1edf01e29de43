//! A uniform grid over bounding boxes, so that sensing costs about linear time in the number
//! of robots. Entries are grouped by cell in a deterministic order, and queries return their
//! items sorted, so queries are deterministic.

use crate::Vec2;

/// Items bucketed by the grid cells their bounds overlap.
#[derive(Debug, Clone, Default)]
pub struct SpatialGrid {
    cell_m: f64,
    /// `(cell key, item)` for every cell an item's bounds overlap, grouped by block (in the
    /// order each block was first met), within a block by cell ([`cell_in_block`]), each cell's
    /// entries in the order made. Items made in an order that follows space (a crowd's robots,
    /// mostly) leave the entries of nearby cells near in memory, so a query's cells, and the
    /// next query's, are mostly in the cache already.
    entries: Vec<(i64, usize)>,
    /// The entries as made, before [`SpatialGrid::group_by_cell`] (kept for its buffer).
    made: Vec<(i64, usize)>,
    large: Vec<usize>,
    /// The occupied blocks of `BLOCK x BLOCK` cells, by block key: an open-addressing table
    /// (linear probing, a power of two at least twice the entries), so that a query looks a
    /// block up in constant time instead of searching the entries, once for all its cells there.
    blocks: Vec<BlockSlot>,
    /// For block `b` (its [`BlockSlot::index`]), `runs[b * RUN + c]..runs[b * RUN + c + 1]` are
    /// the entries of its cell `c`.
    runs: Vec<u32>,
    /// Working lists of [`SpatialGrid::group_by_cell`] (kept for their buffers): each entry
    /// made, its cell's run; each run's next place.
    place: Vec<u32>,
    cursor: Vec<u32>,
}

/// Cells per side of a block: `1 << BLOCK_SHIFT`.
const BLOCK_SHIFT: u32 = 2;
const BLOCK: i64 = 1 << BLOCK_SHIFT;
/// Offsets per block in [`SpatialGrid::runs`]: one more than its cells.
const RUN: usize = (BLOCK * BLOCK) as usize + 1;

/// One slot of [`SpatialGrid`]'s block table: the block's key and its index in the runs
/// (`u32::MAX`: an empty slot).
#[derive(Debug, Clone, Copy)]
struct BlockSlot {
    key: i64,
    index: u32,
}

impl BlockSlot {
    const EMPTY: BlockSlot = BlockSlot { key: 0, index: u32::MAX };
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

/// The block of a cell (`>>` rounds towards minus infinity: every cell is in exactly one).
fn block_of(ix: i64, iy: i64) -> (i64, i64) {
    (ix >> BLOCK_SHIFT, iy >> BLOCK_SHIFT)
}

/// A cell's place in its block, row by row: the cells of one `ix` are consecutive.
fn cell_in_block(ix: i64, iy: i64) -> usize {
    (((ix & (BLOCK - 1)) * BLOCK) | (iy & (BLOCK - 1))) as usize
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

    /// The slot of block `key` in a table of `mask + 1` slots: its own, or the empty one where
    /// it would go.
    fn slot_for(blocks: &[BlockSlot], key: i64, mask: usize) -> usize {
        let mut slot = slot_of(key, mask);
        while blocks[slot].index != u32::MAX && blocks[slot].key != key {
            slot = (slot + 1) & mask;
        }
        slot
    }

    /// Groups the entries made by block and cell, a counting sort through the block table, and
    /// leaves the table and the runs of each block's cells: the blocks in the order first met,
    /// each cell's entries in the order made (so the same items give the same grid). Without a
    /// table (no entries, or more than a `u32` counts) the entries stay as made, and queries
    /// scan them.
    fn group_by_cell(&mut self) {
        self.blocks.clear();
        self.runs.clear();
        self.place.clear();
        let n = self.made.len();
        if n == 0 || u32::try_from(n).is_err() || u32::try_from(n.saturating_mul(RUN)).is_err() {
            std::mem::swap(&mut self.entries, &mut self.made);
            return;
        }
        let mask = (2 * n).next_power_of_two() - 1;
        self.blocks.resize(mask + 1, BlockSlot::EMPTY);
        // Each entry's run (its block met first gets the next runs), and each run's count in
        // the offset after its own.
        for &(key, _) in &self.made {
            let (ix, iy) = cell_of_key(key);
            let (bx, by) = block_of(ix, iy);
            let block = cell_key(bx, by);
            let slot = Self::slot_for(&self.blocks, block, mask);
            if self.blocks[slot].index == u32::MAX {
                self.blocks[slot] = BlockSlot { key: block, index: (self.runs.len() / RUN) as u32 };
                self.runs.resize(self.runs.len() + RUN, 0);
            }
            let run = self.blocks[slot].index as usize * RUN + cell_in_block(ix, iy);
            self.runs[run + 1] += 1;
            self.place.push(run as u32);
        }
        // Counts to offsets, block after block: a block's first offset is where the previous
        // block's last cell ends.
        let mut at = 0;
        for block in self.runs.chunks_exact_mut(RUN) {
            block[0] = at;
            for offset in &mut block[1..] {
                at += *offset;
                *offset = at;
            }
        }
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.runs);
        self.entries.clear();
        self.entries.resize(n, (0, 0));
        for (&e, &run) in self.made.iter().zip(&self.place) {
            let next = &mut self.cursor[run as usize];
            self.entries[*next as usize] = e;
            *next += 1;
        }
    }

    /// The runs of block `key` (none where it holds no item).
    fn block_runs(&self, key: i64) -> Option<&[u32]> {
        let mask = self.blocks.len() - 1;
        let mut slot = slot_of(key, mask);
        loop {
            let b = self.blocks[slot];
            if b.index == u32::MAX {
                return None;
            }
            if b.key == key {
                let first = b.index as usize * RUN;
                return Some(&self.runs[first..first + RUN]);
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
        out.clear();
        if self.entries.is_empty() {
            // No item in any cell (a scene without obstacles): only the large ones.
            out.extend_from_slice(&self.large);
            out.sort_unstable();
            out.dedup();
            return;
        }
        let (x0, y0) = self.cell_of(center - Vec2::splat(radius_m));
        let (x1, y1) = self.cell_of(center + Vec2::splat(radius_m));
        out.extend_from_slice(&self.large);
        let cells = (x1 - x0 + 1).saturating_mul(y1 - y0 + 1);
        if cells > self.entries.len() as i64 || self.blocks.is_empty() {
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
            // Each block of the box looked up in the table, then its cells within the box: for
            // each `ix`, the cells `y0..=y1` there are one run of entries.
            let ((bx0, by0), (bx1, by1)) = (block_of(x0, y0), block_of(x1, y1));
            for bx in bx0..=bx1 {
                for by in by0..=by1 {
                    let Some(runs) = self.block_runs(cell_key(bx, by)) else { continue };
                    let (ox, oy) = (bx * BLOCK, by * BLOCK);
                    let (cy0, cy1) = ((y0 - oy).max(0), (y1 - oy).min(BLOCK - 1));
                    for cx in (x0 - ox).max(0)..=(x1 - ox).min(BLOCK - 1) {
                        let (first, last) = (cell_in_block(cx, cy0), cell_in_block(cx, cy1));
                        let run = &self.entries[runs[first] as usize..runs[last + 1] as usize];
                        out.extend(run.iter().map(|e| e.1));
                    }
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
