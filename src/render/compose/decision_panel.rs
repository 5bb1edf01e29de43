//! The right panel of a frame: the focus robot's decision-making space (docs/METHOD.md section
//! 4), drawn from its decision record, with axes `x = ΔVr·T1`, `y = Vr·Δθr·T1` in m/s.
use std::f64::consts::{FRAC_PI_2, PI};

use crate::planner::{BaselineRecord, DecisionRecord, DecisionSet, ObstacleRecord};
use crate::render::compose::{line_in_window, Layout, Palette};
use crate::render::draw::{
    axes, clip_polygon_half_plane, Anchor, AxesSpec, HAlign, Item, MarkerKind, Panel, PixelRect, Rgba, Scene, Stroke,
    TextPos, VAlign, WorldToPixel,
};
use crate::render::RenderError;

const INK: Rgba = Rgba::rgb(30, 30, 30);
const GOAL_COLOR: Rgba = Rgba::rgb(117, 60, 170);
const DP_COLOR: Rgba = Rgba::rgb(200, 0, 0);
/// The view shows this many constraint radii either side of the origin.
const VIEW_RADII: f64 = 1.3;

/// The decision panel's world window: the constraint circle (29a) with a 30% margin.
pub fn decision_window(record: &DecisionRecord) -> (f64, f64, f64, f64) {
    let r = if record.constraint_radius.is_finite() && record.constraint_radius > 0.0 {
        record.constraint_radius
    } else {
        0.05
    };
    let h = VIEW_RADII * r;
    (-h, h, -h, h)
}

/// The name of a decision set as the record prints it.
pub(crate) fn set_name(set: DecisionSet) -> &'static str {
    match set {
        DecisionSet::Avoid => "avoid",
        DecisionSet::Safe => "safe",
        DecisionSet::Emergency => "emergency",
    }
}

fn unit(angle: f64) -> [f64; 2] {
    [crate::math::cos(angle), crate::math::sin(angle)]
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

/// The dangerous region of one obstacle as convex pieces: the band (28) clipped to `window`,
/// or the exact cone (docs/METHOD.md section 6b) split into wedges of at most 90 degrees.
fn dangerous_region(o: &ObstacleRecord, window: &[[f64; 2]], reach: f64) -> Vec<Vec<[f64; 2]>> {
    if o.model == "cone" {
        let apex = [-o.dl_speed_mps * crate::math::cos(o.alpha_rad), -o.dl_speed_mps * crate::math::sin(o.alpha_rad)];
        let (lo, hi) = (o.alpha_rad + o.dl_gamma_minus_rad, o.alpha_rad + o.dl_gamma_plus_rad);
        if hi - lo >= 2.0 * PI {
            return vec![window.to_vec()];
        }
        let pieces = ((hi - lo) / FRAC_PI_2).ceil().max(1.0) as usize;
        return (0..pieces)
            .map(|k| {
                let a0 = lo + (hi - lo) * k as f64 / pieces as f64;
                let a1 = lo + (hi - lo) * (k + 1) as f64 / pieces as f64;
                let [u0, u1] = [unit(a0), unit(a1)];
                let mid = unit(0.5 * (a0 + a1));
                // Far enough that the wedge covers the window; the middle point keeps it convex.
                let far = reach / crate::math::cos(0.5 * (a1 - a0)).max(0.2);
                let wedge = [
                    apex,
                    [apex[0] + reach * u0[0], apex[1] + reach * u0[1]],
                    [apex[0] + far * mid[0], apex[1] + far * mid[1]],
                    [apex[0] + reach * u1[0], apex[1] + reach * u1[1]],
                ];
                let mut piece = window.to_vec();
                for i in 0..wedge.len() {
                    let (p, q) = (wedge[i], wedge[(i + 1) % wedge.len()]);
                    // Keep the left side of each counter-clockwise edge.
                    let n = [q[1] - p[1], -(q[0] - p[0])];
                    piece = clip_polygon_half_plane(&piece, n, n[0] * p[0] + n[1] * p[1]);
                }
                piece
            })
            .filter(|p| p.len() >= 3)
            .collect();
    }
    let n = o.normal;
    let below = clip_polygon_half_plane(window, n, o.offset_plus);
    let band = clip_polygon_half_plane(&below, [-n[0], -n[1]], -o.offset_minus);
    if band.len() >= 3 {
        vec![band]
    } else {
        Vec::new()
    }
}

/// A visible decision line: `+` or `-`, its two ends, and the unit side its label goes on.
type LabelledLine = (&'static str, [f64; 2], [f64; 2], [f64; 2]);

/// The two DLs of an obstacle (27) inside `window`, or the cone's two boundary rays: for each,
/// the visible segment, the point for its label and the label's side (unit, world).
fn decision_lines(o: &ObstacleRecord, window: (f64, f64, f64, f64)) -> Vec<LabelledLine> {
    let mut out = Vec::new();
    if o.model == "cone" {
        let apex = [-o.dl_speed_mps * crate::math::cos(o.alpha_rad), -o.dl_speed_mps * crate::math::sin(o.alpha_rad)];
        if o.dl_gamma_plus_rad - o.dl_gamma_minus_rad >= 2.0 * PI {
            return out;
        }
        for (sign, gamma, side) in [("+", o.dl_gamma_plus_rad, 1.0), ("-", o.dl_gamma_minus_rad, -1.0)] {
            let d = unit(o.alpha_rad + gamma);
            let n = [-d[1], d[0]];
            let Some((a, b)) = line_in_window(n, n[0] * apex[0] + n[1] * apex[1], window) else { continue };
            let along = |p: [f64; 2]| (p[0] - apex[0]) * d[0] + (p[1] - apex[1]) * d[1];
            let (near, far) = if along(a) < along(b) { (a, b) } else { (b, a) };
            if along(far) <= 0.0 {
                continue;
            }
            let near = if along(near) < 0.0 { apex } else { near };
            out.push((sign, near, far, [n[0] * side, n[1] * side]));
        }
        return out;
    }
    let n = o.normal;
    for (sign, offset, side) in [("+", o.offset_plus, 1.0), ("-", o.offset_minus, -1.0)] {
        if let Some((a, b)) = line_in_window(n, offset, window) {
            out.push((sign, a, b, [n[0] * side, n[1] * side]));
        }
    }
    out
}

/// Points of the speed circle `(Vr + x)² + y² = Vmax²` (exact speed limit) across the window's
/// height, top to bottom, on its right-hand side (the side the window can reach), or `None`
/// when the circle stays right of the window. Where a row misses the disc, its point is left
/// of the window, so that the polygon of the disc's outside covers the row.
fn speed_circle_arc(record: &DecisionRecord, visible: (f64, f64, f64, f64)) -> Option<Vec<[f64; 2]>> {
    const ROWS: usize = 96;
    let (vr, vmax) = (record.speed_mps, record.speed_limit_mps);
    if record.speed_cap_x.is_some() || !(vr.is_finite() && vmax.is_finite() && vmax > 0.0) {
        return None;
    }
    let left = visible.0 - (visible.1 - visible.0);
    let arc: Vec<[f64; 2]> = (0..=ROWS)
        .map(|k| {
            let y = visible.3 + (visible.2 - visible.3) * k as f64 / ROWS as f64;
            let h2 = vmax * vmax - y * y;
            let x = if h2 >= 0.0 { -vr + h2.sqrt() } else { left };
            [x.max(left), y]
        })
        .collect();
    arc.iter().any(|p| p[0] < visible.1).then_some(arc)
}

/// The decision panel of `record` in the pixel rectangle `rect_px`.
pub fn decision_panel(
    record: &DecisionRecord,
    palette: &Palette,
    layout: &Layout,
    rect_px: (f32, f32, f32, f32),
) -> Result<Panel, RenderError> {
    let mut panel = Panel::new(rect_px, decision_window(record));
    panel.equal_aspect = true;
    let map = WorldToPixel::new(PixelRect::from_tuple(rect_px), panel.world, true)?;
    let visible = map.visible_world();
    let corners = map.visible_world_corners();
    let span = (visible.1 - visible.0).max(visible.3 - visible.2);
    let px = 1.0 / map.px_per_unit_x;
    let font = layout.font_px;
    let r = record.constraint_radius;
    let mut items = Vec::new();
    // Ωfea: the constraint circle (29a) and the speed limit: the cap x <= Vmax - Vr (29b), or
    // the exact disc (Vr + x)² + y² <= Vmax², whose outside is shaded the same way.
    items.push(Item::Disc { center: [0.0, 0.0], radius: r, fill: Some(Rgba::rgb(238, 242, 248)), stroke: None });
    let speed_arc = speed_circle_arc(record, visible);
    match (record.speed_cap_x, &speed_arc) {
        (Some(cap), _) if cap < visible.1 => {
            items.push(Item::HalfPlane { normal: [-1.0, 0.0], offset: -cap, color: Rgba::new(120, 120, 120, 60) });
        }
        (None, Some(arc)) => {
            let beyond = visible.1 + (visible.1 - visible.0);
            let mut outside: Vec<[f64; 2]> = arc.iter().map(|p| [p[0].min(beyond), p[1]]).collect();
            outside.extend([[beyond, visible.2], [beyond, visible.3]]);
            items.push(Item::Polygon { points: outside, fill: Some(Rgba::new(120, 120, 120, 60)), stroke: None });
        }
        _ => {}
    }
    // Dangerous regions D_i (28) and their safe parts Ψ_i (37), one colour per obstacle.
    let mut lines = Vec::new();
    for (k, o) in record.obstacles.iter().enumerate() {
        if !o.considered {
            continue;
        }
        let color = palette.color(&o.name);
        for piece in dangerous_region(o, &corners, 2.0 * span) {
            let (danger, safe) = match (o.psi_direction, o.psi_bound) {
                (Some(dir), Some(bound)) if bound.is_finite() => (
                    clip_polygon_half_plane(&piece, [-dir[0], -dir[1]], -bound),
                    clip_polygon_half_plane(&piece, dir, bound),
                ),
                _ => (piece, Vec::new()),
            };
            if danger.len() >= 3 {
                items.push(Item::Polygon { points: danger, fill: Some(color.with_alpha(75)), stroke: None });
            }
            if safe.len() >= 3 {
                items.push(Item::Hatch { points: safe, spacing_px: 8.0, width_px: 1.0, color: color.with_alpha(200) });
            }
        }
        for (sign, a, b, side) in decision_lines(o, visible) {
            lines.push(Item::Line {
                points: vec![a, b],
                width_px: layout.thick_px,
                color,
                dash: if sign == "-" { Some([7.0, 4.0]) } else { None },
                closed: false,
            });
            let at = if sign == "+" { lerp(a, b, 0.1) } else { lerp(a, b, 0.9) };
            let shift = 0.9 * f64::from(font) * px;
            lines.push(Item::Text {
                pos: TextPos::World([at[0] + side[0] * shift, at[1] + side[1] * shift]),
                text: format!("DL{}{sign}", k + 1),
                size_px: font,
                color,
                anchor: Anchor::CENTER,
            });
        }
    }
    items.extend(lines);
    // The constraint circle and the speed-cap line.
    items.push(Item::Disc {
        center: [0.0, 0.0],
        radius: r,
        fill: None,
        stroke: Some(Stroke::solid(INK, layout.thick_px * 0.75)),
    });
    if let Some(arc) = speed_arc.filter(|_| record.speed_cap_x.is_none()) {
        // The arc's runs inside the window (two where it bulges out of the window's right side).
        let mut runs: Vec<Vec<[f64; 2]>> = Vec::new();
        let mut open = false;
        for p in arc {
            let inside = p[0] >= visible.0 && p[0] <= visible.1;
            match runs.last_mut() {
                Some(run) if inside && open => run.push(p),
                _ if inside => runs.push(vec![p]),
                _ => {}
            }
            open = inside;
        }
        let top = runs.first().map(|run| run[0]);
        for run in runs.into_iter().filter(|run| run.len() >= 2) {
            items.push(Item::Line {
                points: run,
                width_px: layout.thin_px * 1.5,
                color: INK,
                dash: Some([3.0, 3.0]),
                closed: false,
            });
        }
        if let Some(top) = top {
            items.push(Item::Text {
                pos: TextPos::World([top[0] - 4.0 * px, visible.3 - 4.0 * px]),
                text: "|v|=Vmax".to_string(),
                size_px: font * 0.85,
                color: INK,
                anchor: Anchor { h: HAlign::Right, v: VAlign::Top },
            });
        }
    }
    if let Some(cap) = record.speed_cap_x.filter(|&c| c < visible.1) {
        items.push(Item::Line {
            points: vec![[cap, visible.2], [cap, visible.3]],
            width_px: layout.thin_px * 1.5,
            color: INK,
            dash: Some([3.0, 3.0]),
            closed: false,
        });
        items.push(Item::Text {
            pos: TextPos::World([cap - 4.0 * px, visible.3 - 4.0 * px]),
            text: "Vmax-Vr".to_string(),
            size_px: font * 0.85,
            color: INK,
            anchor: Anchor { h: HAlign::Right, v: VAlign::Top },
        });
    }
    // The goal: GG line y = γ0 and J's unconstrained minimiser.
    let g = &record.goal;
    items.push(Item::Line {
        points: vec![[visible.0, g.gamma0], [visible.1, g.gamma0]],
        width_px: layout.thin_px * 1.5,
        color: GOAL_COLOR,
        dash: Some([2.0, 3.0]),
        closed: false,
    });
    items.push(Item::Text {
        pos: TextPos::World([visible.0 + 4.0 * px, g.gamma0 + 3.0 * px]),
        text: "GG".to_string(),
        size_px: font,
        color: GOAL_COLOR,
        anchor: Anchor { h: HAlign::Left, v: VAlign::Bottom },
    });
    items.push(Item::Marker { pos: g.target, kind: MarkerKind::Cross, size_px: font, color: GOAL_COLOR });
    // Candidates, coloured by the set they belong to, then the chosen DP.
    for c in &record.candidates {
        let color = match c.set {
            Some(DecisionSet::Avoid) => Rgba::rgb(0, 110, 0),
            Some(DecisionSet::Safe) => Rgba::rgb(230, 120, 0),
            _ => Rgba::rgb(140, 140, 140),
        };
        items.push(Item::Marker { pos: c.point, kind: MarkerKind::Dot, size_px: 5.0, color });
    }
    if let Some(b) = &record.baseline {
        baseline_items(record, b, font, visible, &mut items);
    }
    let dp = record.decision;
    items.push(Item::Arrow { from: [0.0, 0.0], to: dp, width_px: 1.0, head_px: 7.0, color: DP_COLOR });
    items.push(Item::Marker { pos: dp, kind: MarkerKind::Star, size_px: 1.5 * font, color: DP_COLOR });
    items.push(Item::Text {
        pos: TextPos::World([dp[0] + 0.8 * f64::from(font) * px, dp[1] - 0.6 * f64::from(font) * px]),
        text: format!("DP ({})", set_name(record.set)),
        size_px: font,
        color: DP_COLOR,
        anchor: Anchor { h: HAlign::Left, v: VAlign::Top },
    });
    panel.items = items;
    let considered = record.obstacles.iter().filter(|o| o.considered).count();
    let (x, y, w, _) = rect_px;
    panel.decorations.push(Item::Text {
        pos: TextPos::Px([x + w, y - 4.0 - 1.25 * font]),
        text: match &record.baseline {
            None => format!(
                "{} at t = {:.1} s: {} sensed, {} considered, DP from the {} set",
                record.robot,
                record.time_s,
                record.obstacles.len(),
                considered,
                set_name(record.set)
            ),
            Some(BaselineRecord::Orca { half_planes, fallback, .. }) => format!(
                "{} at t = {:.1} s: ORCA, {} half-planes{}",
                record.robot,
                record.time_s,
                half_planes.len(),
                if *fallback { ", no velocity outside them (fallback)" } else { "" }
            ),
            Some(BaselineRecord::Dwa { samples, .. }) => format!(
                "{} at t = {:.1} s: DWA, {} of {} samples admissible",
                record.robot,
                record.time_s,
                samples.iter().filter(|s| s.admissible).count(),
                samples.len()
            ),
            Some(BaselineRecord::Apf { .. }) => {
                format!("{} at t = {:.1} s: potential field", record.robot, record.time_s)
            }
        },
        size_px: font,
        color: INK,
        anchor: Anchor { h: HAlign::Right, v: VAlign::Bottom },
    });
    let spec = AxesSpec {
        x_label: "x = ΔVr·T1 [m/s]".to_string(),
        y_label: "y = Vr·Δθr·T1 [m/s]".to_string(),
        font_px: font,
        grid: Some(Rgba::rgb(225, 225, 225)),
        ..AxesSpec::default()
    };
    axes(&panel, &spec)?.apply_to(&mut panel);
    Ok(panel)
}

/// ORCA's own (unclamped) velocity in its panel.
const ORCA_OWN_COLOR: Rgba = Rgba::rgb(200, 40, 40);

/// The part of segment `[a, b]` inside the rectangle `(x0, x1, y0, y1)` (Liang-Barsky), if any.
fn clip_segment(a: [f64; 2], b: [f64; 2], (x0, x1, y0, y1): (f64, f64, f64, f64)) -> Option<([f64; 2], [f64; 2])> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [(-d[0], a[0] - x0), (d[0], x1 - a[0]), (-d[1], a[1] - y0), (d[1], y1 - a[1])] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| ([a[0] + t0 * d[0], a[1] + t0 * d[1]], [a[0] + t1 * d[0], a[1] + t1 * d[1]]))
}

/// A baseline planner's own decision space, in the panel's frame (the change of velocity
/// `u - v` along and across the heading, m/s): ORCA's half-planes (the excluded side shaded),
/// its preferred velocity; DWA's samples (admissible ones shaded by score from light to dark,
/// inadmissible ones crossed); APF's pull (purple), push (orange) and total (blue), to scale.
fn baseline_items(
    record: &DecisionRecord,
    baseline: &BaselineRecord,
    font: f32,
    visible: (f64, f64, f64, f64),
    items: &mut Vec<Item>,
) {
    let (e, n) = (unit(record.heading_rad), unit(record.heading_rad + FRAC_PI_2));
    let v = record.velocity;
    let frame = |w: [f64; 2]| [w[0] * e[0] + w[1] * e[1], w[0] * n[0] + w[1] * n[1]];
    let change = |u: [f64; 2]| frame([u[0] - v[0], u[1] - v[1]]);
    match baseline {
        BaselineRecord::Orca { half_planes, preferred, chosen, .. } => {
            for h in half_planes {
                let (p, d) = (change(h.point), frame(h.direction));
                // Excluded: (x - p) x d > 0, i.e. N . x > N . p with N = (d.y, -d.x).
                let normal = [-d[1], d[0]];
                let offset = normal[0] * p[0] + normal[1] * p[1];
                items.push(Item::HalfPlane { normal, offset, color: Rgba::new(200, 40, 40, 45) });
            }
            items.push(Item::Marker {
                pos: change(*preferred),
                kind: MarkerKind::Plus,
                size_px: font,
                color: GOAL_COLOR,
            });
            // ORCA's own velocity, where the amax clamp moved the DP off it: a dashed line from
            // the DP towards it (cut at the panel's edge) and a cross on it if it is in view.
            let own = change(*chosen);
            let dp = record.decision;
            if crate::math::hypot(own[0] - dp[0], own[1] - dp[1]) > 1e-9 * record.constraint_radius.max(1e-12) {
                if let Some((a, b)) = clip_segment(dp, own, visible) {
                    items.push(Item::Line {
                        points: vec![a, b],
                        width_px: 1.5,
                        color: ORCA_OWN_COLOR,
                        dash: Some([4.0, 3.0]),
                        closed: false,
                    });
                }
                let (x0, x1, y0, y1) = visible;
                if (x0..=x1).contains(&own[0]) && (y0..=y1).contains(&own[1]) {
                    items.push(Item::Marker {
                        pos: own,
                        kind: MarkerKind::Cross,
                        size_px: font,
                        color: ORCA_OWN_COLOR,
                    });
                }
            }
        }
        BaselineRecord::Dwa { samples, .. } => {
            let scores: Vec<f64> = samples.iter().filter_map(|s| s.score).collect();
            let (lo, hi) = scores.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            for s in samples {
                let pos = change(s.velocity);
                match s.score {
                    Some(x) => {
                        let t = if hi > lo { (x - lo) / (hi - lo) } else { 1.0 };
                        // Pale green (worst) to saturated green (best).
                        let pale = (200.0 * (1.0 - t)) as u8;
                        let green = (230.0 - 80.0 * t) as u8;
                        let color = Rgba::rgb(pale, green, pale);
                        items.push(Item::Marker { pos, kind: MarkerKind::Dot, size_px: 4.0, color });
                    }
                    None => items.push(Item::Marker {
                        pos,
                        kind: MarkerKind::Cross,
                        size_px: 4.0,
                        color: Rgba::rgb(150, 150, 150),
                    }),
                }
            }
        }
        BaselineRecord::Apf { attractive, repulsive, total, .. } => {
            // The forces are accelerations, drawn to scale with each other: the largest reaches
            // the constraint circle's edge.
            let forces =
                [(*attractive, GOAL_COLOR), (*repulsive, Rgba::rgb(200, 120, 0)), (*total, Rgba::rgb(30, 90, 200))];
            let biggest = forces.iter().map(|(f, _)| crate::math::hypot(f[0], f[1])).fold(0.0, f64::max);
            if biggest > 0.0 {
                let k = record.constraint_radius / biggest;
                for (f, color) in forces {
                    let to = frame([f[0] * k, f[1] * k]);
                    items.push(Item::Arrow { from: [0.0, 0.0], to, width_px: 1.5, head_px: 7.0, color });
                }
            }
        }
    }
}

/// The decision panel alone (as the paper's Fig. 8b), `width_px` x `height_px`.
pub fn decision_scene(
    record: &DecisionRecord,
    palette: &Palette,
    width_px: u32,
    height_px: u32,
) -> Result<Scene, RenderError> {
    let layout = Layout::for_height(height_px);
    let rect = layout.plot_rect((0.0, 0.0, width_px as f32, height_px as f32));
    let panel = decision_panel(record, palette, &layout, rect)?;
    Ok(Scene { width_px, height_px, background: Rgba::WHITE, panels: vec![panel], font: Default::default() })
}

#[cfg(test)]
mod tests {
    use super::clip_segment;

    #[test]
    fn a_segment_is_cut_at_the_panel_edge() {
        let view = (-1.0, 1.0, -1.0, 1.0);
        assert_eq!(clip_segment([0.0, 0.0], [0.5, 0.5], view), Some(([0.0, 0.0], [0.5, 0.5])), "inside: whole");
        assert_eq!(clip_segment([0.0, 0.0], [3.0, 0.0], view), Some(([0.0, 0.0], [1.0, 0.0])), "cut at x = 1");
        assert_eq!(clip_segment([2.0, 2.0], [3.0, 0.0], view), None, "outside: nothing");
        assert_eq!(clip_segment([-2.0, 0.5], [2.0, 0.5], view), Some(([-1.0, 0.5], [1.0, 0.5])), "cut at both ends");
    }
}
