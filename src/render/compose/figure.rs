//! The paper-style figure (as the paper's Figs. 8-13): white background, thin black lines,
//! obstacles, full trajectories, robots and moving obstacles at numbered snapshots with
//! velocity arrows, start and goal marks.
use crate::frame::FigureData;
use crate::render::compose::crowd::{crowd_figure_scene, CROWD_MIN_ROBOTS};
use crate::render::compose::world_panel::{geometry_items, ARROW_TIME_S, CONTACT};
use crate::render::compose::FigureStyle;
use crate::render::draw::{
    axes, Anchor, AxesSpec, HAlign, Item, MarkerKind, Panel, Rgba, Scene, Stroke, TextPos, VAlign,
};
use crate::render::RenderError;

const BLACK: Rgba = Rgba::BLACK;
/// Dash patterns telling the robots' trajectories apart (solid, dashed, dotted, ...).
const TRAJECTORY_DASHES: [Option<[f32; 2]>; 4] = [None, Some([6.0, 3.0]), Some([2.0, 2.0]), Some([10.0, 3.0])];

/// The figure of `figure` as a `width_px` x `height_px` scene. From [`CROWD_MIN_ROBOTS`] robots
/// on, the crowd figure instead (one colour per robot, spaced snapshots, a legend panel).
pub fn figure_scene(figure: &FigureData, width_px: u32, height_px: u32) -> Result<Scene, RenderError> {
    figure_scene_styled(figure, width_px, height_px, &FigureStyle::default())
}

/// [`figure_scene`] in a paper style: its margins follow `style`'s font size.
pub fn figure_scene_styled(
    figure: &FigureData,
    width_px: u32,
    height_px: u32,
    style: &FigureStyle,
) -> Result<Scene, RenderError> {
    if figure.robots.len() >= CROWD_MIN_ROBOTS {
        return crowd_figure_scene(figure, width_px, height_px, style);
    }
    let layout = style.layout(height_px);
    let font = layout.font_px * 0.85;
    let rect = layout.plot_rect((0.0, 0.0, width_px as f32, height_px as f32));
    let mut panel = Panel::new(rect, figure.view);
    panel.equal_aspect = true;
    let label = |pos: [f64; 2], text: String, anchor: Anchor| Item::Text {
        pos: TextPos::World(pos),
        text,
        size_px: font,
        color: BLACK,
        anchor,
    };
    let mut items = obstacle_items(figure, font);
    for (i, r) in figure.robots.iter().enumerate() {
        items.push(Item::Line {
            points: r.trajectory.clone(),
            width_px: 1.0,
            color: BLACK,
            dash: TRAJECTORY_DASHES[i % TRAJECTORY_DASHES.len()],
            closed: false,
        });
        for s in &r.snapshots {
            let (p, v) = (s.position, s.velocity);
            items.push(Item::Disc {
                center: p,
                radius: r.radius_m,
                fill: None,
                stroke: Some(Stroke::solid(BLACK, 1.0)),
            });
            items.push(velocity_arrow(p, v));
            // The number sits beside the disc, to the left of the velocity.
            let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
            let side = if speed > 1e-6 { [-v[1] / speed, v[0] / speed] } else { [0.0, 1.0] };
            let at = [p[0] + side[0] * r.radius_m * 1.35, p[1] + side[1] * r.radius_m * 1.35];
            items.push(label(at, s.number.to_string(), Anchor::CENTER));
        }
        items.push(Item::Marker { pos: r.start, kind: MarkerKind::Square, size_px: 7.0, color: BLACK });
        items.push(label(
            [r.start[0], r.start[1] - r.radius_m * 1.2],
            format!("S{}", i + 1),
            Anchor { h: HAlign::Center, v: VAlign::Top },
        ));
        items.push(Item::Marker { pos: r.goal, kind: MarkerKind::Cross, size_px: 10.0, color: BLACK });
        items.push(label(
            [r.goal[0], r.goal[1] - r.radius_m * 0.5],
            format!("G{}", i + 1),
            Anchor { h: HAlign::Center, v: VAlign::Top },
        ));
    }
    // Contact points, over everything: a red cross where a robot touched something.
    for r in &figure.robots {
        if let Some(c) = r.contact_point {
            items.push(Item::Marker { pos: c, kind: MarkerKind::Cross, size_px: 14.0, color: CONTACT });
        }
    }
    panel.items = items;
    let (x, y, w, _) = rect;
    let names: Vec<String> = figure.robots.iter().enumerate().map(|(i, r)| format!("{}={}", i + 1, r.name)).collect();
    panel.decorations.push(Item::Text {
        pos: TextPos::Px([x + w, y - 4.0 - 1.25 * layout.font_px]),
        text: format!("{}: snapshots every {} s ({})", figure.title, figure.snapshot_every_s, names.join(", ")),
        size_px: layout.font_px,
        color: BLACK,
        anchor: Anchor { h: HAlign::Right, v: VAlign::Bottom },
    });
    let spec = AxesSpec {
        x_label: "x [m]".to_string(),
        y_label: "y [m]".to_string(),
        font_px: layout.font_px,
        color: BLACK,
        ..AxesSpec::default()
    };
    axes(&panel, &spec)?.apply_to(&mut panel);
    let mut scene = Scene { width_px, height_px, background: Rgba::WHITE, panels: vec![panel], font: style.font };
    style.apply(&mut scene, true);
    Ok(scene)
}

/// The obstacles of `figure`: static ones grey, moving ones at each numbered snapshot with a
/// velocity arrow and the snapshot number (labels `font_px` tall).
pub(super) fn obstacle_items(figure: &FigureData, font_px: f32) -> Vec<Item> {
    let mut items = Vec::new();
    for o in &figure.obstacles {
        for (snapshot, geometry) in &o.placements {
            if o.is_static {
                items.push(geometry_items(geometry, Some(Rgba::rgb(205, 205, 205)), Stroke::solid(BLACK, 1.0)));
            } else {
                items.push(geometry_items(geometry, Some(Rgba::new(0, 0, 0, 18)), Stroke::solid(BLACK, 1.0)));
                let c = geometry.center();
                items.push(velocity_arrow(c, snapshot.velocity));
                items.push(Item::Text {
                    pos: TextPos::World(c),
                    text: snapshot.number.to_string(),
                    size_px: font_px,
                    color: BLACK,
                    anchor: Anchor::CENTER,
                });
            }
        }
    }
    items
}

/// The thin black velocity arrow of a snapshot at `from`: `v` drawn over [`ARROW_TIME_S`].
pub(super) fn velocity_arrow(from: [f64; 2], v: [f64; 2]) -> Item {
    Item::Arrow {
        from,
        to: [from[0] + v[0] * ARROW_TIME_S, from[1] + v[1] * ARROW_TIME_S],
        width_px: 1.0,
        head_px: 7.0,
        color: BLACK,
    }
}
