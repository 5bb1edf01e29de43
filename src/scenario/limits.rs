//! The limits that keep every accepted scenario bounded: in the work a run does, in the numbers
//! it writes and in the pictures it draws. `bdmp check` (and every command that loads a file)
//! reports each value beyond them with its line and column; the README lists them.

/// Largest coordinate magnitude, m (positions, goals, vertices, waypoints, view bounds): far
/// beyond any lab or street, and small enough that f64 keeps sub-micrometre resolution.
pub const MAX_COORD_M: f64 = 1e6;
/// Largest speed, m/s: a robot's `max_speed_mps`, its initial speed, an obstacle's velocity or
/// path speed.
pub const MAX_SPEED_MPS: f64 = 100.0;
/// Largest `max_accel_mps2`, m/s².
pub const MAX_ACCEL_MPS2: f64 = 1000.0;
/// Largest size, m: robot radius, obstacle radius, margin, goal tolerance.
pub const MAX_SIZE_M: f64 = 1000.0;
/// Largest sensor range and static range, m.
pub const MAX_RANGE_M: f64 = 1000.0;
/// Shortest and longest planning period, s.
pub const MIN_PERIOD_S: f64 = 1e-4;
/// See [`MIN_PERIOD_S`].
pub const MAX_PERIOD_S: f64 = 10.0;
/// Longest scene, s.
pub const MAX_DURATION_S: f64 = 1e6;
/// Most planning periods in a run (`duration_s / period_s`).
pub const MAX_PERIODS: f64 = 1e7;
/// Most control steps in a run (`duration_s / period_s * substeps`).
pub const MAX_CONTROL_STEPS: f64 = 1e8;
/// Most control steps per period.
pub const MAX_SUBSTEPS: u32 = 1000;
/// Largest planner weight or gain (`k1`, `k2`, `ks`) and controller gain.
pub const MAX_GAIN: f64 = 1e9;
/// Mass and its estimate, kg: at least this.
pub const MIN_MASS_KG: f64 = 1e-3;
/// See [`MIN_MASS_KG`].
pub const MAX_MASS_KG: f64 = 1e6;
/// Largest friction coefficient (true or estimated), N·s/m; the controller's stability bounds
/// it further.
pub const MAX_FRICTION_NSPM: f64 = 1e9;
/// Most robots in a scene.
pub const MAX_ROBOTS: usize = 1_000_000;
/// Most obstacles in a scene.
pub const MAX_OBSTACLES: usize = 100_000;
/// Most vertices of one polygon or polyline.
pub const MAX_SHAPE_VERTICES: usize = 4096;
/// Most vertices of all shapes together.
pub const MAX_TOTAL_VERTICES: usize = 1_000_000;
/// Most waypoints of one path.
pub const MAX_WAYPOINTS: usize = 10_000;
/// Longest scenario name, bytes (it becomes a folder name).
pub const MAX_NAME_BYTES: usize = 100;
/// Largest picture side, pixels, when no graphics adapter is known (`bdmp check`); `bdmp run`
/// also checks the adapter's own maximum texture size.
pub const MAX_IMAGE_SIDE_PX: u32 = 8192;
/// Narrowest world view, m (a view narrower than this maps a robot to more than ~10⁶ pixels).
pub const MIN_VIEW_EXTENT_M: f64 = 1e-3;
/// Longest look-ahead of a baseline planner (ORCA's time horizons, DWA's roll-out), s.
pub const MAX_HORIZON_S: f64 = 60.0;
/// Most samples per axis of DWA's window (the window is the square of this).
pub const MAX_WINDOW_SAMPLES: u32 = 101;

/// The fonts `[render] font` may name: the ones bundled with the program.
pub const PAPER_FONTS: [&str; 2] = ["DejaVu Sans", "DejaVu Serif"];
/// The palettes `[render] palette` may name.
pub const PAPER_PALETTES: [&str; 2] = ["colour", "grey"];
/// `[render] dpi` range.
pub const MIN_DPI: f64 = 36.0;
/// `[render] dpi` range.
pub const MAX_DPI: f64 = 1200.0;
/// `[render] font_size_pt` range.
pub const MIN_FONT_PT: f64 = 4.0;
/// `[render] font_size_pt` range.
pub const MAX_FONT_PT: f64 = 36.0;
/// `[render] line_width_scale` range.
pub const MIN_LINE_SCALE: f64 = 0.25;
/// `[render] line_width_scale` range.
pub const MAX_LINE_SCALE: f64 = 8.0;
