//! Writes N synthetic RGBA frames `frame_00000.png`... into a folder, for trying and measuring
//! `bdmp video` without the renderer: `cargo run --release --example synthetic_frames -- DIR N
//! [WIDTH HEIGHT]` (default 1600x800). Each frame: a colour gradient (thousands of colours, so
//! GIF quantises) and an anti-aliased disc that moves.

use std::io::BufWriter;
use std::path::PathBuf;

fn frame(width: u32, height: u32, index: u32, rgba: &mut Vec<u8>) {
    rgba.clear();
    let cx = (index as f32 * 7.0) % width as f32;
    let cy = height as f32 / 2.0;
    let r = height as f32 / 6.0;
    for y in 0..height {
        for x in 0..width {
            let d = ((x as f32 - cx).powi(2) + (y as f32 - cy).powi(2)).sqrt() - r;
            let disc = (0.5 - d).clamp(0.0, 1.0);
            let base = [(255 * x / width) as f32, (255 * y / height) as f32, 160.0];
            let px = base.map(|c| (c * (1.0 - disc) + 20.0 * disc) as u8);
            rgba.extend_from_slice(&[px[0], px[1], px[2], 255]);
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: synthetic_frames DIR N [WIDTH HEIGHT]";
    let dir = PathBuf::from(args.first().ok_or(usage)?);
    let n: u32 = args.get(1).ok_or(usage)?.parse()?;
    let width: u32 = args.get(2).map_or(Ok(1600), |a| a.parse())?;
    let height: u32 = args.get(3).map_or(Ok(800), |a| a.parse())?;
    std::fs::create_dir_all(&dir)?;
    let mut rgba = Vec::new();
    for i in 0..n {
        frame(width, height, i, &mut rgba);
        let file = std::fs::File::create(dir.join(format!("frame_{i:05}.png")))?;
        let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_compression(png::Compression::Fast);
        encoder.write_header()?.write_image_data(&rgba)?;
    }
    println!("wrote {n} frames of {width}x{height} into {}", dir.display());
    Ok(())
}
