//! What llvmpipe/lavapipe charge for each kind of drawing: renders small synthetic 1600x800
//! scenes (one 700x700 panel) and prints the rasterisation time of each, so a change to the
//! shaders or the lowering can be judged by kind. `cargo run --release --example raster_costs`
//! (`WGPU_BACKEND=gl` for llvmpipe through GL). Subtract the `empty` line (clear + copy).
use bdmp::render::draw::{Item, Panel, Rgba, Scene, Stroke};
use bdmp::render::gpu::{BackendChoice, Renderer};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut r = Renderer::new(BackendChoice::Auto)?;
    let cases: Vec<(&str, Vec<Item>)> = vec![
        ("empty", vec![]),
        (
            "poly square 700x700 opaque",
            vec![Item::Polygon {
                points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
                fill: Some(Rgba::rgb(200, 100, 50)),
                stroke: None,
            }],
        ),
        (
            "poly square alpha",
            vec![Item::Polygon {
                points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
                fill: Some(Rgba::new(200, 100, 50, 80)),
                stroke: None,
            }],
        ),
        (
            "halfplane full",
            vec![Item::HalfPlane { normal: [1.0, 0.0], offset: 2.0, color: Rgba::new(200, 100, 50, 80) }],
        ),
        (
            "hatch full",
            vec![Item::Hatch {
                points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
                spacing_px: 8.0,
                width_px: 1.0,
                color: Rgba::new(200, 100, 50, 200),
            }],
        ),
        (
            "disc r=0.4 fill",
            vec![Item::Disc { center: [0.5, 0.5], radius: 0.4, fill: Some(Rgba::rgb(238, 242, 248)), stroke: None }],
        ),
        (
            "disc r=0.4 ring",
            vec![Item::Disc {
                center: [0.5, 0.5],
                radius: 0.4,
                fill: None,
                stroke: Some(Stroke::solid(Rgba::BLACK, 1.5)),
            }],
        ),
        (
            "10 full lines",
            (0..10)
                .map(|i| Item::Line {
                    points: vec![[0.0, 0.1 * i as f64], [1.0, 0.1 * i as f64]],
                    width_px: 1.0,
                    color: Rgba::BLACK,
                    dash: None,
                    closed: false,
                })
                .collect(),
        ),
        (
            "50 texts",
            (0..50)
                .map(|i| Item::Text {
                    pos: bdmp::render::draw::TextPos::World([0.1 * (i % 10) as f64, 0.1 * (i / 10) as f64]),
                    text: format!("DL{i}+ 0.05"),
                    size_px: 13.0,
                    color: Rgba::BLACK,
                    anchor: bdmp::render::draw::Anchor::CENTER,
                })
                .collect(),
        ),
        (
            "1000 dots",
            (0..1000)
                .map(|i| Item::Marker {
                    pos: [0.03 * (i % 30) as f64, 0.03 * (i / 30) as f64],
                    kind: bdmp::render::draw::MarkerKind::Dot,
                    size_px: 2.0,
                    color: Rgba::BLACK,
                })
                .collect(),
        ),
        (
            "1000 tiny segs",
            (0..1000)
                .map(|i| Item::Line {
                    points: vec![
                        [0.03 * (i % 30) as f64, 0.03 * (i / 30) as f64],
                        [0.03 * (i % 30) as f64 + 0.002, 0.03 * (i / 30) as f64],
                    ],
                    width_px: 1.0,
                    color: Rgba::BLACK,
                    dash: None,
                    closed: false,
                })
                .collect(),
        ),
        (
            "40 dots, 1 draw",
            (0..40)
                .map(|i| Item::Marker {
                    pos: [0.02 * i as f64, 0.5],
                    kind: bdmp::render::draw::MarkerKind::Dot,
                    size_px: 5.0,
                    color: Rgba::BLACK,
                })
                .collect(),
        ),
        (
            "40 dots and stars alternating, 40 draws",
            (0..40)
                .map(|i| Item::Marker {
                    pos: [0.02 * i as f64, 0.5],
                    kind: if i % 2 == 0 {
                        bdmp::render::draw::MarkerKind::Dot
                    } else {
                        bdmp::render::draw::MarkerKind::Star
                    },
                    size_px: 5.0,
                    color: Rgba::BLACK,
                })
                .collect(),
        ),
        (
            "200 short segs",
            vec![Item::Line {
                points: (0..200).map(|i| [0.005 * i as f64, 0.5 + 0.1 * bdmp::math::sin((i as f64) * 0.3)]).collect(),
                width_px: 1.5,
                color: Rgba::BLACK,
                dash: None,
                closed: false,
            }],
        ),
    ];
    for (name, items) in cases {
        let mut panel = Panel::new((50.0, 50.0, 700.0, 700.0), (0.0, 1.0, 0.0, 1.0));
        panel.items = items;
        let scene = Scene {
            width_px: 1600,
            height_px: 800,
            background: Rgba::WHITE,
            panels: vec![panel],
            font: Default::default(),
        };
        for _ in 0..5 {
            r.render(&scene)?;
        }
        let mut t = 0.0;
        for _ in 0..40 {
            r.render(&scene)?;
            t += r.last_timings().render_s;
        }
        println!("{name}: {:.3} ms", t / 40.0 * 1e3);
    }
    Ok(())
}
