//! Composing plain run data ([`crate::frame`]) into renderer [`crate::render::draw::Scene`]s:
//! the two-panel frame, the decision panel alone and the paper-style figure.
mod bench_plots;
mod crowd;
mod decision_panel;
mod figure;
mod frame_scene;
mod layout;
mod palette;
mod paper_plots;
mod style;
mod window_line;
mod world_panel;

pub use bench_plots::{success_scene, times_scene};
pub use crowd::{crowd_color, spaced_snapshots, CROWD_MIN_ROBOTS, MAX_SNAPSHOTS, SNAPSHOT_SPACING};
pub use decision_panel::{decision_panel, decision_scene, decision_window};
pub use figure::{figure_scene, figure_scene_styled};
pub use frame_scene::frame_scene;
pub use layout::Layout;
pub use palette::Palette;
pub use paper_plots::{decision_pair_scene, figure_size, speed_scene, SpeedSeries};
pub use style::{FigureStyle, PaletteKind};
pub use window_line::line_in_window;
pub use world_panel::world_panel;
