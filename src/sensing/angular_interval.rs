//! Unions of arcs of directions on the circle, keeping track of which inputs form each union.

use crate::geometry::rem_euclid_tau;
use crate::scratch::ScratchVec;
use std::f64::consts::TAU;

/// An arc of directions `[start, start + width]`, with the inputs it was merged from.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcInterval {
    /// First direction, in [0, 2π).
    pub start_rad: f64,
    /// Angular width, at most 2π (2π: every direction).
    pub width_rad: f64,
    /// Indices of the input arcs merged into this one, ascending.
    pub members: Vec<usize>,
}

/// Merges arcs `(start, width)` that overlap or touch into disjoint arcs, sorted by start.
pub fn merge_circular(arcs: &[(f64, f64)]) -> Vec<ArcInterval> {
    let mut merged = ScratchVec::new();
    let mut members = ScratchVec::new();
    merge_circular_into(arcs, &mut merged, &mut members);
    merged
        .iter()
        .map(|m| ArcInterval {
            start_rad: m.start_rad,
            width_rad: m.width_rad,
            members: members[m.members.0 as usize..m.members.1 as usize].to_vec(),
        })
        .collect()
}

/// One arc of [`merge_circular_into`]: its members are `members[from..to]` of that call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergedArc {
    /// First direction, in [0, 2π).
    pub start_rad: f64,
    /// Angular width, at most 2π (2π: every direction).
    pub width_rad: f64,
    /// `(from, to)`: where the arc's input indices (ascending) are in the members list.
    pub members: (u32, u32),
}

crate::scratch::pooled!(MergedArc);

/// How far apart two arcs may be and still merge, and how far short of 2π a merged arc may
/// fall and still be every direction.
const MERGE_EPS_RAD: f64 = 1e-12;

/// The one arc [`merge_circular_into`] makes of a single `(start, width)`: its start in
/// `[0, 2π)`, its width in `[0, 2π]`, a width within [`MERGE_EPS_RAD`] of 2π made 2π, member 0.
pub(super) fn merge_one((start_rad, width_rad): (f64, f64)) -> MergedArc {
    let width_rad = width_rad.clamp(0.0, TAU);
    let width_rad = if width_rad >= TAU - MERGE_EPS_RAD { TAU } else { width_rad };
    MergedArc { start_rad: rem_euclid_tau(start_rad), width_rad, members: (0, 1) }
}

/// As [`merge_circular`], into reused lists (both cleared first): `merged` gets the arcs, and
/// `members` the indices of the inputs of each arc, ascending, at the arc's `members` range.
///
/// The arcs are sorted by (start, index) and swept once, merging each into the one before
/// where it starts within [`MERGE_EPS_RAD`] of that one's end; then the first arcs are merged into the
/// last while the last runs past 2π into them.
pub fn merge_circular_into(arcs: &[(f64, f64)], merged: &mut Vec<MergedArc>, members: &mut Vec<usize>) {
    merged.clear();
    members.clear();
    let n = arcs.len();
    if let [arc] = arcs {
        merged.push(merge_one(*arc));
        members.push(0);
        return;
    }
    let item = |i: usize| (rem_euclid_tau(arcs[i].0), arcs[i].1.clamp(0.0, TAU));
    // The inputs by (start, index): the order of the sweep.
    let mut sweep: ScratchVec<usize> = ScratchVec::from_iter_in(0..n);
    let starts: ScratchVec<f64> = ScratchVec::from_iter_in((0..n).map(|i| item(i).0));
    sweep.sort_unstable_by(|&a, &b| starts[a].total_cmp(&starts[b]).then(a.cmp(&b)));
    for (k, &i) in sweep.iter().enumerate() {
        let (start, width) = item(i);
        if let Some(last) = merged.last_mut() {
            let end = last.start_rad + last.width_rad;
            if start <= end + MERGE_EPS_RAD {
                let new_end = end.max(start + width);
                last.width_rad = (new_end - last.start_rad).min(TAU);
                last.members.1 = k as u32 + 1;
                continue;
            }
        }
        merged.push(MergedArc { start_rad: start, width_rad: width, members: (k as u32, k as u32 + 1) });
    }
    // The last arc may run past 2π into the first ones: those (a prefix of the sweep) join it.
    let mut absorbed = 0;
    while merged.len() - absorbed > 1 {
        let last = merged[merged.len() - 1];
        let end = last.start_rad + last.width_rad - TAU;
        let first = merged[absorbed];
        if first.start_rad > end + MERGE_EPS_RAD {
            break;
        }
        let new_end = (last.start_rad + last.width_rad).max(first.start_rad + first.width_rad + TAU);
        let tail = merged.len() - 1;
        merged[tail].width_rad = (new_end - last.start_rad).min(TAU);
        absorbed += 1;
    }
    // Each arc's members, ascending: the sweep's runs, the last one with the absorbed prefix.
    let wrapped = if absorbed > 0 { merged[absorbed - 1].members.1 as usize } else { 0 };
    merged.drain(..absorbed);
    let count = merged.len();
    for (g, m) in merged.iter_mut().enumerate() {
        let from = members.len();
        members.extend_from_slice(&sweep[m.members.0 as usize..m.members.1 as usize]);
        if g + 1 == count {
            members.extend_from_slice(&sweep[..wrapped]);
        }
        members[from..].sort_unstable();
        m.members = (from as u32, members.len() as u32);
        if m.width_rad >= TAU - MERGE_EPS_RAD {
            m.width_rad = TAU;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_arcs_merge_across_zero() {
        let m = merge_circular(&[(TAU - 0.2, 0.3), (0.05, 0.2), (2.0, 0.5)]);
        assert_eq!(m.len(), 2, "two groups: {m:?}");
        let wrap = m.iter().find(|a| a.members == vec![0, 1]).expect("the wrapped pair");
        assert!((wrap.start_rad - (TAU - 0.2)).abs() < 1e-12 && (wrap.width_rad - 0.45).abs() < 1e-12, "{wrap:?}");
    }

    #[test]
    fn arcs_covering_the_circle_become_full() {
        let m = merge_circular(&[(0.0, 2.5), (2.0, 2.5), (4.0, 2.5)]);
        assert_eq!(m.len(), 1, "one group");
        assert_eq!(m[0].width_rad, TAU, "every direction");
    }
}
