//! Seeded case families: each case is generated deterministically from (family, seed) as the
//! text of an ordinary scenario file, so any case can be exported, re-run, inspected and drawn.

use crate::world::Shape;
use crate::Vec2;
use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;

/// The families, in report order.
pub const FAMILIES: &[&str] = &["ring", "head_on", "stream", "bottleneck", "u_trap", "field", "blocks"];

/// SplitMix64, seeded per case.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator for `family` and `seed` (different families never share a stream).
    pub fn new(family: &str, seed: u64) -> Rng {
        let salt =
            family.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3));
        Rng(seed ^ salt)
    }

    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn header(out: &mut String, name: &str, description: &str, duration_s: f64) {
    let _ = writeln!(out, "name = \"{name}\"\ndescription = \"{description}\"\nduration_s = {duration_s:?}\n");
}

fn robot(out: &mut String, name: &str, start: [f64; 2], goal: [f64; 2]) {
    let _ = writeln!(
        out,
        "[[robots]]\nname = \"{name}\"\nstart = [{:.4}, {:.4}]\ngoal = [{:.4}, {:.4}]\n",
        start[0], start[1], goal[0], goal[1]
    );
}

fn polygon(out: &mut String, name: &str, points: &[[f64; 2]]) {
    let pts: Vec<String> = points.iter().map(|p| format!("[{:.4}, {:.4}]", p[0], p[1])).collect();
    let _ = writeln!(out, "[[obstacles]]\nname = \"{name}\"\nshape = {{ polygon = [{}] }}\n", pts.join(", "));
}

fn disc(out: &mut String, name: &str, center: [f64; 2], radius: f64, velocity: Option<[f64; 2]>) {
    let _ = writeln!(
        out,
        "[[obstacles]]\nname = \"{name}\"\nshape = {{ circle = {{ radius_m = {radius:.4} }} }}\nposition = [{:.4}, {:.4}]",
        center[0], center[1]
    );
    if let Some(v) = velocity {
        let _ = writeln!(out, "velocity = [{:.4}, {:.4}]", v[0], v[1]);
    }
    out.push('\n');
}

fn rotate(p: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = crate::math::sin_cos(a);
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The scenario text of case `seed` of `family` (`None`: no such family). A `field` case that
/// its solvability search rejects is redrawn; the second value counts the redraws.
pub fn case_text(family: &str, seed: u64) -> Option<(String, u32)> {
    let mut rng = Rng::new(family, seed);
    let mut out = String::new();
    let name = format!("{family}_{seed}");
    let mut redraws = 0;
    match family {
        "ring" => {
            // Eight robots on a ring 1.5 to 3 diameters apart along it, to the antipode.
            let n = 8;
            let spacing = rng.uniform(1.5, 3.0) * 0.6;
            let radius = n as f64 * spacing / TAU;
            let turn = rng.uniform(0.0, TAU);
            header(&mut out, &name, &format!("{n} robots on a ring {:.2} m apart, to the antipode", spacing), 90.0);
            for k in 0..n {
                let a = turn + TAU * k as f64 / n as f64;
                let p = [radius * crate::math::cos(a), radius * crate::math::sin(a)];
                robot(&mut out, &format!("R{}", k + 1), p, [-p[0], -p[1]]);
            }
        }
        "head_on" => {
            let offset = rng.uniform(-0.3, 0.3);
            header(&mut out, &name, &format!("two robots head-on, lateral offset {offset:.3} m"), 60.0);
            robot(&mut out, "R1", [0.0, 0.0], [7.5, 0.0]);
            robot(&mut out, "R2", [7.5, offset], [0.0, offset]);
        }
        "stream" => {
            // One robot crossing five discs that cross a circle of radius 3 m to their antipodes
            // at 0.35 m/s (CrowdNav's circle crossing, as moving obstacles).
            header(&mut out, &name, "one robot crossing five movers that cross a circle to their antipodes", 60.0);
            robot(&mut out, "R1", [-4.0, 0.0], [4.0, 0.0]);
            for k in 0..5 {
                let a = rng.uniform(0.0, TAU);
                let p = [3.0 * crate::math::cos(a), 3.0 * crate::math::sin(a)];
                let _ = writeln!(
                    out,
                    "[[obstacles]]\nname = \"M{}\"\nshape = {{ circle = {{ radius_m = 0.3 }} }}\nposition = [{:.4}, {:.4}]\npath = {{ waypoints = [[{:.4}, {:.4}]], speed_mps = 0.35, mode = \"once\" }}\n",
                    k + 1,
                    p[0],
                    p[1],
                    -p[0],
                    -p[1]
                );
            }
        }
        "bottleneck" => {
            let gap = rng.uniform(2.0, 5.0) * 0.6;
            header(&mut out, &name, &format!("six robots through a gap of {gap:.2} m in a long wall"), 120.0);
            for k in 0..6 {
                let y = (k as f64 - 2.5) * 1.2;
                robot(&mut out, &format!("R{}", k + 1), [-3.0, y], [3.0, y]);
            }
            polygon(&mut out, "W1", &[[-0.1, gap / 2.0], [0.1, gap / 2.0], [0.1, 8.0], [-0.1, 8.0]]);
            polygon(&mut out, "W2", &[[-0.1, -8.0], [0.1, -8.0], [0.1, -gap / 2.0], [-0.1, -gap / 2.0]]);
        }
        "u_trap" => {
            // A U of random depth, its opening towards the robot, turned by a random angle about
            // the way; the goal behind its bottom.
            let depth = rng.uniform(1.0, 2.0);
            let turn = rng.uniform(-0.5, 0.5);
            header(&mut out, &name, &format!("a U {depth:.2} m deep, turned {turn:.2} rad, the goal behind it"), 90.0);
            robot(&mut out, "R1", [0.0, 0.0], [5.0 + depth, 0.0]);
            let x0 = 3.0;
            let (w, t) = (1.6, 0.2);
            let place = |p: [f64; 2]| {
                let q = rotate([p[0] - x0, p[1]], turn);
                [q[0] + x0, q[1]]
            };
            let bottom = [[x0 + depth, -w], [x0 + depth + t, -w], [x0 + depth + t, w], [x0 + depth, w]];
            let upper = [[x0, w - t], [x0 + depth, w - t], [x0 + depth, w], [x0, w]];
            let lower = [[x0, -w], [x0 + depth, -w], [x0 + depth, -w + t], [x0, -w + t]];
            polygon(&mut out, "U1", &bottom.map(place));
            polygon(&mut out, "U2", &upper.map(place));
            polygon(&mut out, "U3", &lower.map(place));
        }
        "field" => {
            // Discs of radius 0.2 to 0.5 m and rotated boxes and triangles about as large,
            // scattered over an 8 x 6 m field; the start on the left, the goal on the right.
            // Redrawn until an inflated-grid search finds a way.
            loop {
                let mut text = String::new();
                header(&mut text, &name, "one robot across a random field of discs and polygons", 90.0);
                robot(&mut text, "R1", [0.0, 0.0], [8.0, 0.0]);
                let mut pieces = Vec::new();
                let count = 8 + (rng.next_u64() % 7) as usize;
                while pieces.len() < count {
                    let c = [rng.uniform(1.0, 7.0), rng.uniform(-3.0, 3.0)];
                    let piece = match rng.next_u64() % 3 {
                        0 => Piece::Disc(c, rng.uniform(0.2, 0.5)),
                        kind => {
                            let (hw, hh, a) = (rng.uniform(0.15, 0.5), rng.uniform(0.1, 0.35), rng.uniform(0.0, PI));
                            let corners: Vec<[f64; 2]> = if kind == 1 {
                                vec![[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]]
                            } else {
                                vec![[-hw, -hh], [hw, -hh], [0.0, hh]]
                            };
                            let placed = corners.iter().map(|&q| {
                                let r = rotate(q, a);
                                [c[0] + r[0], c[1] + r[1]]
                            });
                            Piece::Polygon(placed.collect())
                        }
                    };
                    if piece.clearance([0.0, 0.0]) > 0.5 && piece.clearance([8.0, 0.0]) > 0.5 {
                        pieces.push(piece);
                    }
                }
                for (k, piece) in pieces.iter().enumerate() {
                    match piece {
                        Piece::Disc(c, r) => disc(&mut text, &format!("D{}", k + 1), *c, *r, None),
                        Piece::Polygon(points) => polygon(&mut text, &format!("P{}", k + 1), points),
                    }
                }
                if solvable(&pieces, [0.0, 0.0], [8.0, 0.0], 0.35) {
                    out = text;
                    break;
                }
                redraws += 1;
                if redraws > 1000 {
                    return None;
                }
            }
        }
        "blocks" => {
            // Four groups of 2 x 2 robots cross between four square blocks to the mirror point
            // (RVO2's Blocks, scaled to these robots); the blocks' size and the groups' places
            // vary with the seed.
            let half = rng.uniform(1.2, 1.8);
            let block = rng.uniform(3.0, 4.5);
            header(&mut out, &name, &format!("four groups of four cross between four {block:.2} m blocks"), 150.0);
            let mut k = 0;
            for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                let corner = [
                    sx * (half + block + 1.0 + rng.uniform(0.0, 0.5)),
                    sy * (half + block + 1.0 + rng.uniform(0.0, 0.5)),
                ];
                for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                    k += 1;
                    let p = [corner[0] + sx * dx * 1.2, corner[1] + sy * dy * 1.2];
                    robot(&mut out, &format!("R{k}"), p, [-p[0], -p[1]]);
                }
            }
            for (n, (sx, sy)) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].into_iter().enumerate() {
                let (a, b) = (half, half + block);
                let (x0, x1) = if sx > 0.0 { (a, b) } else { (-b, -a) };
                let (y0, y1) = if sy > 0.0 { (a, b) } else { (-b, -a) };
                polygon(&mut out, &format!("B{}", n + 1), &[[x0, y0], [x1, y0], [x1, y1], [x0, y1]]);
            }
        }
        _ => return None,
    }
    Some((out, redraws))
}

/// An obstacle of the `field` family.
#[derive(Debug, Clone, PartialEq)]
enum Piece {
    /// Centre and radius.
    Disc([f64; 2], f64),
    /// A convex polygon's corners, anticlockwise or clockwise.
    Polygon(Vec<[f64; 2]>),
}

impl Piece {
    /// Distance from `p` to the piece (0 inside it), by the world's own shapes.
    fn clearance(&self, p: [f64; 2]) -> f64 {
        let p = Vec2::from_array(p);
        let d = match self {
            Piece::Disc(c, r) => Shape::Circle { radius_m: *r }.signed_distance(Vec2::from_array(*c), p),
            Piece::Polygon(points) => {
                Shape::Polygon(points.iter().map(|&q| Vec2::from_array(q)).collect()).signed_distance(Vec2::ZERO, p)
            }
        };
        d.max(0.0)
    }
}

/// Whether a path for a disc of radius `inflate` joins `start` and `goal` among `pieces`: a
/// breadth-first search on a 0.1 m grid over [-1, 9] x [-4, 4] with the pieces inflated.
fn solvable(pieces: &[Piece], start: [f64; 2], goal: [f64; 2], inflate: f64) -> bool {
    let cell = 0.1;
    let (x0, y0, nx, ny) = (-1.0, -4.0, 100usize, 80usize);
    let free = |i: usize, j: usize| {
        let p = [x0 + (i as f64 + 0.5) * cell, y0 + (j as f64 + 0.5) * cell];
        pieces.iter().all(|piece| piece.clearance(p) > inflate)
    };
    let index = |p: [f64; 2]| (((p[0] - x0) / cell) as usize, ((p[1] - y0) / cell) as usize);
    let (s, g) = (index(start), index(goal));
    let mut seen = vec![false; nx * ny];
    let mut queue = std::collections::VecDeque::from([s]);
    seen[s.1 * nx + s.0] = true;
    while let Some((i, j)) = queue.pop_front() {
        if (i, j) == g {
            return true;
        }
        let next = [(i.wrapping_sub(1), j), (i + 1, j), (i, j.wrapping_sub(1)), (i, j + 1)];
        for (a, b) in next {
            if a < nx && b < ny && !seen[b * nx + a] && free(a, b) {
                seen[b * nx + a] = true;
                queue.push_back((a, b));
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_gives_a_valid_deterministic_case() {
        for family in FAMILIES {
            for seed in 0..5 {
                let (a, _) = case_text(family, seed).expect("a family");
                let (b, _) = case_text(family, seed).expect("a family");
                assert_eq!(a, b, "{family} {seed}: deterministic");
                crate::scenario::parse_str(&a, std::path::Path::new("case.toml"))
                    .unwrap_or_else(|e| panic!("{family} {seed} is a valid scenario: {e}"));
            }
            assert_ne!(case_text(family, 1), case_text(family, 2), "{family}: seeds differ");
        }
        assert!(case_text("nope", 0).is_none(), "unknown family");
    }

    #[test]
    fn the_solvability_search_sees_a_closed_wall() {
        let wall: Vec<Piece> = (0..17).map(|k| Piece::Disc([4.0, -4.0 + 0.5 * k as f64], 0.4)).collect();
        assert!(!solvable(&wall, [0.0, 0.0], [8.0, 0.0], 0.35), "a wall of discs across the field blocks it");
        assert!(solvable(&wall[..8], [0.0, 0.0], [8.0, 0.0], 0.35), "half a wall leaves a way");
        // A box from y = -4 to 4 across the field, 0.2 m thick: closed; with a 1 m gap: open.
        let bar = |y0: f64, y1: f64| Piece::Polygon(vec![[3.9, y0], [4.1, y0], [4.1, y1], [3.9, y1]]);
        assert!(!solvable(&[bar(-4.5, 4.5)], [0.0, 0.0], [8.0, 0.0], 0.35), "a long box blocks it");
        assert!(solvable(&[bar(-4.5, -0.5), bar(0.5, 4.5)], [0.0, 0.0], [8.0, 0.0], 0.35), "a 1 m gap leaves a way");
        assert!(!solvable(&[bar(-4.5, -0.3), bar(0.3, 4.5)], [0.0, 0.0], [8.0, 0.0], 0.35), "0.6 m < 0.7 m");
    }

    #[test]
    fn polygon_clearance_is_zero_inside_and_the_distance_outside() {
        let tri = Piece::Polygon(vec![[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]);
        assert_eq!(tri.clearance([0.5, 0.5]), 0.0);
        assert!((tri.clearance([1.0, -1.0]) - 1.0).abs() < 1e-12);
        assert!((tri.clearance([2.0, 2.0]) - 2f64.sqrt()).abs() < 1e-12, "to the hypotenuse");
    }

    #[test]
    fn field_cases_have_discs_and_polygons() {
        let texts: String = (0..8).map(|seed| case_text("field", seed).expect("field").0).collect();
        assert!(texts.contains("circle = ") && texts.contains("polygon = "), "both kinds over 8 seeds");
    }
}
