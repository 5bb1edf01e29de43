//! Stationary points of the evaluation function on the constraint circle: the candidates where
//! the minimiser lies on the circle's arc (docs/METHOD.md section 6), found exactly from the
//! Lagrange (secular) equation.

use super::objective::Objective;
use crate::scratch::ScratchVec;
use crate::Vec2;

/// The fraction of a lower bound on a root's distance from a pole that its search starts at
/// ([`circle_stationary_points`]): there the bounding term alone is `r² / SHY²`, 0.2 % above r².
const SHY: f64 = 0.999;

/// Root of a convex function `f` (derivative `df`) that changes sign on `(lo, hi)`; `lo_positive`
/// says on which side `f > 0`. Newton from the positive end moves monotonically towards the root
/// and never overshoots it (convexity), so it is safe; bisection guards the rare step that would
/// leave the bracket. Only interior points are evaluated, so the ends may be poles.
fn convex_root(f: impl Fn(f64) -> f64, df: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, lo_positive: bool) -> f64 {
    let mut x = if lo_positive { lo } else { hi };
    if !(x.is_finite() && f(x) > 0.0) {
        x = 0.5 * (lo + hi);
    }
    for _ in 0..100 {
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == lo_positive {
            lo = x;
        } else {
            hi = x;
        }
        let step = fx / df(x);
        let mut next = x - step;
        // Converged: the step rounds away. (Tested before the bracket, which `x` has just
        // become an end of: else the bisection that guards the bracket would take over from a
        // root already found and walk back to it from the far end, 50 steps.)
        if next == x {
            return x;
        }
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if hi - lo <= 4.0 * f64::EPSILON * x.abs().max(1e-300) {
            return next;
        }
        x = next;
    }
    x
}

/// Root of an increasing `g` (derivative `dg`) on the open interval `(lo, hi)` where `g < 0`
/// near `lo` and `g > 0` near `hi`: Newton steps kept inside the shrinking bracket.
fn newton_bracketed(g: impl Fn(f64) -> f64, dg: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let gx = g(x);
        if gx == 0.0 {
            return x;
        }
        if gx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let mut next = x - gx / dg(x);
        // Converged (tested before the bracket: see `convex_root`).
        if next == x {
            return x;
        }
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if hi - lo <= 4.0 * f64::EPSILON * x.abs().max(1e-300) {
            return next;
        }
        x = next;
    }
    x
}

/// `(|cx|^(2/3) + |cy|^(2/3))³`: times `1 / (wx - wy)²`, the least value of
/// `(cx / (wx + μ))² + (cy / (wy + μ))²` between its poles (Hölder's inequality).
fn holder_least(cx: f64, cy: f64) -> f64 {
    (crate::math::cbrt(cx.abs()).powi(2) + crate::math::cbrt(cy.abs()).powi(2)).powi(3)
}

/// Every stationary point of `J` restricted to the circle `|p| = radius` (up to four, plus
/// harmless extra circle points in degenerate cases). With `J = wx (x - a)² + wy (y - b)²`,
/// Lagrange gives `p(μ) = (wx a / (wx + μ), wy b / (wy + μ))` with `|p(μ)| = radius`; the
/// secular function is monotone left and right of its two poles and convex between them, so
/// each root is bracketed and found by safeguarded Newton steps to machine precision.
pub fn circle_stationary_points(objective: &Objective, radius: f64) -> ScratchVec<Vec2> {
    circle_stationary_points_within(objective, radius, None)
}

/// Every stationary point ([`circle_stationary_points`], `within_delta` `None`), or with
/// `Some(delta)` as far as those within `delta / 2` of J's target go: where the weights are
/// unequal, the target off both axes and `(w_min / w_max) r > 2 delta`, J's minimiser on the
/// circle alone (the root right of both poles, computed as there), else all of them.
///
/// Why no other stationary point lies within `delta / 2` of the target `t`. A stationary point
/// is `q = p(μ)`, `q_i = w_i t_i / (w_i + μ)`, so `q_i - t_i = -μ q_i / w_i`. Every root but the
/// one right of both poles has `μ < -w_min`, so `|μ| > w_min` and
/// `|q - t|² = Σ (μ / w_i)² q_i² >= (w_min / w_max)² |q|²`: `|q - t| >= (w_min / w_max) r`,
/// more than `2 delta`. Computed, each lies within rounding of that (machine precision), far
/// below `delta`.
pub(super) fn circle_stationary_points_within(
    objective: &Objective,
    radius: f64,
    within_delta: Option<f64>,
) -> ScratchVec<Vec2> {
    let (wx, wy) = (objective.weight_x, objective.weight_y);
    let (a, b) = (objective.target.x, objective.target.y);
    let r = radius;
    let mut out = ScratchVec::new();
    if r <= 0.0 {
        out.push(Vec2::ZERO);
        return out;
    }
    let cx = wx * a;
    let cy = wy * b;
    if cx == 0.0 || cy == 0.0 || wx == wy {
        // Degenerate cases: the axis points, the radial projection, and the pole solutions.
        out.extend([Vec2::new(r, 0.0), Vec2::new(-r, 0.0), Vec2::new(0.0, r), Vec2::new(0.0, -r)]);
        let t = objective.target;
        if t.length() > 0.0 {
            out.push(t * (r / t.length()));
            out.push(-t * (r / t.length()));
        }
        if wx != wy {
            if cy == 0.0 {
                let x = wx * a / (wx - wy);
                if x.abs() <= r {
                    let y = (r * r - x * x).sqrt();
                    out.extend([Vec2::new(x, y), Vec2::new(x, -y)]);
                }
            }
            if cx == 0.0 {
                let y = wy * b / (wy - wx);
                if y.abs() <= r {
                    let x = (r * r - y * y).sqrt();
                    out.extend([Vec2::new(x, y), Vec2::new(-x, y)]);
                }
            }
        }
        return out;
    }
    let point = |mu: f64| Vec2::new(cx / (wx + mu), cy / (wy + mu));
    let f = |mu: f64| point(mu).length_squared() - r * r;
    let df = |mu: f64| -2.0 * cx * cx / (wx + mu).powi(3) - 2.0 * cy * cy / (wy + mu).powi(3);
    let ddf = |mu: f64| 6.0 * cx * cx / (wx + mu).powi(4) + 6.0 * cy * cy / (wy + mu).powi(4);
    let (k_lo, c_lo, k_hi, c_hi) = if wx < wy { (wx, cx, wy, cy) } else { (wy, cy, wx, cx) };
    let c_norm = (cx * cx + cy * cy).sqrt();
    // Near a root f is `c_near² / s² + c_far² / t² - r²`, `s` and `t` the distances to the two
    // poles: each term is below r² there, so `s > |c_near| / r` and `t > |c_far| / r`; outside
    // both poles `t = s + Δ` (`Δ = |wx - wy|`) and the sum is at most `|c|² / s²`, so also
    // `s <= |c| / r`. Each search starts at the larger lower bound, taken a little short
    // ([`SHY`]) so that f is clearly positive there: outside the poles within a factor √2 of
    // the root (where the terms are equal), so Newton needs a few steps, not the many a start
    // far towards a pole takes (`c² / s²` alone lets Newton gain a factor 1.5 per step there).
    let delta = k_hi - k_lo;
    // Right of both poles: f falls from +∞ to -r².
    let lo = -k_lo + (SHY * c_lo.abs() / r).max(SHY * c_hi.abs() / r - delta);
    let hi = -k_lo + 2.0 * c_norm / r;
    out.push(point(convex_root(f, df, lo.min(hi), hi, true)));
    if within_delta.is_some_and(|delta| k_lo / k_hi * r > 2.0 * delta) {
        return out;
    }
    // Left of both poles: f rises from -r² to +∞.
    let hi = -k_hi - (SHY * c_hi.abs() / r).max(SHY * c_lo.abs() / r - delta);
    let lo = -k_hi - 2.0 * c_norm / r;
    out.push(point(convex_root(f, df, lo, hi.max(lo), false)));
    // Between the poles f is convex with +∞ at both ends: find its minimum, then two roots.
    // f' is increasing there (f'' > 0); its root is f's minimum. Newton on f' from the side
    // where it is negative would need f' convex, which it is not, so start in the middle and
    // let the bracket guard.
    // With s = |wx + μ| and t = |wy + μ| (s + t = |wx - wy| there), f's least value between the
    // poles is `(|cx|^(2/3) + |cy|^(2/3))³ / (wx - wy)² - r²` (Hölder). Where that is clearly
    // positive there is no root, and the search below would find none: skip it (the common
    // case for the speed circle of radius Vmax, which it made cost 0.5 µs a call).
    // The cube roots cost more than the rest of this test, and mostly the cheap bounds
    // `(|cx| + |cy|)² <= (|cx|^(2/3) + |cy|^(2/3))³ <= 2 (|cx| + |cy|)²` settle it (the ℓ^(2/3)
    // quasi-norm is at least the ℓ¹ norm, and at most 2^(1/2) times it). They settle it as the
    // closed form does except where the least value is within rounding of the threshold, a
    // relative 1e-6 above r²: there the search finds f's minimum positive, so no root either.
    let d = wx - wy;
    let threshold = r * r * (1.0 + 1e-6);
    let l1 = (cx.abs() + cy.abs()).powi(2) / (d * d);
    let no_root = l1 > threshold || (2.0 * l1 >= threshold && holder_least(cx, cy) / (d * d) > threshold);
    if no_root {
        return out;
    }
    let m = newton_bracketed(df, ddf, -k_hi, -k_lo);
    if f(m) < 0.0 {
        // Between the poles the root nearer each pole is farther from it than `|c_near| / r`.
        let near_hi = (-k_hi + SHY * c_hi.abs() / r).min(m);
        let near_lo = (-k_lo - SHY * c_lo.abs() / r).max(m);
        out.push(point(convex_root(f, df, near_hi, m, true)));
        out.push(point(convex_root(f, df, m, near_lo, false)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_min(obj: &Objective, r: f64) -> (f64, Vec2) {
        (0..200_000)
            .map(|k| {
                let t = k as f64 * std::f64::consts::TAU / 200_000.0;
                let p = Vec2::new(t.cos(), t.sin()) * r;
                (obj.eval(p), p)
            })
            .fold((f64::INFINITY, Vec2::ZERO), |a, b| if b.0 < a.0 { b } else { a })
    }

    #[test]
    fn near_the_target_only_the_minimiser_is_within_the_weights_ratio_of_the_radius() {
        // Targets on or beside circles of every size, weights from equal to about thirtyfold
        // apart: where the near list is the minimiser alone, it is the full list's first point
        // bit for bit, and every other stationary point lies at least (w_min / w_max) r from
        // the target, the bound its doc comment proves (a bound three times as large fails).
        let mut next = crate::test_support::uniform(0x2f1b_77e3_0c41_9a5d);
        let mut shortened = 0;
        for case in 0..5000 {
            let r = 10f64.powf(-3.0 + 3.0 * next());
            let (wx, wy) = (10f64.powf(1.5 * next() - 0.75), 10f64.powf(1.5 * next() - 0.75));
            let angle = std::f64::consts::TAU * next();
            let off = [0.0, 1e-7, -1e-7, 1e-3, 0.3][case % 5] * r;
            let target = Vec2::new(angle.cos(), angle.sin()) * (r + off);
            let obj = Objective { weight_x: wx, weight_y: wy, target };
            let delta = 1e-6 * r;
            let all = circle_stationary_points(&obj, r);
            let near = circle_stationary_points_within(&obj, r, Some(delta));
            if near.len() == all.len() {
                assert_eq!(&near[..], &all[..], "case {case}");
                continue;
            }
            shortened += 1;
            assert_eq!(near.len(), 1, "case {case}");
            assert_eq!(near[0].to_array().map(f64::to_bits), all[0].to_array().map(f64::to_bits), "case {case}");
            let ratio = wx.min(wy) / wx.max(wy);
            for q in &all[1..] {
                assert!((*q - target).length() >= ratio * r * (1.0 - 1e-9), "case {case}: {q} near {target}");
                assert!((*q - target).length() > 2.0 * delta, "case {case}");
            }
        }
        assert!(shortened > 2500, "{shortened} shortened");
    }

    #[test]
    fn stationary_points_lie_on_the_circle_and_hold_the_minimum() {
        for &(a, b) in &[(0.05, 0.3), (-0.02, 0.01), (0.5, -0.7), (0.0, 0.2), (0.03, 0.0), (0.001, 0.0001)] {
            let obj = Objective { weight_x: 0.8, weight_y: 1.0, target: Vec2::new(a, b) };
            let pts = circle_stationary_points(&obj, 0.05);
            for p in &pts {
                assert!((p.length() - 0.05).abs() < 1e-12, "on the circle: {p}");
            }
            let best = pts.iter().map(|p| obj.eval(*p)).fold(f64::INFINITY, f64::min);
            let (brute, at) = brute_min(&obj, 0.05);
            assert!(best <= brute + 1e-12, "target ({a}, {b}): exact {best} vs grid {brute} at {at}");
        }
    }

    #[test]
    fn the_cheap_bounds_bracket_the_closed_form() {
        // (|cx| + |cy|)² <= (|cx|^(2/3) + |cy|^(2/3))³ <= 2 (|cx| + |cy|)², equal at the ends.
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..10_000 {
            let (cx, cy) =
                ((next() - 0.5) * 10f64.powf(4.0 * next() - 2.0), (next() - 0.5) * 10f64.powf(4.0 * next() - 2.0));
            let least = holder_least(cx, cy);
            let l1 = (cx.abs() + cy.abs()).powi(2);
            assert!(l1 <= least * (1.0 + 1e-12) && least <= 2.0 * l1 * (1.0 + 1e-12), "({cx}, {cy}): {l1} {least}");
        }
        let (one, equal) = (0.3f64, 0.7f64);
        assert!((holder_least(one, 0.0) - one * one).abs() < 1e-15, "one term: the lower bound");
        assert!(
            (holder_least(equal, -equal) - 2.0 * (2.0 * equal).powi(2)).abs() < 1e-12,
            "equal terms: the upper bound"
        );
    }

    #[test]
    fn closed_form_least_value_between_the_poles() {
        // The skip test's closed form is the minimum the bracketed search finds.
        for &(a, b, wx) in &[(0.05, 0.3, 0.8), (-0.02, 0.01, 0.8), (0.5, 0.01, 0.8), (0.03, -0.2, 1.3)] {
            let (wy, cx, cy) = (1.0, wx * a, 1.0 * b);
            let f = |mu: f64| (cx / (wx + mu)).powi(2) + (cy / (wy + mu)).powi(2);
            let df = |mu: f64| -2.0 * cx * cx / (wx + mu).powi(3) - 2.0 * cy * cy / (wy + mu).powi(3);
            let ddf = |mu: f64| 6.0 * cx * cx / (wx + mu).powi(4) + 6.0 * cy * cy / (wy + mu).powi(4);
            let (lo, hi) = if wx < wy { (-wy, -wx) } else { (-wx, -wy) };
            let m = newton_bracketed(df, ddf, lo, hi);
            let d: f64 = wx - wy;
            let least = holder_least(cx, cy) / (d * d);
            assert!((f(m) - least).abs() <= 1e-12 * least, "({a}, {b}): {} vs {least}", f(m));
        }
    }
}
