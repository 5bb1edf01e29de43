//! The left panel of a frame: the world in metres with obstacles, robots, goals, trails, the
//! focus robot's sensor range and its tangent lines L± to each sensed obstacle.
use crate::frame::{FrameData, WorldGeometry};
use crate::render::compose::{Layout, Palette};
use crate::render::draw::{axes, Anchor, AxesSpec, HAlign, Item, MarkerKind, Panel, Rgba, Stroke, TextPos, VAlign};
use crate::render::RenderError;

/// Velocity arrows show the distance covered in this many seconds.
pub(crate) const ARROW_TIME_S: f64 = 1.5;
const INK: Rgba = Rgba::rgb(30, 30, 30);
/// The colour of contact marks (a robot touched something), in frames and figures.
pub(crate) const CONTACT: Rgba = Rgba::rgb(220, 0, 0);

/// Items drawing one obstacle shape: filled (translucent) with an outline, or a thick wall line.
pub(crate) fn geometry_items(geometry: &WorldGeometry, fill: Option<Rgba>, stroke: Stroke) -> Item {
    match geometry {
        WorldGeometry::Circle { center, radius_m } => {
            Item::Disc { center: *center, radius: *radius_m, fill, stroke: Some(stroke) }
        }
        WorldGeometry::Polygon(points) => Item::Polygon { points: points.clone(), fill, stroke: Some(stroke) },
        WorldGeometry::Polyline(points) => Item::Line {
            points: points.clone(),
            width_px: stroke.width_px.max(3.0),
            color: stroke.color,
            dash: stroke.dash,
            closed: false,
        },
    }
}

/// The world panel of `frame` in the pixel rectangle `rect_px`.
pub fn world_panel(
    frame: &FrameData,
    palette: &Palette,
    layout: &Layout,
    rect_px: (f32, f32, f32, f32),
) -> Result<Panel, RenderError> {
    let mut panel = Panel::new(rect_px, frame.view);
    panel.equal_aspect = true;
    let font = layout.font_px;
    let mut items = Vec::new();
    // Static obstacles first, then the trails, then moving obstacles: what never changes
    // leads the panel, so frame sequences reuse it (the renderer's layer cache); trails run
    // outside obstacles, so the order between the two shows nowhere.
    let obstacle_items = |statics: bool| {
        frame.obstacles.iter().filter(move |o| o.is_static == statics).map(|o| {
            let color = palette.color(&o.name);
            geometry_items(&o.geometry, Some(color.with_alpha(90)), Stroke::solid(color, layout.thin_px * 1.5))
        })
    };
    items.extend(obstacle_items(true));
    for r in &frame.robots {
        if r.trail.len() >= 2 {
            items.push(Item::Line {
                points: r.trail.clone(),
                width_px: layout.thin_px * 1.5,
                color: palette.color(&r.name).with_alpha(180),
                dash: None,
                closed: false,
            });
        }
    }
    items.extend(obstacle_items(false));
    let focus = frame.robots.get(frame.focus);
    // The focus robot's sensor range and tangent lines L± to each sensed obstacle.
    if let Some(f) = focus {
        items.push(Item::Disc {
            center: f.position,
            radius: frame.sensor_range_m,
            fill: None,
            stroke: Some(Stroke::dashed(Rgba::rgb(90, 90, 90), layout.thin_px, 6.0, 4.0)),
        });
        let d = &frame.decision;
        for (k, o) in d.obstacles.iter().enumerate() {
            let color = palette.color(&o.name);
            let length = frame.sensor_range_m.max(o.distance_m * 1.15);
            for (gamma, sign) in [(o.gamma_plus_rad, "+"), (o.gamma_minus_rad, "-")] {
                let angle = d.heading_rad + o.alpha_rad + gamma;
                let end = [
                    f.position[0] + length * crate::math::cos(angle),
                    f.position[1] + length * crate::math::sin(angle),
                ];
                items.push(Item::Line {
                    points: vec![f.position, end],
                    width_px: layout.thin_px,
                    color: if o.considered { color } else { color.with_alpha(110) },
                    dash: Some([5.0, 3.0]),
                    closed: false,
                });
                items.push(Item::Text {
                    pos: TextPos::World(end),
                    text: format!("L{}{sign}", k + 1),
                    size_px: font * 0.85,
                    color,
                    anchor: Anchor::CENTER,
                });
            }
        }
    }
    for o in &frame.obstacles {
        let c = o.geometry.center();
        if !o.is_static {
            let to = [c[0] + o.velocity[0] * ARROW_TIME_S, c[1] + o.velocity[1] * ARROW_TIME_S];
            items.push(Item::Arrow { from: c, to, width_px: layout.thick_px, head_px: 9.0, color: INK });
        }
        items.push(Item::Text {
            pos: TextPos::World(c),
            text: o.name.clone(),
            size_px: font * 0.85,
            color: INK,
            anchor: Anchor::CENTER,
        });
    }
    // Goals, robots and their velocity arrows.
    for r in &frame.robots {
        let color = palette.color(&r.name);
        items.push(Item::Marker { pos: r.goal, kind: MarkerKind::Star, size_px: font * 1.2, color });
    }
    for (i, r) in frame.robots.iter().enumerate() {
        let color = palette.color(&r.name);
        let is_focus = i == frame.focus;
        items.push(Item::Disc {
            center: r.position,
            radius: r.radius_m,
            fill: Some(color.with_alpha(if is_focus { 140 } else { 100 })),
            stroke: Some(Stroke::solid(color, if is_focus { layout.thick_px } else { layout.thin_px * 1.5 })),
        });
        let to = [r.position[0] + r.velocity[0] * ARROW_TIME_S, r.position[1] + r.velocity[1] * ARROW_TIME_S];
        items.push(Item::Arrow { from: r.position, to, width_px: layout.thick_px, head_px: 9.0, color: INK });
        items.push(Item::Text {
            pos: TextPos::World([r.position[0], r.position[1] + r.radius_m]),
            text: r.name.clone(),
            size_px: font * 0.85,
            color: INK,
            anchor: Anchor { h: HAlign::Center, v: VAlign::Bottom },
        });
    }
    // Contact points, over everything.
    for r in &frame.robots {
        if let Some(c) = r.contact_point {
            items.push(Item::Marker { pos: c, kind: MarkerKind::Cross, size_px: font * 1.4, color: CONTACT });
            items.push(Item::Text {
                pos: TextPos::World(c),
                text: "contact".to_string(),
                size_px: font * 0.85,
                color: CONTACT,
                anchor: Anchor { h: HAlign::Left, v: VAlign::Bottom },
            });
        }
    }
    panel.items = items;
    let (x, y, w, _) = rect_px;
    panel.decorations.push(Item::Text {
        pos: TextPos::Px([x + w, y - 4.0 - 1.25 * font]),
        text: format!("t = {:.1} s", frame.time_s),
        size_px: font * 1.1,
        color: INK,
        anchor: Anchor { h: HAlign::Right, v: VAlign::Bottom },
    });
    let spec = AxesSpec {
        x_label: "x [m]".to_string(),
        y_label: "y [m]".to_string(),
        font_px: font,
        color: Rgba::rgb(40, 40, 40),
        ..AxesSpec::default()
    };
    axes(&panel, &spec)?.apply_to(&mut panel);
    Ok(panel)
}
