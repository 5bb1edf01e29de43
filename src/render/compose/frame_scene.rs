//! The two-panel frame: the world on the left, the focus robot's decision space on the right.
use crate::frame::FrameData;
use crate::render::compose::{decision_panel, world_panel, Layout, Palette};
use crate::render::draw::{Rgba, Scene};
use crate::render::RenderError;

/// The palette of a frame: obstacles in scene order, then the other robots.
pub(crate) fn frame_palette(frame: &FrameData) -> Palette {
    let focus = frame.robots.get(frame.focus).map_or("", |r| r.name.as_str());
    Palette::new(frame.obstacles.iter().map(|o| o.name.as_str()), frame.robots.iter().map(|r| r.name.as_str()), focus)
}

/// `frame` as a `width_px` x `height_px` two-panel scene (left half world, right half
/// decision space).
pub fn frame_scene(frame: &FrameData, width_px: u32, height_px: u32) -> Result<Scene, RenderError> {
    let layout = Layout::for_height(height_px);
    let palette = frame_palette(frame);
    let half = (width_px / 2) as f32;
    let h = height_px as f32;
    let left = world_panel(frame, &palette, &layout, layout.plot_rect((0.0, 0.0, half, h)))?;
    let right =
        decision_panel(&frame.decision, &palette, &layout, layout.plot_rect((half, 0.0, width_px as f32 - half, h)))?;
    Ok(Scene { width_px, height_px, background: Rgba::WHITE, panels: vec![left, right], font: Default::default() })
}
