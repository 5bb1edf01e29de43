//! What `bdmp run` draws, and the parsing of `--size WxH` and `--focus NAME`.
use crate::render::compose::FigureStyle;
use crate::render::output::FigureFormat;
use crate::render::RenderError;
use crate::scenario::Scenario;

/// The largest image side accepted, px (wgpu's guaranteed 2-D texture limit).
pub(super) const MAX_SIDE_PX: u32 = 8192;

/// What a run draws besides its data files.
#[derive(Clone, Debug, PartialEq)]
pub struct PictureOptions {
    /// Write `frames/frame_NNNNN.png`.
    pub frames: bool,
    /// Draw every N-th planning period (1: all).
    pub every: u64,
    /// Image size, px.
    pub size: (u32, u32),
    /// Index of the focus robot.
    pub focus: usize,
    /// PNG encoder threads for frames.
    pub encoder_threads: usize,
    /// The formats of `figure.*` (`--figure-format`; none: PNG).
    pub figure_formats: Vec<FigureFormat>,
    /// The paper style of the figure (the scenario's `[render]` table).
    pub style: FigureStyle,
}

/// Parse `WxH` (e.g. `1600x800`): both sides 1..=8192 pixels.
pub fn parse_size(text: &str) -> Result<(u32, u32), RenderError> {
    let bad = |why: &str| RenderError::BadOption {
        what: format!("bad --size `{text}`: {why}"),
        fix: format!("give WIDTHxHEIGHT in pixels, each 16..={MAX_SIDE_PX}, e.g. --size 1600x800"),
    };
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(|| bad("no `x` between width and height"))?;
    let w: u32 = w.trim().parse().map_err(|_| bad("the width is not a whole number"))?;
    let h: u32 = h.trim().parse().map_err(|_| bad("the height is not a whole number"))?;
    if !(16..=MAX_SIDE_PX).contains(&w) || !(16..=MAX_SIDE_PX).contains(&h) {
        return Err(bad("a side is out of range"));
    }
    Ok((w, h))
}

/// The index of the focus robot: `--focus NAME`, else the scenario's `[render] focus`, else 0.
pub fn resolve_focus(scenario: &Scenario, name: Option<&str>) -> Result<usize, RenderError> {
    let Some(name) = name.or(scenario.render.focus.as_deref()) else {
        return Ok(0);
    };
    scenario.robots.iter().position(|r| r.name == name).ok_or_else(|| {
        let names: Vec<&str> = scenario.robots.iter().map(|r| r.name.as_str()).collect();
        RenderError::BadOption {
            what: format!("unknown focus robot `{name}` in scenario `{}`", scenario.name),
            fix: format!("use --focus with one of {names:?}"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_sizes_say_how_to_fix() {
        assert_eq!(parse_size("640x320").expect("valid"), (640, 320));
        for bad in ["0x10", "abcx3", "640", "640x", "9000x100", "-5x10"] {
            let message = parse_size(bad).expect_err(bad).to_string();
            assert!(message.contains(bad) && message.contains("e.g. --size 1600x800"), "{message}");
        }
    }
}
