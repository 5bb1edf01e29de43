//! PNG encoding cost of one frame by colour type, filter and compression (all on one thread):
//! `cargo run --release --example png_costs -- FRAME.png`. Measured on a bench_crowd frame
//! (2-core machine): RGBA and RGB with the Up filter 4.2 and 4.0 ms (the conversion to RGB costs
//! 1.2 ms more), Sub 5.3, Paeth 6.9, adaptive 10.8, no filter 18 ms; Fastest and Fast alike.
use std::time::Instant;

fn encode(pixels: &[u8], w: u32, h: u32, color: png::ColorType, filter: png::Filter, c: png::Compression) -> usize {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, w, h);
    e.set_color(color);
    e.set_depth(png::BitDepth::Eight);
    e.set_compression(c);
    e.set_filter(filter);
    let mut wr = e.write_header().expect("header");
    wr.write_image_data(pixels).expect("data");
    wr.finish().expect("finish");
    out.len()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: png_costs FRAME.png")?;
    let img = bdmp::render::output::read_png(std::path::Path::new(&path))?;
    let rgb: Vec<u8> = img.pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    for (name, data, color) in [("rgba", &img.pixels, png::ColorType::Rgba), ("rgb", &rgb, png::ColorType::Rgb)] {
        for filter in
            [png::Filter::NoFilter, png::Filter::Sub, png::Filter::Up, png::Filter::Paeth, png::Filter::Adaptive]
        {
            for c in [png::Compression::Fastest, png::Compression::Fast] {
                let n = 10;
                let t = Instant::now();
                let mut size = 0;
                for _ in 0..n {
                    size = encode(data, img.width, img.height, color, filter, c);
                }
                println!(
                    "{name} {filter:?} {c:?}: {:.2} ms, {} KiB",
                    t.elapsed().as_secs_f64() * 1e3 / n as f64,
                    size / 1024
                );
            }
        }
    }
    Ok(())
}
