//! Figure files in one or more formats from one scene: PNG (the GPU's image), SVG (the same draw
//! list as vector shapes, `render::svg`) and PDF (that SVG through usvg and svg2pdf), each
//! written under a temporary name and renamed when complete.
use std::path::{Path, PathBuf};

use crate::render::draw::Scene;
use crate::render::gpu::Renderer;
use crate::render::output::{write_atomic, write_png_atomic};
use crate::render::svg::{svg_to_pdf, SvgWriter};
use crate::render::RenderError;

/// A figure file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FigureFormat {
    /// PNG, drawn by the GPU (the default).
    Png,
    /// SVG, vector shapes and glyph outlines from the same draw list.
    Svg,
    /// PDF, from the SVG (usvg + svg2pdf).
    Pdf,
}

impl FigureFormat {
    /// Every format, in the order files are written.
    pub const ALL: [FigureFormat; 3] = [FigureFormat::Png, FigureFormat::Svg, FigureFormat::Pdf];

    /// The file extension (and the name on the command line).
    pub fn extension(self) -> &'static str {
        match self {
            FigureFormat::Png => "png",
            FigureFormat::Svg => "svg",
            FigureFormat::Pdf => "pdf",
        }
    }

    /// The format named `name` (`png`, `svg`, `pdf`; any case).
    pub fn parse(name: &str) -> Option<FigureFormat> {
        let name = name.trim();
        FigureFormat::ALL.into_iter().find(|f| f.extension().eq_ignore_ascii_case(name))
    }

    /// One format of `flag` (e.g. `--format`): an error naming the flag, the value and the
    /// accepted values otherwise.
    pub fn parse_flag(text: &str, flag: &str) -> Result<FigureFormat, RenderError> {
        FigureFormat::parse(text).ok_or_else(|| RenderError::BadOption {
            what: format!("unknown figure format `{text}` for {flag}"),
            fix: format!("give png, svg or pdf, several as {flag} png,svg,pdf"),
        })
    }
}

/// Writes each figure of a command in the chosen formats, keeping the SVG writer's fonts.
#[derive(Debug)]
pub struct FigureFiles {
    formats: Vec<FigureFormat>,
    size_cm: Option<[f64; 2]>,
    svg: Option<SvgWriter>,
}

impl FigureFiles {
    /// Figures in `formats` (each once, in the order given; none: PNG), declaring `size_cm` as
    /// the physical size of SVG and PDF files when given.
    pub fn new(formats: &[FigureFormat], size_cm: Option<[f64; 2]>) -> FigureFiles {
        let mut unique: Vec<FigureFormat> = Vec::new();
        for f in formats {
            if !unique.contains(f) {
                unique.push(*f);
            }
        }
        if unique.is_empty() {
            unique.push(FigureFormat::Png);
        }
        let vector = unique.iter().any(|f| *f != FigureFormat::Png);
        FigureFiles { formats: unique, size_cm, svg: vector.then(SvgWriter::new) }
    }

    /// The formats written.
    pub fn formats(&self) -> &[FigureFormat] {
        &self.formats
    }

    /// Writes `scene` as `stem.png`, `stem.svg`, `stem.pdf` (the chosen formats; `stem` has no
    /// extension) and returns the paths written.
    pub fn write(&mut self, renderer: &mut Renderer, scene: &Scene, stem: &Path) -> Result<Vec<PathBuf>, RenderError> {
        let mut written = Vec::new();
        let mut svg_text = None;
        for format in self.formats.clone() {
            let path = stem.with_extension(format.extension());
            match format {
                FigureFormat::Png => {
                    let image = renderer.render(scene)?;
                    write_png_atomic(&path, &image, png::Compression::Fast)?;
                }
                FigureFormat::Svg | FigureFormat::Pdf => {
                    if svg_text.is_none() {
                        let writer = self.svg.get_or_insert_with(SvgWriter::new);
                        svg_text = Some(writer.write(scene, self.size_cm)?);
                    }
                    let svg = svg_text.as_deref().unwrap_or_default();
                    if format == FigureFormat::Svg {
                        write_atomic(&path, svg.as_bytes())?;
                    } else {
                        write_atomic(&path, &svg_to_pdf(svg)?)?;
                    }
                }
            }
            written.push(path);
        }
        Ok(written)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_parse_and_bad_ones_name_the_flag_and_the_choices() {
        assert_eq!(FigureFormat::parse(" SVG "), Some(FigureFormat::Svg));
        let message = FigureFormat::parse_flag("jpeg", "--format").unwrap_err().to_string();
        assert!(message.contains("`jpeg`") && message.contains("--format") && message.contains("png, svg or pdf"));
        let files = FigureFiles::new(&[FigureFormat::Pdf, FigureFormat::Png, FigureFormat::Pdf], None);
        assert_eq!(files.formats(), [FigureFormat::Pdf, FigureFormat::Png]);
        assert_eq!(FigureFiles::new(&[], None).formats(), [FigureFormat::Png]);
    }
}
