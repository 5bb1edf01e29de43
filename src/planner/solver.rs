//! The exact BDMP solver (44)-(50) and Theorem 4: enumerate every point that can be the
//! minimiser of the convex objective over a piece of Ωfea cut by the bands, and take the least
//! J among the feasible ones, with the set order avoid, then safe, then the braking emergency.
//! [`solve`] tests the candidates in order of J and stops where the answer is certain;
//! [`solve_by_full_enumeration`] tests them all (the reference it equals).

use super::circle_stationary::circle_stationary_points_within;
use super::constraint::{circle_crossings, FeasibleSet};
use super::decision_line::DecisionLine;
use super::objective::Objective;
use super::obstacle_constraint::ObstacleConstraint;
use crate::scratch::ScratchVec;
use crate::Vec2;
use serde::{Deserialize, Serialize};

/// Which set the decision point came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DecisionSet {
    /// `Ū_avoid ∩ Ωfea`: clear of every dangerous region.
    Avoid,
    /// `Ū_safe ∩ Ωfea`: inside some band, but within its safe part Ψ.
    Safe,
    /// Neither was possible: full braking along v.
    Emergency,
}

/// The full enumeration's answer ([`solve_by_full_enumeration`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The decision point `(x, y)`.
    pub point: Vec2,
    /// Where it came from.
    pub set: DecisionSet,
    /// J at the point.
    pub cost: f64,
    /// Every enumerated candidate inside Ωfea, with the best set it belongs to (`None`: neither).
    pub candidates: Vec<(Vec2, Option<DecisionSet>)>,
}

/// Weighted projection of the objective's target on a line: the line's minimiser of J.
fn project_on_line(objective: &Objective, line: &DecisionLine) -> Vec2 {
    let winv = Vec2::new(line.normal.x / objective.weight_x, line.normal.y / objective.weight_y);
    let denom = line.normal.dot(winv);
    objective.target + winv * ((line.offset - line.normal.dot(objective.target)) / denom)
}

fn line_crossing(l1: &DecisionLine, l2: &DecisionLine) -> Option<Vec2> {
    let det = l1.normal.perp_dot(l2.normal);
    if det.abs() < 1e-14 {
        return None;
    }
    let x = (l1.offset * l2.normal.y - l2.offset * l1.normal.y) / det;
    let y = (l1.normal.x * l2.offset - l2.normal.x * l1.offset) / det;
    Some(Vec2::new(x, y))
}

/// The stationary points of J on the speed circle `|p - centre| = radius`: shift the frame to
/// the circle's centre, where [`circle_stationary_points_within`] applies to the shifted target.
fn speed_circle_stationary_points(
    objective: &Objective,
    centre: Vec2,
    radius: f64,
    near: Option<Near>,
    out: &mut Vec<Vec2>,
) {
    let shifted = Objective { target: objective.target - centre, ..*objective };
    out.extend(circle_stationary_points_within(&shifted, radius, near.map(|n| n.delta)).iter().map(|&q| q + centre));
}

/// The crossings of a line with the circle `|p - centre| = radius`.
fn line_shifted_circle_crossings(line: &DecisionLine, centre: Vec2, radius: f64, out: &mut Vec<Vec2>) {
    let shifted = DecisionLine { normal: line.normal, offset: line.offset - line.normal.dot(centre) };
    let start = out.len();
    line_circle_crossings(&shifted, radius, out);
    for q in &mut out[start..] {
        *q += centre;
    }
}

fn line_circle_crossings(line: &DecisionLine, radius: f64, out: &mut Vec<Vec2>) {
    let foot = line.normal * line.offset;
    let mut h2 = radius * radius - line.offset * line.offset;
    if h2 < 0.0 {
        // A line tangent to the circle up to rounding still touches it.
        if h2 < -1e-12 * radius * radius {
            return;
        }
        h2 = 0.0;
    }
    let along = Vec2::new(-line.normal.y, line.normal.x) * h2.sqrt();
    out.push(foot + along);
    out.push(foot - along);
}

/// `a` beats `b`: lower J, or equal J within a relative 1e-9 and smaller y (turn right).
pub(super) fn better(a: (f64, Vec2), b: (f64, Vec2)) -> bool {
    let tol = 1e-9 * a.0.abs().max(b.0.abs()) + 1e-18;
    if (a.0 - b.0).abs() <= tol {
        a.1.y < b.1.y
    } else {
        a.0 < b.0
    }
}

/// The lines [`enumerate`] crosses: the paper's cap, then each constraint's boundary lines, those
/// that miss the constraint disc left out (they hold no feasible candidate).
fn boundary_lines(omega: &FeasibleSet, constraints: &[ObstacleConstraint]) -> ScratchVec<DecisionLine> {
    let r = omega.radius;
    let mut lines: ScratchVec<DecisionLine> = ScratchVec::new();
    if let Some(cap_x) = omega.speed_cap_x() {
        lines.push(DecisionLine { normal: Vec2::X, offset: cap_x });
    }
    for c in constraints {
        c.boundary_lines(&mut lines);
    }
    lines.retain(|l| l.offset.abs() <= r * (1.0 + 1e-9));
    lines
}

/// J at or below which [`enumerate_near`] lists a candidate.
const LISTED_COST: f64 = 2.5e-18;
/// J above which every candidate [`enumerate_near`] leaves out lies (none may lie between).
const OMITTED_COST: f64 = 1e-17;
/// Two lines cross at `|det|` below this: their crossing's error, growing as `1 / |det|`, is
/// not bounded by the distance from the lines ([`enumerate_near`] computes it).
const NEAR_PARALLEL_DET: f64 = 1e-3;

/// The curves within `delta` of J's unconstrained minimiser `target` (see [`near_target`]).
#[derive(Debug, Clone, Copy)]
struct Near {
    target: Vec2,
    delta: f64,
}

impl Near {
    fn line(&self, l: &DecisionLine) -> bool {
        (l.normal.dot(self.target) - l.offset).abs() <= self.delta * l.normal.length()
    }

    fn circle(&self, centre: Vec2, radius: f64) -> bool {
        ((self.target - centre).length() - radius).abs() <= self.delta
    }
}

/// Where J's unconstrained minimiser, the objective's target `t`, is in Ωfea and in `Ū_avoid`,
/// the neighbourhood of it that holds the answer ([`enumerate_near`]): `δ = 10⁻⁶ r`, where
/// `w (δ / 2)² > 10⁻¹⁷` for `w = min(wx, wy)` (else `None`).
fn near_target(objective: &Objective, omega: &FeasibleSet, constraints: &[ObstacleConstraint]) -> Option<Near> {
    let t = objective.target;
    let w = objective.weight_x.min(objective.weight_y);
    let delta = 1e-6 * omega.radius;
    (t.is_finite()
        && omega.contains(t)
        && constraints.iter().all(|c| c.allows_avoid(t))
        && w.is_finite()
        && w * (0.5 * delta) * (0.5 * delta) > OMITTED_COST)
        .then_some(Near { target: t, delta })
}

/// The candidates of [`enumerate`] with J at most [`LISTED_COST`], in its order, computed from
/// the curves near the target alone; `None` where some candidate might have J between
/// [`LISTED_COST`] and [`OMITTED_COST`].
///
/// Why every candidate left out has J above [`OMITTED_COST`]. `J(q) ≥ w |q - t|²`, so a
/// candidate farther than `δ / 2` from the target has `J > w (δ / 2)² > 10⁻¹⁷`. Every candidate
/// but the target lies on boundary curves of the pieces of Ωfea: J's stationary points on the
/// constraint circle and full braking `(-r, 0)` on that circle, the speed circle's stationary
/// points on it, each line's projection of the target on the line, the crossings of a line or a
/// circle with another on both; the cone apices and Ψ's braking points are points of their own.
/// Computed, each lies within a few rounding errors of its curves (the stationary points solve
/// the secular equation to machine precision; every kept candidate is in Ωfea, within about r
/// of the origin, as is the target and every line's offset), far below `δ / 2`, except the
/// crossing of two nearly parallel lines, whose error grows as `1 / |det|` (for `|det|` at
/// least [`NEAR_PARALLEL_DET`] it is under `10⁻⁹ r`). Here every candidate on a curve within δ
/// of the target, every crossing of nearly parallel lines and every separate point is computed
/// as [`enumerate`] computes it and tested by its own J (of J's stationary points on a circle
/// within δ, its minimiser there alone: every other lies more than `2δ` from the target,
/// [`circle_stationary_points_within`]); a candidate only on curves farther than δ lies farther
/// than `δ / 2` from the target. So those left out have J above
/// [`OMITTED_COST`], and those listed come first in order of (J, y, index), in the same
/// order.
fn enumerate_near(
    objective: &Objective,
    omega: &FeasibleSet,
    constraints: &[ObstacleConstraint],
    near: Near,
) -> Option<ScratchVec<Vec2>> {
    let mut points = enumerate_in(objective, omega, constraints, Some(near));
    let mut gap = false;
    points.retain(|&p| {
        let j = objective.eval(p);
        gap |= j > LISTED_COST && j <= OMITTED_COST;
        j <= LISTED_COST
    });
    (!gap).then_some(points)
}

/// Every point that can be the minimiser of J over a piece of Ωfea cut by the constraints'
/// boundary lines (see [`solve`]), in the enumeration's fixed order, kept where finite and
/// inside Ωfea.
fn enumerate(objective: &Objective, omega: &FeasibleSet, constraints: &[ObstacleConstraint]) -> ScratchVec<Vec2> {
    enumerate_in(objective, omega, constraints, None)
}

/// [`enumerate`], or with `near` the candidates it computes on the curves near the target, the
/// crossings of nearly parallel lines, and the separate points ([`enumerate_near`]), each
/// computed as [`enumerate`] does, in its order.
fn enumerate_in(
    objective: &Objective,
    omega: &FeasibleSet,
    constraints: &[ObstacleConstraint],
    near: Option<Near>,
) -> ScratchVec<Vec2> {
    let r = omega.radius;
    let lines = boundary_lines(omega, constraints);
    let on_circle = near.is_none_or(|n| n.circle(Vec2::ZERO, r));
    // Which lines are near the target, each asked once (the pairs below ask of each line again).
    let near_lines: ScratchVec<bool> = near.map(|n| lines.iter().map(|l| n.line(l)).collect()).unwrap_or_default();
    let on_line = |i: usize| near.is_none() || near_lines[i];

    // Room for every candidate (at most 10 stationary points per circle, 2 boundary points
    // per constraint), so that the buffer is one a list as long left, not one grown here.
    let l = lines.len();
    let mut points = ScratchVec::with_capacity(34 + 5 * l + l * l.saturating_sub(1) / 2 + 2 * constraints.len());
    points.push(objective.target);
    if on_circle {
        points.extend(circle_stationary_points_within(objective, r, near.map(|n| n.delta)).iter().copied());
    }
    for (i, l) in lines.iter().enumerate() {
        let on_l = on_line(i);
        if on_l {
            points.push(project_on_line(objective, l));
        }
        if on_l || on_circle {
            line_circle_crossings(l, r, &mut points);
        }
        for (k, m) in lines.iter().enumerate().skip(i + 1) {
            let needed = on_l || on_line(k) || l.normal.perp_dot(m.normal).abs() < NEAR_PARALLEL_DET;
            if let Some(p) = needed.then(|| line_crossing(l, m)).flatten() {
                points.push(p);
            }
        }
    }
    for c in constraints {
        c.boundary_points(&mut points);
    }
    // The speed circle is |Vr - Vmax| from the origin: farther than T1 amax (the robot is more
    // than a period of acceleration below Vmax), none of its points is in the constraint disc
    // and the disc holds the whole circle, so there is nothing to add.
    let speed_circle = omega.speed_disc().filter(|(c, radius)| (radius + c.x).abs() <= r * (1.0 + 1e-9));
    if let Some((centre, speed_radius)) = speed_circle {
        let on_speed = near.is_none_or(|n| n.circle(centre, speed_radius));
        if on_speed {
            speed_circle_stationary_points(objective, centre, speed_radius, near, &mut points);
        }
        for (i, l) in lines.iter().enumerate() {
            if on_speed || on_line(i) {
                line_shifted_circle_crossings(l, centre, speed_radius, &mut points);
            }
        }
        if on_circle || on_speed {
            points.extend(circle_crossings(r, -centre.x, speed_radius).iter().copied());
        }
        points.push(Vec2::new(-r, 0.0));
    }
    points.retain(|p| p.is_finite() && omega.contains(*p));
    points
}

/// The class of `p` by the paper's constraints: `Ū_avoid`, else `Ū_safe`, else neither.
pub fn classify(constraints: &[ObstacleConstraint], p: Vec2) -> Option<DecisionSet> {
    if constraints.iter().all(|c| c.allows_avoid(p)) {
        Some(DecisionSet::Avoid)
    } else if constraints.iter().all(|c| c.allows_safe(p)) {
        Some(DecisionSet::Safe)
    } else {
        None
    }
}

/// Solves BDMP by the full enumeration: every candidate classified, the least J of
/// `Ū_avoid ∩ Ωfea`, else of `Ū_safe ∩ Ωfea`, else the `emergency` point, each by one scan in
/// enumeration order with [`better`]. The reference [`solve`] is checked against (and the
/// decision record's list of candidates with their sets).
pub fn solve_by_full_enumeration(
    objective: &Objective,
    omega: &FeasibleSet,
    constraints: &[ObstacleConstraint],
    emergency: Vec2,
) -> Solution {
    let mut best_avoid: Option<(f64, Vec2)> = None;
    let mut best_safe: Option<(f64, Vec2)> = None;
    let mut candidates = Vec::new();
    for &p in enumerate(objective, omega, constraints).iter() {
        let j = objective.eval(p);
        let class = classify(constraints, p);
        let slot = match class {
            Some(DecisionSet::Avoid) => Some(&mut best_avoid),
            Some(DecisionSet::Safe) => Some(&mut best_safe),
            _ => None,
        };
        if let Some(best) = slot {
            if best.is_none_or(|b| better((j, p), b)) {
                *best = Some((j, p));
            }
        }
        candidates.push((p, class));
    }
    let (set, (cost, point)) = match (best_avoid, best_safe) {
        (Some(b), _) => (DecisionSet::Avoid, b),
        (None, Some(b)) => (DecisionSet::Safe, b),
        (None, None) => (DecisionSet::Emergency, (objective.eval(emergency), emergency)),
    };
    Solution { point, set, cost, candidates }
}

/// What is known of a candidate's class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Known {
    Nothing,
    Avoid,
    NotAvoid,
    Safe,
    Neither,
}

/// The candidates of one step in enumeration order, their J, and their classes, each computed
/// when first asked for (the test against every constraint, Ψ's mutual braking included, is
/// most of a step's cost).
#[derive(Debug, Clone)]
pub struct Candidates<'a> {
    points: ScratchVec<Vec2>,
    costs: ScratchVec<f64>,
    known: ScratchVec<Known>,
    /// The indices in order of (J, y, index), computed only when a visit in order of cost asks
    /// for it ([`Candidates::order`]): the solver's choice from `Ū_avoid` usually needs none
    /// ([`Candidates::sole_best_avoid`]).
    order: Option<ScratchVec<u32>>,
    constraints: &'a [ObstacleConstraint],
    /// While only the candidates near the target are listed ([`enumerate_near`]): what the
    /// enumeration of the rest needs, run when they are asked for ([`Candidates::complete`]).
    partial: Option<(Objective, FeasibleSet)>,
    /// Where the solver chose from `Ū_avoid`: the candidates its visit admitted, the least J of
    /// `Ū_avoid` and those within its tie window, in enumeration order ([`Candidates::best`]).
    avoid_ties: Option<ScratchVec<usize>>,
    /// Where there are at least [`MANY_CANDIDATES`], the candidate whose class was computed last
    /// (`u32::MAX`: none): a candidate at the same point, bit for bit (the enumeration lists a
    /// point once per pair of lines crossing there, and many lines cross at one point where
    /// the other robots move with this one), has the same class.
    recent: u32,
    /// Where the order grouped the candidates by point ([`cost_order_by_point`]): in place of
    /// `recent`, the copy asked for last of each group (the copies of a point are apart in
    /// enumeration order, and in the order where the signs of the point's zeros differ).
    copies: Option<Copies>,
}

/// From this many candidates on, the last class computed (and the guard's last answer) is kept
/// for a candidate at the same point.
pub(super) const MANY_CANDIDATES: usize = 64;

/// Whether two points are the same, bit for bit.
pub(super) fn same_point(a: Vec2, b: Vec2) -> bool {
    a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits()
}

crate::scratch::pooled!(Known, DecisionLine);

/// The integer that orders `x` as [`f64::total_cmp`] does (the same transformation of the bits).
fn total_order_key(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ ((((bits >> 63) as u64) >> 1) as i64)
}

/// `J` within the tie tolerance of [`better`], widened twice over so that rounding in the
/// comparison can never leave out a candidate the scan could keep (see [`Candidates::best`]).
fn within_tie_window(top: f64, j: f64) -> bool {
    j - top <= 2.0 * (1e-9 * top.abs().max(j.abs()) + 1e-18)
}

/// The indices of the candidates in order of (J, y, index), J and y each as
/// [`f64::total_cmp`] orders them.
///
/// J by its key as an integer (made unsigned keeping its order): the keys' low bits, as many
/// as an index needs, are replaced by the index, so that one sort of plain integers puts the
/// candidates in order of the keys' high bits and then of index. Each run of equal high bits
/// (J equal, or in one aligned block of `2^b` units in its last place, `2^b` the least power
/// of two above the number of candidates) is then put in order of the whole (J, y, index). Runs of unequal high bits are already in order of J, so the whole list is.
/// From [`MANY_COPIES`] candidates on, where copies of a point are many, it orders the
/// distinct points instead ([`cost_order_by_point`]): the same order, and with it `copies`,
/// the candidates grouped by their point.
fn cost_order(costs: &[f64], points: &[Vec2], copies: &mut Option<Copies>) -> ScratchVec<u32> {
    if costs.len() >= MANY_COPIES {
        let (order, found) = cost_order_by_point(costs, points);
        *copies = found;
        order
    } else {
        cost_order_sorted(costs, points)
    }
}

/// The candidates grouped by their point and J, bit for bit ([`cost_order_by_point`]): copies
/// of a point have the same class (a function of the point), so what is known of one is known
/// of every copy ([`Candidates::recall`]).
#[derive(Debug, Clone)]
struct Copies {
    /// Each candidate's group.
    group: ScratchVec<u32>,
    /// Each group's candidate whose class was asked for last (`u32::MAX`: none yet).
    latest: ScratchVec<u32>,
}

/// [`cost_order`] by one sort of every candidate.
fn cost_order_sorted(costs: &[f64], points: &[Vec2]) -> ScratchVec<u32> {
    let n = costs.len();
    let low = u64::MAX >> (u64::BITS - (usize::BITS - n.leading_zeros()).max(1));
    let key = |i: usize| total_order_key(costs[i]) as u64 ^ (1 << 63);
    let mut packed: ScratchVec<u64> = (0..n).map(|i| (key(i) & !low) | i as u64).collect();
    packed.sort_unstable();
    let order: ScratchVec<u32> = packed.iter().map(|&p| (p & low) as u32).collect();
    // Runs of equal high bits are rare (each candidate's own key is usually alone): one pass
    // finds the first pair, and the runs are put in order from there.
    match packed.windows(2).position(|w| (w[0] ^ w[1]) & !low == 0) {
        None => order,
        Some(first) => order_runs(order, &packed, first, low, |i| (key(i), total_order_key(points[i].y), i)),
    }
}

/// From this many candidates on, [`cost_order`] looks for copies of a point: the candidates of
/// a robot among 32 others that do not move with it are about 120, and hardly a copy among them.
const MANY_COPIES: usize = 256;

/// [`cost_order_by_point`] goes on past this many candidates only where at least an eighth of
/// them were copies of an earlier one (else one sort of them all is the cheaper).
const COPIES_PROBE: usize = 256;

/// Groups of equal (J, y) up to this many are merged by index, more are sorted
/// ([`cost_order_by_point`]; where many lines cross at one point, the groups of equal (J, y)
/// are that point with the signs of its zeros: a few).
const MERGED_GROUPS: usize = 4;

/// A hash of a candidate's point and J, bit for bit ([`cost_order_by_point`]).
fn point_hash(x: u64, y: u64, j: u64) -> u64 {
    let h = x.wrapping_mul(0x9e37_79b9_7f4a_7c15)
        ^ y.rotate_left(29).wrapping_mul(0xc2b2_ae3d_27d4_eb4f)
        ^ j.rotate_left(47);
    (h ^ (h >> 29)).wrapping_mul(0x1656_67b1_9e37_79f9)
}

/// An entry of [`cost_order_by_point`]'s working list: a type of its own, so that its buffer
/// sits in a pool of its own and the lists of `u32` the rest of a period takes are not
/// searched past it.
#[derive(Debug, Clone, Copy)]
struct Slot(u32);

crate::scratch::pooled!(Slot);

/// [`cost_order`] through the distinct candidates: where many lines cross at one point the
/// enumeration lists that point once per pair (a thousand copies among two thousand
/// candidates, where 32 robots move with this one), and sorting the copies costs more than the
/// rest of the choice.
///
/// The candidates are grouped by their point and J, bit for bit (an open-addressing table),
/// each group's indices chained in enumeration order; the groups are put in order of (J, y,
/// first index) by [`cost_order_sorted`] over one candidate of each, and each group's chain is
/// written out in turn. Why that is the order of (J, y, index): two candidates of unequal
/// (J, y) are in order of (J, y), as their groups are; two of equal (J, y) must be in order of
/// index. Within a group the chain is. Groups of equal (J, y) (points that differ in x only,
/// or in the sign of a zero x) are next to one another in the groups' order, and their
/// chains are merged by index (each chain is in order of index).
#[inline(never)]
fn cost_order_by_point(costs: &[f64], points: &[Vec2]) -> (ScratchVec<u32>, Option<Copies>) {
    const NONE: u32 = u32::MAX;
    let n = costs.len();
    if u32::try_from(n).map_or(true, |n| n == NONE) {
        return (cost_order_sorted(costs, points), None);
    }
    let bits = |i: usize| (points[i].x.to_bits(), points[i].y.to_bits(), costs[i].to_bits());
    let mask = (2 * n).next_power_of_two() - 1;
    // One list: the table (a group per slot), each group's first and last candidate, and each
    // candidate's next of its group.
    let mut work: ScratchVec<Slot> = ScratchVec::with_capacity(mask + 1 + 3 * n);
    work.resize(mask + 1 + 3 * n, Slot(NONE));
    let (table, rest) = work.split_at_mut(mask + 1);
    let (first, rest) = rest.split_at_mut(n);
    let (last, next) = rest.split_at_mut(n);
    let mut group: ScratchVec<u32> = ScratchVec::with_capacity(n);
    let mut count = 0;
    for i in 0..n {
        if i == COPIES_PROBE && 8 * (i - count) < i {
            return (cost_order_sorted(costs, points), None);
        }
        let b = bits(i);
        let mut slot = (point_hash(b.0, b.1, b.2) >> 32) as usize & mask;
        loop {
            let g = table[slot].0 as usize;
            if g == NONE as usize {
                table[slot] = Slot(count as u32);
                first[count] = Slot(i as u32);
                last[count] = Slot(i as u32);
                group.push(count as u32);
                count += 1;
                break;
            }
            if bits(first[g].0 as usize) == b {
                next[last[g].0 as usize] = Slot(i as u32);
                last[g] = Slot(i as u32);
                group.push(g as u32);
                break;
            }
            slot = (slot + 1) & mask;
        }
    }
    if count == n {
        return (cost_order_sorted(costs, points), None);
    }
    let at = |g: usize| first[g].0 as usize;
    let group_costs: ScratchVec<f64> = (0..count).map(|g| costs[at(g)]).collect();
    let group_points: ScratchVec<Vec2> = (0..count).map(|g| points[at(g)]).collect();
    // The groups' order, kept where their last candidates were (no longer needed).
    let groups = &mut last[..count];
    for (slot, &g) in groups.iter_mut().zip(cost_order_sorted(&group_costs, &group_points).iter()) {
        *slot = Slot(g);
    }
    let mut order: ScratchVec<u32> = ScratchVec::with_capacity(n);
    let key = |g: Slot| (costs[at(g.0 as usize)].to_bits(), points[at(g.0 as usize)].y.to_bits());
    let mut k = 0;
    while k < count {
        let same = key(groups[k]);
        let end = k + 1 + groups[k + 1..].iter().take_while(|&&g| key(g) == same).count();
        if end - k <= MERGED_GROUPS {
            // The chains merged by index: the least of their heads, in turn.
            let mut heads = [NONE; MERGED_GROUPS];
            for (head, &g) in heads.iter_mut().zip(&groups[k..end]) {
                *head = first[g.0 as usize].0;
            }
            loop {
                let least = heads.iter().copied().min().unwrap_or(NONE);
                let Some(h) = heads.iter().position(|&i| i == least).filter(|_| least != NONE) else { break };
                order.push(least);
                heads[h] = next[least as usize].0;
            }
        } else {
            let from = order.len();
            for &g in &groups[k..end] {
                let mut i = first[g.0 as usize].0;
                while i != NONE {
                    order.push(i);
                    i = next[i as usize].0;
                }
            }
            order[from..].sort_unstable();
        }
        k = end;
    }
    let mut latest = ScratchVec::new();
    latest.resize(count, NONE);
    (order, Some(Copies { group, latest }))
}

/// Runs longer than this are put in order through one integer per candidate ([`order_runs`]).
const LONG_RUN: usize = 16;

/// Puts each run of `order` whose `packed` keys share their high bits (above `low`) in order of
/// (J, y, index), from position `from` on.
///
/// Within a run the J keys differ only in their low bits (below `low`, as many as an index
/// needs), so one integer holds the whole order: those bits of J, then y's key (made unsigned
/// keeping its order), then the index, each in its own bits (an index needs at most 32 and the
/// three at most 128). Sorting those integers orders the run by (J, y, index), as sorting by
/// the three keys does for a short run. (Where many lines cross at one point a run holds
/// hundreds of candidates, whose y often differ only in the sign of zero.)
fn order_runs(
    mut order: ScratchVec<u32>,
    packed: &[u64],
    mut from: usize,
    low: u64,
    full: impl Fn(usize) -> (u64, i64, usize),
) -> ScratchVec<u32> {
    while from < packed.len() {
        let high = packed[from] & !low;
        let to = from + packed[from..].iter().take_while(|&&p| p & !low == high).count();
        if to - from > LONG_RUN {
            order_long_run(&mut order[from..to], low, &full);
        } else if to - from > 1 {
            order[from..to].sort_unstable_by_key(|&i| full(i as usize));
        }
        from = to;
    }
    order
}

/// Puts a long run (see [`order_runs`]) in order through one `u128` per candidate.
#[inline(never)]
fn order_long_run(run: &mut [u32], low: u64, full: &impl Fn(usize) -> (u64, i64, usize)) {
    let bits = u64::BITS - low.leading_zeros();
    let mut keys: ScratchVec<u128> = run
        .iter()
        .map(|&i| {
            let (j_key, y_key, i) = full(i as usize);
            let y_key = y_key as u64 ^ (1 << 63);
            (((j_key & low) as u128) << (64 + bits)) | ((y_key as u128) << bits) | i as u128
        })
        .collect();
    keys.sort_unstable();
    for (slot, &k) in run.iter_mut().zip(keys.iter()) {
        *slot = (k as u64 & low) as u32;
    }
}

impl<'a> Candidates<'a> {
    fn new(objective: &Objective, points: ScratchVec<Vec2>, constraints: &'a [ObstacleConstraint]) -> Self {
        let costs: ScratchVec<f64> = points.iter().map(|&p| objective.eval(p)).collect();
        let mut known = ScratchVec::new();
        known.resize(points.len(), Known::Nothing);
        Candidates {
            known,
            points,
            costs,
            order: None,
            constraints,
            partial: None,
            avoid_ties: None,
            recent: u32::MAX,
            copies: None,
        }
    }

    /// The indices in order of (J, y, index), put in order where they are not yet.
    #[inline]
    fn order(&mut self) -> &[u32] {
        let (costs, points, copies) = (&self.costs, &self.points, &mut self.copies);
        self.order.get_or_insert_with(|| cost_order(costs, points, copies))
    }

    /// Candidate `i`'s key in the order of (J, y, index).
    #[inline]
    fn order_key(&self, i: usize) -> (i64, i64, usize) {
        (total_order_key(self.costs[i]), total_order_key(self.points[i].y), i)
    }

    /// Lists every candidate where only those near the target were ([`enumerate_near`]); the
    /// indices change, the order of those listed does not.
    #[inline(never)]
    pub fn complete(&mut self) {
        if let Some((objective, omega)) = self.partial.take() {
            *self = Candidates::new(&objective, enumerate(&objective, &omega, self.constraints), self.constraints);
        }
    }

    /// Whether only the candidates near the target are listed ([`enumerate_near`]).
    pub fn is_partial(&self) -> bool {
        self.partial.is_some()
    }

    /// The `k`-th candidate in order of (J, y, index) (`None`: fewer than `k + 1`). The listed
    /// candidates near the target are the first in order of every candidate, so only a rank
    /// beyond them lists the rest.
    #[inline]
    pub fn nth_by_cost(&mut self, k: usize) -> Option<usize> {
        if k >= self.listed() {
            self.complete();
        }
        self.order().get(k).map(|&i| i as usize)
    }

    /// The `k`-th listed candidate in order of (J, y, index), the rest not listed if they are
    /// not ([`Candidates::nth_by_cost`] lists them).
    pub fn listed_by_cost(&mut self, k: usize) -> Option<usize> {
        self.order().get(k).map(|&i| i as usize)
    }

    /// How many candidates are listed (all of them, unless only those near the target are).
    pub fn listed(&self) -> usize {
        self.points.len()
    }

    /// How many candidates there are.
    pub fn len(&mut self) -> usize {
        self.complete();
        self.points.len()
    }

    /// Whether there are none.
    pub fn is_empty(&mut self) -> bool {
        self.len() == 0
    }

    /// Candidate `i`'s point (an index from [`Candidates::nth_by_cost`] or below
    /// [`Candidates::len`]).
    pub fn point(&self, i: usize) -> Vec2 {
        self.points[i]
    }

    /// Every candidate's point, in enumeration order.
    pub fn points(&mut self) -> &[Vec2] {
        self.complete();
        &self.points
    }

    /// Candidate `i`'s J.
    pub fn cost(&self, i: usize) -> f64 {
        self.costs[i]
    }

    /// Where there are many candidates, what is known of the class of the candidate asked for
    /// last among `i`'s copies where they are grouped, else of the candidate asked for last
    /// where it lies at `p` (bit for bit); `i` becomes the one asked for last.
    ///
    /// Of a group, that is all that is known: every call is followed by computing what the
    /// caller asks for and it does not give, so the candidate asked for last knows what the one
    /// before it knew and what has been computed since (by induction, what any copy knows).
    #[inline]
    fn recall(&mut self, i: usize, p: Vec2) -> Known {
        if self.points.len() < MANY_CANDIDATES {
            return Known::Nothing;
        }
        if let Some(c) = &mut self.copies {
            let last = std::mem::replace(&mut c.latest[c.group[i] as usize], i as u32);
            return self.known.get(last as usize).copied().unwrap_or(Known::Nothing);
        }
        let last = std::mem::replace(&mut self.recent, i as u32) as usize;
        match self.points.get(last) {
            Some(&q) if same_point(q, p) => self.known[last],
            _ => Known::Nothing,
        }
    }

    /// Whether candidate `i` is in `Ū_avoid` (the cheap half of its class).
    pub fn is_avoid(&mut self, i: usize) -> bool {
        if self.known[i] == Known::Nothing {
            let p = self.points[i];
            self.known[i] = match self.recall(i, p) {
                Known::Nothing => {
                    if self.constraints.iter().all(|c| c.allows_avoid(p)) {
                        Known::Avoid
                    } else {
                        Known::NotAvoid
                    }
                }
                known => known,
            };
        }
        self.known[i] == Known::Avoid
    }

    /// Candidate `i`'s class (as [`classify`]).
    pub fn class(&mut self, i: usize) -> Option<DecisionSet> {
        if self.is_avoid(i) {
            return Some(DecisionSet::Avoid);
        }
        if self.known[i] == Known::NotAvoid {
            let p = self.points[i];
            self.known[i] = match self.recall(i, p) {
                known @ (Known::Safe | Known::Neither) => known,
                _ => {
                    if self.constraints.iter().all(|c| c.allows_safe(p)) {
                        Known::Safe
                    } else {
                        Known::Neither
                    }
                }
            };
        }
        (self.known[i] == Known::Safe).then_some(DecisionSet::Safe)
    }

    /// Candidate `i`'s class where it is known already (`None`: not yet computed).
    pub fn known_class(&self, i: usize) -> Option<Option<DecisionSet>> {
        match self.known[i] {
            Known::Nothing | Known::NotAvoid => None,
            Known::Avoid => Some(Some(DecisionSet::Avoid)),
            Known::Safe => Some(Some(DecisionSet::Safe)),
            Known::Neither => Some(None),
        }
    }

    /// Every candidate with its class, in enumeration order.
    pub fn classified(&mut self) -> ScratchVec<(Vec2, Option<DecisionSet>)> {
        (0..self.len()).map(|i| (self.points[i], self.class(i))).collect()
    }

    /// The candidate a scan in enumeration order would keep among those `admits` (each taking
    /// the place of the one kept so far where [`better`]), found in order of cost: the
    /// candidates are visited by (J, y, index), `admits` is asked only of those visited, and
    /// the visit ends at the first candidate beyond the tie window of the last admitted one.
    ///
    /// Why this is the scan's answer. J ≥ 0 (its weights are not negative). Let `K` be the
    /// admitted candidates visited: the least-J admitted candidate and every admitted one
    /// reached from it through gaps of J within the window. Any admitted candidate `o` not in
    /// `K` has `J(o) - J(k) > 2 tol(k, o)` for every `k` in `K` (the window is checked against
    /// the largest J in `K`, and for J ≥ 0 the tolerance `1e-9 max(J(k), J(o)) + 1e-18` of the
    /// larger J bounds that of any smaller one), so `better(k, o)` holds and `better(o, k)` does
    /// not, with a margin of a whole tolerance over rounding. In the scan, once the first member
    /// of `K` (in enumeration order) is reached it takes the place of whatever was kept (an
    /// `o` or nothing), and from then on no `o` displaces a member of `K`; the members of `K`
    /// meet one another in enumeration order, as in the scan of `K` alone that this function
    /// runs last. So both scans end on the same candidate.
    ///
    /// Where only the candidates near the target are listed, the visit ends with them once one
    /// is admitted: each has J at most [`LISTED_COST`] and every other more than
    /// [`OMITTED_COST`], beyond the tie window of any listed one. Where none is admitted, the
    /// rest are listed and the visit starts again.
    pub fn best(&mut self, admits: impl FnMut(&mut Self, usize) -> bool) -> Option<usize> {
        self.best_among(admits).0
    }

    /// The candidates the solver's choice from `Ū_avoid` was made among (see
    /// [`Candidates::best`]: those its visit admitted), in enumeration order; `None` where it did
    /// not choose from `Ū_avoid`, or the candidates have been listed since.
    pub fn avoid_ties(&self) -> Option<&[usize]> {
        self.avoid_ties.as_ref().map(|t| &t[..])
    }

    /// Whether a guard `admits` leaves the solver's choice from `Ū_avoid` as it is: whether the
    /// guard's walk (`GuardView::filter`) would stop at its first candidate and pick it again.
    /// Asks `admits` of only some of the ties ([`Candidates::avoid_ties`]) where they lie within
    /// one tie window of their least J: the first of them in order of cost and each that the
    /// scan of the ties in enumeration order keeps at some step (it is the same answer as
    /// asking of every tie, and where many lines cross at one point the ties are hundreds of
    /// copies of it). Else it asks of every tie, and true means that all are admitted.
    ///
    /// Why the shortcut is sound. Let `M` be the ties, `K ⊆ M` the candidates the scan of `M`
    /// keeps at some step, and `A` the admitted. The guard's visit of `Ū_avoid ∩ A` in order of
    /// cost ([`Candidates::best`]) meets `M` in the same order and stops no later than the
    /// solver's visit (its last admitted J is never above the solver's, and the tie window
    /// only widens as that J grows), so its members are within `M ∩ A`. Once it admits one,
    /// its last admitted J is at least the least J of `M`, and every J of `M` within the window
    /// of that least J is within the window of any larger one (the difference is no larger,
    /// rounding being monotone, and the tolerance is the same, both taken at the larger J), so
    /// it reaches every member of `M`: its members are `M ∩ A ⊇ K`. A scan of any `S` with
    /// `K ⊆ S ⊆ M` ends where the scan of `M` does: a candidate of `M` not in `K` takes no
    /// one's place there, so leaving it out changes no step. And with the first of `M` in
    /// order of cost admitted, the walk stops there, refines nothing and adds no point.
    pub fn avoid_ties_stand(&self, mut admits: impl FnMut(usize) -> bool) -> bool {
        let Some(ties) = self.avoid_ties.as_ref() else { return false };
        if let [only] = ties[..] {
            return admits(only);
        }
        let least = ties.iter().map(|&i| self.costs[i]).fold(f64::INFINITY, f64::min);
        if ties.is_empty() || !ties.iter().all(|&i| within_tie_window(least, self.costs[i])) {
            return ties.iter().all(|&i| admits(i));
        }
        if !ties.iter().copied().min_by_key(|&i| self.order_key(i)).is_some_and(&mut admits) {
            return false;
        }
        let mut kept: Option<usize> = None;
        for &i in ties.iter() {
            if kept.is_none_or(|b| better((self.costs[i], self.points[i]), (self.costs[b], self.points[b]))) {
                if !admits(i) {
                    return false;
                }
                kept = Some(i);
            }
        }
        true
    }

    /// Sorts `members`, distinct candidates (many: where many lines cross at one point they are
    /// a thousand copies of it), into enumeration order through one bit per candidate.
    #[inline(never)]
    fn sort_many_into_enumeration_order(&self, members: &mut ScratchVec<usize>) {
        let mut words: ScratchVec<u64> = ScratchVec::with_capacity(self.points.len().div_ceil(64));
        words.resize(self.points.len().div_ceil(64), 0);
        for &i in members.iter() {
            words[i / 64] |= 1 << (i % 64);
        }
        let count = members.len();
        members.clear();
        for (w, &word) in words.iter().enumerate() {
            let mut rest = word;
            while rest != 0 {
                members.push(w * 64 + rest.trailing_zeros() as usize);
                rest &= rest - 1;
            }
        }
        debug_assert_eq!(members.len(), count, "the members are distinct");
    }

    /// [`Candidates::best_among`] for `Ū_avoid` without the order of cost, where its answer is
    /// one candidate alone or none: the candidates are classified in enumeration order (each
    /// but those after the first of `Ū_avoid` found so far in order of (J, y, index)), and the
    /// first of `Ū_avoid` in that order is the answer where no candidate after it in that order
    /// has J within its tie window; where none is in `Ū_avoid`, there is none. `None` (ask
    /// [`Candidates::best_among`]) where some candidate after it has, where only the
    /// candidates near the target are listed, or from [`MANY_COPIES`] candidates on (there the
    /// order through their distinct points is the cheaper).
    ///
    /// Why it is that visit's answer. The visit meets the candidates in order of (J, y, index)
    /// and admits first the first of `Ū_avoid` in that order, `a`, with J `m` (a candidate
    /// left unclassified here comes after a candidate of `Ū_avoid` in that order, so it is not
    /// `a`); it then meets the candidate next after `a`, if there is one, and stops there,
    /// since that candidate's J is not within the window of `m`. So it admits `a` alone and
    /// keeps it. Where no candidate is in `Ū_avoid` (then every one was classified), the visit
    /// admits none.
    fn sole_best_avoid(&mut self) -> Option<(Option<usize>, ScratchVec<usize>)> {
        let n = self.points.len();
        if self.is_partial() || n >= MANY_COPIES {
            return None;
        }
        let mut first: Option<usize> = None;
        for i in 0..n {
            // A candidate after the first found so far cannot be the first: its class is not
            // needed.
            if first.is_none_or(|b| self.order_key(i) < self.order_key(b)) && self.is_avoid(i) {
                first = Some(i);
            }
        }
        let mut members = ScratchVec::new();
        let Some(a) = first else { return Some((None, members)) };
        let (m, after) = (self.costs[a], self.order_key(a));
        if (0..n).any(|i| within_tie_window(m, self.costs[i]) && self.order_key(i) > after) {
            return None;
        }
        members.push(a);
        Some((Some(a), members))
    }

    /// [`Candidates::best`], and the admitted candidates it chose among, in enumeration order.
    fn best_among(&mut self, mut admits: impl FnMut(&mut Self, usize) -> bool) -> (Option<usize>, ScratchVec<usize>) {
        let mut members: ScratchVec<usize> = ScratchVec::new();
        let mut top: Option<f64> = None;
        let mut k = 0;
        loop {
            if k == self.listed() && self.is_partial() {
                if top.is_some() {
                    break;
                }
                self.complete();
                members.clear();
                k = 0;
            }
            let Some(i) = self.nth_by_cost(k) else { break };
            k += 1;
            let j = self.costs[i];
            if top.is_some_and(|t| !within_tie_window(t, j)) {
                break;
            }
            if admits(self, i) {
                members.push(i);
                top = Some(j);
            }
        }
        if members.len() < MANY_CANDIDATES {
            members.sort_unstable();
        } else {
            self.sort_many_into_enumeration_order(&mut members);
        }
        let mut kept: Option<usize> = None;
        for &i in members.iter() {
            if kept.is_none_or(|b| better((self.costs[i], self.points[i]), (self.costs[b], self.points[b]))) {
                kept = Some(i);
            }
        }
        (kept, members)
    }
}

/// The cost-ordered solver's answer: the decision, and the candidates it was chosen from.
#[derive(Debug, Clone)]
pub struct OrderedSolution<'a> {
    /// The decision point `(x, y)`.
    pub point: Vec2,
    /// Where it came from.
    pub set: DecisionSet,
    /// J at the point.
    pub cost: f64,
    /// The enumerated candidates inside Ωfea, classes known as far as the choice needed them
    /// (those beyond the target's neighbourhood listed when first asked for, [`solve`]).
    pub candidates: Candidates<'a>,
}

/// Solves BDMP exactly: the least-J point of `Ū_avoid ∩ Ωfea`, else of `Ū_safe ∩ Ωfea`, else
/// the `emergency` point.
///
/// Ωfea is the constraint circle cut by the paper's cap (29b), a line, or by the exact speed
/// disc. With the disc, its circle is one more boundary curve of every piece, so the
/// candidates also include J's stationary points on it, its crossings with every boundary
/// line, its (up to two) crossings with the constraint circle, and full braking `(-T1 amax, 0)`
/// (the one point left when Ωfea shrinks to it).
///
/// The candidates are tested in order of J ([`Candidates::best`]): the first in `Ū_avoid` and
/// its ties decide, and `Ū_safe` is tested only where no candidate is in `Ū_avoid`. Where the
/// target itself is in Ωfea and in `Ū_avoid`, only the candidates within the tie tolerance of
/// its J = 0 are listed ([`enumerate_near`]), and the rest only when asked for
/// ([`Candidates::complete`]). The answer is that of [`solve_by_full_enumeration`], bit for
/// bit.
pub fn solve<'a>(
    objective: &Objective,
    omega: &FeasibleSet,
    constraints: &'a [ObstacleConstraint],
    emergency: Vec2,
) -> OrderedSolution<'a> {
    let near =
        near_target(objective, omega, constraints).and_then(|n| enumerate_near(objective, omega, constraints, n));
    let mut candidates = match near {
        Some(points) => {
            Candidates { partial: Some((*objective, *omega)), ..Candidates::new(objective, points, constraints) }
        }
        None => Candidates::new(objective, enumerate(objective, omega, constraints), constraints),
    };
    let chosen = match candidates.sole_best_avoid().unwrap_or_else(|| candidates.best_among(|c, i| c.is_avoid(i))) {
        (Some(i), ties) => {
            candidates.avoid_ties = Some(ties);
            Some((DecisionSet::Avoid, i))
        }
        (None, _) => candidates.best(|c, i| c.class(i) == Some(DecisionSet::Safe)).map(|i| (DecisionSet::Safe, i)),
    };
    let (set, cost, point) = match chosen {
        Some((set, i)) => (set, candidates.cost(i), candidates.point(i)),
        None => (DecisionSet::Emergency, objective.eval(emergency), emergency),
    };
    OrderedSolution { point, set, cost, candidates }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{DangerousBand, SafePart};
    use crate::test_support::uniform;

    fn obj(target: Vec2) -> Objective {
        Objective { weight_x: 0.8, weight_y: 1.0, target }
    }

    #[test]
    fn the_integer_key_orders_as_total_cmp() {
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            1e-300,
            0.1,
            1.0,
            2.5,
            1e300,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for &a in &xs {
            for &b in &xs {
                assert_eq!(total_order_key(a).cmp(&total_order_key(b)), a.total_cmp(&b), "{a} vs {b}");
            }
        }
    }

    #[test]
    fn the_cost_order_is_that_of_j_then_y_then_index() {
        // J from a few values, each moved by 0 to 69 units in its last place (so that runs of
        // equal high bits hold unequal J), y with ties and both signs of zero, at sizes either
        // side of a power of two.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = |m: u64| {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (seed >> 33) % m
        };
        for n in [0, 1, 2, 3, 7, 63, 64, 65, 200, 3000] {
            let bases: [f64; 6] = [0.0, 1e-20, 2.5e-18, 0.37, 0.37 + 1e-12, 4.0];
            let costs: Vec<f64> =
                (0..n).map(|_| f64::from_bits(bases[next(6) as usize].to_bits() + next(70) * (next(3) / 2))).collect();
            let points: Vec<Vec2> = (0..n).map(|_| Vec2::new(0.0, [-0.5, -0.0, 0.0, 0.25][next(4) as usize])).collect();
            assert_eq!(
                &cost_order(&costs, &points, &mut None)[..],
                &reference_order(&costs, &points)[..],
                "{n} candidates"
            );
        }
    }

    /// The order of (J, y, index), J and y by [`f64::total_cmp`], by a plain sort.
    fn reference_order(costs: &[f64], points: &[Vec2]) -> Vec<u32> {
        let mut expected: Vec<u32> = (0..costs.len() as u32).collect();
        expected.sort_by(|&a, &b| {
            let (a, b) = (a as usize, b as usize);
            costs[a].total_cmp(&costs[b]).then(points[a].y.total_cmp(&points[b].y)).then(a.cmp(&b))
        });
        expected
    }

    #[test]
    fn where_the_copies_of_each_point_are_grouped_every_class_asked_for_is_its_own() {
        // Many candidates drawn from a few points, with both signs of each zero (copies of
        // a point apart in the order, and apart in enumeration order), so that the order
        // groups them; then classes and halves of classes asked for in random order, each
        // against the classification of its point alone.
        let mut next = uniform(0x2f6b_0e1d_9c3a_5b47);
        let mut seen = [0usize; 3];
        for case in 0..60 {
            let constraints: Vec<ObstacleConstraint> = (0..2 + case % 4)
                .map(|_| {
                    let alpha = (2.0 * next() - 1.0) * 3.1;
                    let (speed, plus, minus) = (0.03 * next(), 0.1 + next(), -0.1 - next());
                    let direction = Vec2::new(alpha.cos(), alpha.sin());
                    ObstacleConstraint {
                        band: DangerousBand::new(alpha, speed, plus, minus),
                        cone: (next() < 0.5).then(|| crate::planner::ExactCone::new(alpha, speed, plus, minus)),
                        safe: Some(SafePart { direction, bound: 0.04 * next() - 0.02, brake_point: None }),
                        mutual: None,
                    }
                })
                .collect();
            let zeros = [Vec2::ZERO, Vec2::new(-0.0, 0.0), Vec2::new(0.0, -0.0), Vec2::new(-0.0, -0.0)];
            let mut distinct: Vec<Vec2> = zeros.to_vec();
            for _ in 0..8 {
                let q = Vec2::new(0.1 * next() - 0.05, 0.1 * next() - 0.05);
                distinct.extend([q, Vec2::new(q.x, 0.0), Vec2::new(q.x, -0.0)]);
            }
            let points: ScratchVec<Vec2> =
                (0..300 + 40 * case).map(|_| distinct[(next() * distinct.len() as f64) as usize]).collect();
            let objective = obj(Vec2::new(0.02, 0.01));
            let mut candidates = Candidates::new(&objective, points.clone(), &constraints);
            candidates.nth_by_cost(0);
            assert!(candidates.copies.is_some(), "case {case}: the copies are grouped");
            for _ in 0..3 * points.len() {
                let i = (next() * points.len() as f64) as usize;
                let expected = classify(&constraints, points[i]);
                seen[expected.map_or(2, |s| usize::from(s == DecisionSet::Safe))] += 1;
                if next() < 0.5 {
                    assert_eq!(candidates.is_avoid(i), expected == Some(DecisionSet::Avoid), "case {case}, {i}");
                } else {
                    assert_eq!(candidates.class(i), expected, "case {case}, candidate {i}");
                }
            }
        }
        assert!(seen.iter().all(|&n| n >= 1000), "avoid, safe, neither: {seen:?}");
    }

    #[test]
    fn the_cost_order_through_distinct_points_is_that_of_j_then_y_then_index() {
        // Points from a few, x with both signs of zero (groups of equal J and y that differ in
        // x), J a function of the point (as in the solver) or drawn on its own (groups of one
        // point with several J); sizes either side of where copies are looked for, and lists
        // with no copies (the sort of them all).
        let mut next = uniform(0x9e37_79b9_7f4a_7c15);
        let mut pick = |m: usize| ((next() * m as f64) as usize).min(m - 1);
        let xs = [-0.0, 0.0, 0.5, -0.5, 1e-300];
        let ys = [-0.25, -0.0, 0.0, 0.25];
        let js = [0.0, 0.37, 0.37 + 1e-12, 4.0];
        for n in [0, 1, 2, 63, 64, 255, 256, 257, 600, 3000] {
            for case in 0..4 {
                let points: Vec<Vec2> = (0..n)
                    .map(|i| if case == 3 { Vec2::new(i as f64, 0.5) } else { Vec2::new(xs[pick(5)], ys[pick(4)]) })
                    .collect();
                let costs: Vec<f64> = points
                    .iter()
                    .map(|p| match case {
                        0 => p.y * p.y + 0.1 * p.x.abs(),
                        1 => p.y * p.y,
                        _ => js[pick(4)],
                    })
                    .collect();
                let expected = reference_order(&costs, &points);
                assert_eq!(&cost_order_by_point(&costs, &points).0[..], &expected[..], "{n} candidates, case {case}");
                assert_eq!(&cost_order(&costs, &points, &mut None)[..], &expected[..], "{n} candidates, case {case}");
            }
        }
    }

    #[test]
    fn the_choice_from_avoid_without_the_order_is_that_of_the_visit_in_order() {
        // Cones with their apices scattered, flocks (several cones through one apex, whose lines
        // cross there, so that copies of a point tie), and cones symmetric about the x axis
        // with J's target on it (mirrored candidates tie), under both speed limits: where
        // the visit without the order answers, it chooses and admits what the visit in order
        // of cost does; each of its three answers (one candidate, none, ask the visit) is met.
        let mut next = uniform(0x5851_f42d_4c95_7f2d);
        let mut seen = [0usize; 3];
        for case in 0..3000 {
            let (flock, mirrored) = (case % 3 == 0, case % 3 == 1);
            let apex_speed = if flock { 0.02 * next() } else { 0.0 };
            let constraints: Vec<ObstacleConstraint> = (0..1 + (next() * 6.0) as usize)
                .map(|_| {
                    let alpha = if mirrored {
                        [0.0, std::f64::consts::PI][usize::from(next() < 0.5)]
                    } else {
                        (2.0 * next() - 1.0) * 3.1
                    };
                    let speed = if flock { apex_speed } else { 0.1 * next() };
                    let (plus, minus) = (0.05 + 1.2 * next(), -0.05 - 1.2 * next());
                    let (plus, minus) = if mirrored { (plus, -plus) } else { (plus, minus) };
                    let band = DangerousBand::new(alpha, speed, plus, minus);
                    let cone = Some(crate::planner::ExactCone::new(alpha, speed, plus, minus));
                    ObstacleConstraint { band, cone, safe: None, mutual: None }
                })
                .collect();
            let omega = if case % 2 == 0 {
                FeasibleSet::with_disc(0.05, 0.5, 0.48 + 0.04 * next())
            } else {
                FeasibleSet::with_cap(0.05, 0.05 * next())
            };
            let target = Vec2::new(0.12 * next() - 0.06, if mirrored { 0.0 } else { 0.12 * next() - 0.06 });
            let objective = obj(target);
            let points = enumerate(&objective, &omega, &constraints);
            let mut unordered = Candidates::new(&objective, points.clone(), &constraints);
            let mut ordered = Candidates::new(&objective, points, &constraints);
            let reference = ordered.best_among(|c, i| c.is_avoid(i));
            match unordered.sole_best_avoid() {
                Some((kept, members)) => {
                    seen[usize::from(kept.is_none())] += 1;
                    assert_eq!((kept, &members[..]), (reference.0, &reference.1[..]), "case {case}");
                }
                None => {
                    seen[2] += 1;
                    assert!(reference.1.len() > 1 || unordered.points.len() >= MANY_COPIES, "case {case}");
                }
            }
        }
        assert!(seen.iter().all(|&n| n >= 50), "one, none, ask: {seen:?}");
    }

    #[test]
    fn free_space_takes_the_target() {
        let s = solve(&obj(Vec2::new(0.01, 0.02)), &FeasibleSet::with_cap(0.05, 0.1), &[], Vec2::ZERO);
        assert_eq!(s.set, DecisionSet::Avoid, "no obstacles");
        assert!((s.point - Vec2::new(0.01, 0.02)).length() < 1e-15, "target is feasible");
    }

    /// Bits of the answer, to compare two solvers exactly.
    fn bits(point: Vec2, cost: f64) -> [u64; 3] {
        [point.x.to_bits(), point.y.to_bits(), cost.to_bits()]
    }

    #[test]
    fn a_feasible_target_lists_only_the_candidates_that_can_tie_with_it() {
        // Cruising at Vmax straight at the goal: the target (0, tiny) lies on the speed circle,
        // where J's stationary point nearest it is within rounding of it. Accelerating: the
        // target (r, 0) lies on the constraint circle. In free space only those few near the
        // target are listed, and the answer is the full enumeration's, bit for bit.
        let band = DangerousBand::new(2.5, 0.1, 0.5, 0.3);
        let far = ObstacleConstraint { band, safe: None, cone: None, mutual: None };
        for (target, omega) in [
            (Vec2::new(0.0, 1.1e-18), FeasibleSet::with_disc(0.05, 0.5, 0.5)),
            (Vec2::new(0.0, -2.2e-18), FeasibleSet::with_disc(0.05, 0.5, 0.5)),
            (Vec2::new(0.05, 0.0), FeasibleSet::with_disc(0.05, 0.5, 0.2)),
            (Vec2::new(0.05, 4.4e-18), FeasibleSet::with_cap(0.05, 0.3)),
            (Vec2::new(0.01, 0.02), FeasibleSet::with_cap(0.05, 0.1)),
        ] {
            assert!(far.allows_avoid(target), "{target} is clear of the band");
            for constraints in [&[][..], std::slice::from_ref(&far)] {
                let objective = obj(target);
                let mut fast = solve(&objective, &omega, constraints, Vec2::ZERO);
                let full = solve_by_full_enumeration(&objective, &omega, constraints, Vec2::ZERO);
                assert!(fast.candidates.is_partial(), "{target}: only the neighbourhood listed");
                let listed = (0..).map_while(|k| fast.candidates.listed_by_cost(k)).count();
                assert!(listed <= 3, "{target}: {listed} listed");
                assert_eq!(
                    (fast.set, bits(fast.point, fast.cost)),
                    (full.set, bits(full.point, full.cost)),
                    "{target}"
                );
                // Asked for a rank beyond those listed, it lists every candidate and answers from
                // their order of cost.
                let mut asked = fast.candidates.clone();
                let beyond = asked.nth_by_cost(listed);
                // Asked for more, it lists every candidate: the full enumeration's, in its order.
                let all = fast.candidates.len();
                assert!(!fast.candidates.is_partial() && all == full.candidates.len() && all > listed);
                assert!(beyond.is_some(), "{target}: rank {listed} of {all}");
                assert_eq!(beyond, fast.candidates.nth_by_cost(listed), "{target}");
                for (i, c) in full.candidates.iter().enumerate() {
                    assert_eq!(fast.candidates.point(i), c.0);
                }
            }
        }
    }

    #[test]
    fn a_target_just_off_a_band_line_lists_that_line_s_candidates_beside_it() {
        // Clear of the band by 5·10⁻¹¹ (10⁻⁹ of r): the line's projection of the target is a
        // candidate within rounding of it, listed beside it; inside the band, nothing is left
        // out.
        let band = DangerousBand::new(0.0, 0.01, 0.2, -0.2);
        let c = ObstacleConstraint { band, safe: None, cone: None, mutual: None };
        let omega = FeasibleSet::with_cap(0.05, 0.1);
        let line = band.lines()[0];
        let along = Vec2::new(-line.normal.y, line.normal.x) * 0.01;
        let off = line.normal * (line.offset + 5e-11) + along;
        assert!(omega.contains(off) && c.allows_avoid(off), "the target is clear: {off}");
        let mut fast = solve(&obj(off), &omega, std::slice::from_ref(&c), Vec2::ZERO);
        let full = solve_by_full_enumeration(&obj(off), &omega, std::slice::from_ref(&c), Vec2::ZERO);
        assert!(fast.candidates.is_partial());
        let listed = (0..).map_while(|k| fast.candidates.listed_by_cost(k)).count();
        assert!(listed >= 2, "the projection is listed beside the target: {listed}");
        assert_eq!((fast.set, bits(fast.point, fast.cost)), (full.set, bits(full.point, full.cost)));
        let inside = line.normal * (line.offset - 1e-3) + along;
        assert!(!c.allows_avoid(inside));
        let in_band = solve(&obj(inside), &omega, std::slice::from_ref(&c), Vec2::ZERO);
        assert!(!in_band.candidates.is_partial(), "a target in danger lists every candidate");
    }

    #[test]
    fn far_target_lands_on_the_circle() {
        let s = solve(&obj(Vec2::new(0.0, 0.3)), &FeasibleSet::with_cap(0.05, 0.0), &[], Vec2::ZERO);
        assert!((s.point - Vec2::new(0.0, 0.05)).length() < 1e-12, "straight up to the circle: {}", s.point);
    }

    #[test]
    fn symmetric_tie_turns_right() {
        // A band straddling the x axis symmetric about it; target at the origin: ties go right.
        let band = DangerousBand::new(0.0, 0.1, 0.2, -0.2);
        let c = ObstacleConstraint { band, cone: None, safe: None, mutual: None };
        let cs = [c];
        let s = solve(&obj(Vec2::ZERO), &FeasibleSet::with_cap(0.05, 0.0), &cs, Vec2::new(-0.05, 0.0));
        assert_eq!(s.set, DecisionSet::Avoid, "a point clear of the band exists");
        assert!(s.point.y < 0.0, "right turn: {}", s.point);
        assert!((s.point.y + 0.02).abs() < 1e-12, "on DL-: {}", s.point);
    }

    #[test]
    fn wide_band_falls_back_to_psi_then_emergency() {
        let band = DangerousBand::new(0.0, 0.5, 1.0, -1.0);
        let safe = ObstacleConstraint {
            band,
            cone: None,
            safe: Some(SafePart { direction: Vec2::X, bound: -0.03, brake_point: None }),
            mutual: None,
        };
        let safes = [safe];
        let s = solve(&obj(Vec2::new(0.05, 0.0)), &FeasibleSet::with_cap(0.05, 0.0), &safes, Vec2::new(-0.05, 0.0));
        assert_eq!(s.set, DecisionSet::Safe, "band covers Ωfea, Ψ does not");
        assert!((s.point - Vec2::new(-0.03, 0.0)).length() < 1e-12, "nearest Ψ point: {}", s.point);
        let none = ObstacleConstraint { band, cone: None, safe: None, mutual: None };
        let nones = [none];
        let e = solve(&obj(Vec2::new(0.05, 0.0)), &FeasibleSet::with_cap(0.05, 0.0), &nones, Vec2::new(-0.05, 0.0));
        assert_eq!(e.set, DecisionSet::Emergency, "nothing feasible");
        assert_eq!(e.point, Vec2::new(-0.05, 0.0), "brakes");
    }

    /// Speed after the decision `p` in the frame of planning speed `vr`.
    fn new_speed(vr: f64, p: Vec2) -> f64 {
        Vec2::new(vr + p.x, p.y).length()
    }

    #[test]
    fn turning_at_vmax_keeps_the_speed_within_vmax() {
        // At Vmax, asked to turn left (target (0, 0.03)): the paper's cap allows the turn and
        // the speed grows; the exact disc slows down just enough.
        let j = obj(Vec2::new(0.0, 0.03));
        let paper = solve(&j, &FeasibleSet::with_cap(0.05, 0.0), &[], Vec2::new(-0.05, 0.0));
        assert_eq!(paper.point, Vec2::new(0.0, 0.03), "cap: the target itself");
        assert!(new_speed(0.5, paper.point) > 0.5008, "cap exceeds Vmax: {}", new_speed(0.5, paper.point));
        let exact = solve(&j, &FeasibleSet::with_disc(0.05, 0.5, 0.5), &[], Vec2::new(-0.05, 0.0));
        assert_eq!(exact.set, DecisionSet::Avoid);
        assert!(new_speed(0.5, exact.point) <= 0.5 * (1.0 + 1e-13), "disc: {}", new_speed(0.5, exact.point));
        assert!(exact.point.x < 0.0 && exact.point.y > 0.029, "turns, slowing a little: {}", exact.point);
        for (vr, target) in [(0.5, Vec2::new(0.05, -0.3)), (0.49, Vec2::new(0.01, 0.2)), (0.52, Vec2::new(0.0, 0.1))] {
            let s = solve(&obj(target), &FeasibleSet::with_disc(0.05, 0.5, vr), &[], Vec2::new(-0.05, 0.0));
            assert!(new_speed(vr, s.point) <= 0.5 * (1.0 + 1e-13), "Vr {vr}: |v| {}", new_speed(vr, s.point));
            assert!(s.point.length() <= 0.05 * (1.0 + 1e-13), "within the constraint circle");
        }
    }

    #[test]
    fn optimum_on_the_speed_circle_hand_worked() {
        // Isotropic J = |p - t|², t = (0, 0.03), Vr = Vmax = 0.5: the nearest point of the disc
        // centred (-0.5, 0), radius 0.5, is the radial projection c + (t - c) 0.5 / |t - c|,
        // with |t - c| = sqrt(0.2509): (-0.000897, 0.029946), inside the constraint circle.
        let iso = Objective { weight_x: 1.0, weight_y: 1.0, target: Vec2::new(0.0, 0.03) };
        let s = solve(&iso, &FeasibleSet::with_disc(0.05, 0.5, 0.5), &[], Vec2::new(-0.05, 0.0));
        let d = 0.2509f64.sqrt();
        let expected = Vec2::new(-0.5 + 0.25 / d, 0.015 / d);
        assert!((s.point - expected).length() < 1e-15, "{} vs {}", s.point, expected);
        // The paper's weights: J = 0.8 x² + (y - 0.03)² on the same disc. The optimum is on the
        // speed circle where ∇J is parallel to the circle's normal (Lagrange), and no point of a
        // fine sampling of the arc is better.
        let j = obj(Vec2::new(0.0, 0.03));
        let s = solve(&j, &FeasibleSet::with_disc(0.05, 0.5, 0.5), &[], Vec2::new(-0.05, 0.0));
        let p = s.point;
        let normal = Vec2::new(0.5 + p.x, p.y);
        assert!((normal.length() - 0.5).abs() < 1e-15, "on the speed circle: {p}");
        let grad = Vec2::new(2.0 * 0.8 * p.x, 2.0 * (p.y - 0.03));
        assert!(grad.perp_dot(normal).abs() < 1e-15 && grad.dot(normal) < 0.0, "Lagrange: {grad} ∥ -{normal}");
        for k in 0..100_000 {
            let t = -0.2 + 0.4 * k as f64 / 100_000.0;
            let q = Vec2::new(-0.5 + 0.5 * t.cos(), 0.5 * t.sin());
            if q.length() <= 0.05 {
                assert!(j.eval(q) >= s.cost - 1e-18, "arc point {q} beats {p}");
            }
        }
    }

    #[test]
    fn optimum_on_the_crossing_of_the_two_circles() {
        // At Vmax, asked to speed up and turn hard (target (0.05, 0.3)): the best point is the
        // upper corner of the lens, where the speed circle meets the constraint circle. With
        // Vr = Vmax the common chord is x = -r² / (2 Vr) = -0.0025, y = sqrt(r² - x²). KKT there:
        // -∇J = λ1 ∇|p|² + λ2 ∇|p - c|² with λ1 ≈ 4.90, λ2 ≈ 0.11, both positive.
        let j = obj(Vec2::new(0.05, 0.3));
        let s = solve(&j, &FeasibleSet::with_disc(0.05, 0.5, 0.5), &[], Vec2::new(-0.05, 0.0));
        let corner = Vec2::new(-0.0025, (0.0025f64 - 0.0025 * 0.0025).sqrt());
        assert!((s.point - corner).length() < 1e-15, "{} vs {}", s.point, corner);
        let (g1, g2) = (s.point * 2.0, Vec2::new(0.5 + s.point.x, s.point.y) * 2.0);
        let minus_grad = -Vec2::new(1.6 * (s.point.x - 0.05), 2.0 * (s.point.y - 0.3));
        let det = g1.perp_dot(g2);
        let (l1, l2) = (minus_grad.perp_dot(g2) / det, g1.perp_dot(minus_grad) / det);
        assert!(l1 > 4.8 && l1 < 5.0 && l2 > 0.05 && l2 < 0.2, "multipliers {l1}, {l2}");
    }

    #[test]
    fn a_band_line_meets_the_speed_circle() {
        // A static band y in (-0.02, 0.04) ahead at Vmax; the goal straight on and the robot
        // asked to speed up: the best avoid point is where DL- (y = -0.02) meets the speed
        // circle, x = sqrt(0.25 - 0.0004) - 0.5.
        let band = DangerousBand::new(0.0, 0.5, 0.08, -0.04);
        let c = ObstacleConstraint { band, cone: None, safe: None, mutual: None };
        let cs = [c];
        let s = solve(&obj(Vec2::new(0.05, 0.0)), &FeasibleSet::with_disc(0.05, 0.5, 0.5), &cs, Vec2::new(-0.05, 0.0));
        assert_eq!(s.set, DecisionSet::Avoid);
        let expected = Vec2::new((0.25f64 - 0.0004).sqrt() - 0.5, -0.02);
        assert!((s.point - expected).length() < 1e-15, "{} vs {}", s.point, expected);
    }

    #[test]
    fn more_than_a_period_above_vmax_brakes_fully() {
        let s = solve(&obj(Vec2::new(0.0, 0.1)), &FeasibleSet::with_disc(0.05, 0.5, 0.6), &[], Vec2::new(-0.05, 0.0));
        assert_eq!(s.set, DecisionSet::Avoid, "full braking is feasible");
        assert!((s.point - Vec2::new(-0.05, 0.0)).length() < 1e-9, "full braking: {}", s.point);
    }
}
