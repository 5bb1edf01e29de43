//! Unions of arcs of directions on the circle, keeping track of which inputs form each union.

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
    const EPS: f64 = 1e-12;
    let mut items: Vec<ArcInterval> = arcs
        .iter()
        .enumerate()
        .map(|(i, &(s, w))| ArcInterval {
            start_rad: s.rem_euclid(TAU),
            width_rad: w.clamp(0.0, TAU),
            members: vec![i],
        })
        .collect();
    items.sort_by(|a, b| a.start_rad.total_cmp(&b.start_rad).then(a.members.cmp(&b.members)));
    let mut merged: Vec<ArcInterval> = Vec::new();
    for it in items {
        if let Some(last) = merged.last_mut() {
            let end = last.start_rad + last.width_rad;
            if it.start_rad <= end + EPS {
                let new_end = end.max(it.start_rad + it.width_rad);
                last.width_rad = (new_end - last.start_rad).min(TAU);
                last.members.extend(it.members);
                continue;
            }
        }
        merged.push(it);
    }
    // The last arc may run past 2π into the first ones.
    while merged.len() > 1 {
        let last = &merged[merged.len() - 1];
        let end = last.start_rad + last.width_rad - TAU;
        if merged[0].start_rad > end + EPS {
            break;
        }
        let first = merged.remove(0);
        let last = merged.last_mut().expect("more than one arc");
        let new_end = (last.start_rad + last.width_rad).max(first.start_rad + first.width_rad + TAU);
        last.width_rad = (new_end - last.start_rad).min(TAU);
        last.members.extend(first.members);
    }
    for m in &mut merged {
        m.members.sort_unstable();
        if m.width_rad >= TAU - EPS {
            m.width_rad = TAU;
        }
    }
    merged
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
