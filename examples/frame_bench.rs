//! Where the time of a 1600x800 frame goes: compose, lower + upload, rasterise, read back, PNG.
//!
//! `cargo run --release --example frame_bench -- [SCENARIO] [--frames N] [--backend gl|vulkan]`
//! (default `scenarios/render/bench_crowd.toml`, 120 frames). The end-to-end benchmark is
//! `bdmp run scenarios/render/bench_crowd.toml --frames`, which prints its own split.
use std::path::PathBuf;
use std::time::Instant;

use bdmp::frame::{fit_view, FrameData, RunHistory};
use bdmp::render::compose::frame_scene;
use bdmp::render::gpu::{BackendChoice, FrameTimings, Renderer};
use bdmp::render::output::encode_png;
use bdmp::scenario::load_file;
use bdmp::sim::Simulation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut scenario_path = PathBuf::from("scenarios/render/bench_crowd.toml");
    let mut frames = 120usize;
    let mut backend = BackendChoice::Auto;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--frames" => frames = args.next().ok_or("--frames needs a value")?.parse()?,
            "--backend" => backend = BackendChoice::parse(&args.next().ok_or("--backend needs a value")?, "--backend")?,
            other => scenario_path = PathBuf::from(other),
        }
    }
    let scenario = load_file(&scenario_path)?;
    let view = fit_view(&scenario);
    let mut sim = Simulation::new(&scenario);
    let mut history = RunHistory::new(sim.robots.len());
    let mut data: Vec<FrameData> = Vec::new();
    let t0 = Instant::now();
    while data.len() < frames && !sim.is_done() {
        let out = sim.step_period()?;
        history.record_period(&out);
        data.push(FrameData::from_period(&sim, &out, &history, 0, view));
    }
    let sim_s = t0.elapsed().as_secs_f64();
    let n = data.len().max(1) as f64;
    let t0 = Instant::now();
    let mut scenes = data.iter().map(|f| frame_scene(f, 1600, 800)).collect::<Result<Vec<_>, _>>()?;
    // Experiments: BDMP_BENCH_PANEL=0|1 keeps one panel; BDMP_BENCH_DROP=Hatch,Polygon,... drops
    // items of those kinds from every panel.
    if let Ok(keep) = std::env::var("BDMP_BENCH_PANEL") {
        let keep: usize = keep.parse()?;
        for scene in &mut scenes {
            let panel = scene.panels.swap_remove(keep);
            scene.panels = vec![panel];
        }
    }
    if let Ok(drop) = std::env::var("BDMP_BENCH_DROP") {
        let kinds: Vec<&str> = drop.split(',').collect();
        for scene in &mut scenes {
            for panel in &mut scene.panels {
                panel.items.retain(|i| !kinds.contains(&i.kind_name()));
                panel.decorations.retain(|i| !kinds.contains(&i.kind_name()));
            }
        }
    }
    let compose_s = t0.elapsed().as_secs_f64();
    let items: usize = scenes[0].panels.iter().map(|p| p.items.len() + p.decorations.len()).sum();
    let mut renderer = Renderer::new(backend)?;
    println!("adapter: {}; {} frames; first frame {items} items", renderer.adapter_info(), data.len());
    let mut work = Vec::new();
    for scene in &scenes {
        work.push(renderer.scene_work(scene)?);
    }
    let mean = |f: &dyn Fn(&bdmp::render::gpu::SceneWork) -> f64| work.iter().map(f).sum::<f64>() / n;
    println!(
        "per frame: {:.0} fill triangles covering {:.2} Mpx, {:.0} SDF quads covering {:.2} Mpx, {:.0} draws, {:.0} texts \
         (the image is {:.2} Mpx)",
        mean(&|w| w.fill_triangles as f64),
        mean(&|w| w.fill_px) / 1e6,
        mean(&|w| w.sdf_primitives as f64),
        mean(&|w| w.sdf_px) / 1e6,
        mean(&|w| w.draws as f64),
        mean(&|w| w.texts as f64),
        f64::from(scenes[0].width_px * scenes[0].height_px) / 1e6
    );
    for scene in scenes.iter().take(3) {
        renderer.render(scene)?;
    }
    let mut sum = FrameTimings::default();
    let t0 = Instant::now();
    let mut last = None;
    for scene in &scenes {
        last = Some(renderer.render(scene)?);
        sum.add(&renderer.last_timings());
    }
    let render_wall_s = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    if let Some(image) = &last {
        for _ in 0..10 {
            encode_png(image, png::Compression::Fast, &scenario_path)?;
        }
    }
    let encode_s = t0.elapsed().as_secs_f64() / 10.0;
    println!(
        "per frame: sim+frame data {:.2} ms, compose {:.2} ms, lower+upload+text {:.2} ms, rasterise {:.2} ms, \
         read back {:.2} ms => {:.1} frames/s render only; PNG Fast encode {:.2} ms (one thread)",
        1e3 * sim_s / n,
        1e3 * compose_s / n,
        1e3 * sum.prepare_s / n,
        1e3 * sum.render_s / n,
        1e3 * sum.readback_s / n,
        n / render_wall_s,
        1e3 * encode_s
    );
    Ok(())
}
