//! `bdmp view` (feature `viewer`): a window that plays a scenario, or replays a run folder of
//! `bdmp run` from its files ([`replay`]), with the same two panels as `bdmp run --frames`,
//! drawn by the same renderer (off-screen, then copied into the window's surface by
//! [`WindowPresenter`]), with player keys, focus by click, zoom and pan, a time slider, a help
//! overlay, and scripted sessions for tests. Keys, mouse and resizes reach one handler
//! (`App::input`) as [`Input`] events, from the window or from a script.
mod input;
mod replay;
mod script;
mod timeline;

use anyhow::{bail, Context, Result};
use bdmp::frame::{FrameData, ViewBounds};
use bdmp::render::compose::frame_scene;
use bdmp::render::draw::{Anchor, Item, MarkerKind, Panel, PixelRect, Rgba, Scene, TextPos, WorldToPixel};
use bdmp::render::gpu::{BackendChoice, Presented, Renderer, WindowPresenter};
use bdmp::render::output::{write_png_atomic, RgbaImage};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use input::Input;
pub(crate) use script::{read as read_script, Action};
use timeline::Timeline;

/// Height of the time slider under the panels, px.
const SLIDER_PX: u32 = 28;
/// Playback speeds, planning periods of simulated time per period of real time.
const SPEEDS: [f64; 7] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0];
/// Index of 1x in [`SPEEDS`].
const REAL_TIME: usize = 2;
/// How long a scripted `resize` waits for the window to take its new size.
const RESIZE_WAIT: Duration = Duration::from_secs(5);

/// What `bdmp view` was asked to do.
#[derive(Debug)]
pub(crate) struct ViewOptions {
    /// A scenario file, or a run folder of `bdmp run` to replay.
    pub(crate) target: PathBuf,
    /// The panels' size (the window is [`SLIDER_PX`] taller), px.
    pub(crate) size: Option<(u32, u32)>,
    /// The robot the decision panel starts with.
    pub(crate) focus: Option<String>,
    /// Graphics backend.
    pub(crate) backend: Option<BackendChoice>,
    /// Scripted actions, run once the window shows its first frame.
    pub(crate) script: Vec<Action>,
}

/// The keys, as the help overlay and the README list them.
const HELP: [(&str, &str); 12] = [
    ("space", "play / pause"),
    ("right/left", "one period forward / back"),
    ("+ / -", "faster / slower playback"),
    ("Home / End", "first / last period"),
    ("slider", "click or drag: scrub in time"),
    ("click", "a robot: focus of the decision panel"),
    ("wheel", "zoom the world panel"),
    ("drag world", "pan the world panel"),
    ("0", "reset zoom and pan"),
    ("s", "save the frame as PNG"),
    ("h", "this help"),
    ("q / Esc", "quit"),
];

/// Run the viewer until its window closes.
pub(crate) fn view(options: ViewOptions) -> Result<()> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        bail!(no_display("neither DISPLAY nor WAYLAND_DISPLAY is set"));
    }
    let (scenario, timeline) = if options.target.is_dir() {
        // A saved run: its files, nothing simulated.
        let run = replay::read_run(&options.target)?;
        for line in &run.notes {
            note!("note: {line}");
        }
        (run.scenario.clone(), Timeline::from_saved(run))
    } else {
        let scenario = bdmp::scenario::load_file(&options.target)?;
        let timeline = Timeline::from_scenario(&scenario)?;
        (scenario, timeline)
    };
    let focus = bdmp::render::run::resolve_focus(&scenario, options.focus.as_deref())?;
    let (w, h) = options.size.unwrap_or_else(|| {
        let [w, h] = scenario.render.size;
        // A window that fits a laptop screen, with the scenario's aspect.
        let scale = (1200.0 / f64::from(w.max(1))).min(1.0);
        ((f64::from(w) * scale).round() as u32, (f64::from(h) * scale).round() as u32)
    });
    let event_loop = EventLoop::new().map_err(|e| anyhow::anyhow!(no_display(&e.to_string())))?;
    let names = timeline.robot_names();
    let view = timeline.frame(0, 0).view;
    let mut app = App {
        player: Player {
            name: scenario.name.clone(),
            timeline,
            names,
            period: 0,
            focus,
            playing: false,
            speed: REAL_TIME,
            next_tick: None,
            view,
            home_view: view,
            help: false,
            aspect: f64::from(w) / f64::from(h.max(1)),
        },
        requested: (w.max(64), h.max(32) + SLIDER_PX),
        backend: options.backend.unwrap_or(BackendChoice::Auto),
        gpu: None,
        drawn: None,
        dirty: true,
        cursor: (0.0, 0.0),
        press: None,
        script: options.script.into(),
        wait_until: None,
        resizing: None,
        window_size: None,
        shown: false,
        error: None,
        saved: 0,
    };
    event_loop.run_app(&mut app).context("running the window")?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn no_display(why: &str) -> String {
    format!(
        "no display to open a window on ({why}); fix: run it on a desktop or under Xvfb \
         (`Xvfb :99 & DISPLAY=:99 bdmp view ...`), or draw off-screen with `bdmp run SCENARIO --frames` \
         or `bdmp run SCENARIO --video run.mp4`"
    )
}

/// Where playback stands and what is shown (no window state).
struct Player {
    name: String,
    timeline: Timeline,
    names: Vec<String>,
    period: usize,
    focus: usize,
    playing: bool,
    speed: usize,
    next_tick: Option<Instant>,
    /// The world panel's window (zoom and pan change it).
    view: ViewBounds,
    home_view: ViewBounds,
    help: bool,
    /// Width over height of the panels.
    aspect: f64,
}

impl Player {
    fn last(&self) -> usize {
        self.timeline.len() - 1
    }

    fn step(&mut self, n: i64) {
        self.period = (self.period as i64 + n).clamp(0, self.last() as i64) as usize;
    }

    fn tick_interval(&self) -> Duration {
        Duration::from_secs_f64((self.timeline.period_s / SPEEDS[self.speed]).max(1e-3))
    }

    fn frame(&self) -> FrameData {
        let mut frame = self.timeline.frame(self.period, self.focus);
        frame.view = self.view;
        frame
    }

    fn status(&self) -> String {
        let frame = self.timeline.frame(self.period, self.focus);
        format!(
            "bdmp view {}: t = {:.2} s, period {}/{}, focus {}, {}x, {}  (h: help)",
            self.name,
            frame.time_s,
            self.period,
            self.last(),
            self.names.get(self.focus).map_or("-", String::as_str),
            SPEEDS[self.speed],
            if self.playing { "playing" } else { "paused" }
        )
    }

    /// The scene the window shows: the frame of `w x h`, the slider under it, and the help
    /// overlay when `help`.
    fn scene(&self, w: u32, h: u32, help: bool) -> Result<Scene> {
        let mut scene = self.panels(w, h)?;
        scene.height_px = h + SLIDER_PX;
        let mut slider = Panel::new((0.0, h as f32, w as f32, SLIDER_PX as f32), (0.0, 1.0, 0.0, 1.0));
        slider.background = Some(Rgba::rgb(235, 235, 235));
        let (x0, x1) = slider_span(w);
        let fraction = if self.last() == 0 { 0.0 } else { self.period as f64 / self.last() as f64 };
        let to_world = |px: f64| px / f64::from(w);
        slider.items.push(Item::Line {
            points: vec![[to_world(x0), 0.5], [to_world(x1), 0.5]],
            width_px: 3.0,
            color: Rgba::rgb(150, 150, 150),
            dash: None,
            closed: false,
        });
        slider.items.push(Item::Marker {
            pos: [to_world(x0 + fraction * (x1 - x0)), 0.5],
            kind: MarkerKind::Dot,
            size_px: 14.0,
            color: Rgba::rgb(30, 90, 200),
        });
        scene.panels.push(slider);
        if help {
            let (bw, bh) = (380.0_f32.min(w as f32 / 2.0 - 20.0), 20.0 + 20.0 * HELP.len() as f32);
            let (bx, by) = (20.0, 20.0_f32.min((h as f32 - bh).max(0.0)));
            let mut panel = Panel::new((bx, by, bw.max(10.0), bh), (0.0, 1.0, 0.0, 1.0));
            panel.background = Some(Rgba::new(255, 255, 250, 235));
            for (i, (key, what)) in HELP.iter().enumerate() {
                for (dx, text) in [(12.0, key), (120.0, what)] {
                    panel.items.push(Item::Text {
                        pos: TextPos::Px([bx + dx, by + 10.0 + 20.0 * i as f32]),
                        text: (*text).to_string(),
                        size_px: 13.0,
                        color: Rgba::BLACK,
                        anchor: Anchor::TOP_LEFT,
                    });
                }
            }
            scene.panels.push(panel);
        }
        Ok(scene)
    }

    /// The two panels of `w x h`: the frame `bdmp run --frames` draws, or, for a saved run
    /// without decision records, the world panel and a note where the decision panel would be.
    fn panels(&self, w: u32, h: u32) -> Result<Scene> {
        let mut scene = frame_scene(&self.frame(), w, h)?;
        if !self.timeline.has_records() {
            let half = (w / 2) as f32;
            let mut note = Panel::new((half, 0.0, w as f32 - half, h as f32), (0.0, 1.0, 0.0, 1.0));
            note.background = Some(Rgba::rgb(245, 245, 245));
            let lines = [
                ("No decision records in this saved run:", 15.0),
                ("the decision panel needs a run written", 13.0),
                ("with `bdmp run SCENARIO --decisions`.", 13.0),
            ];
            for (i, (text, size_px)) in lines.into_iter().enumerate() {
                note.items.push(Item::Text {
                    pos: TextPos::Px([half + (w as f32 - half) / 2.0, h as f32 / 2.0 + 22.0 * (i as f32 - 1.0)]),
                    text: text.to_string(),
                    size_px,
                    color: Rgba::rgb(60, 60, 60),
                    anchor: Anchor::CENTER,
                });
            }
            scene.panels.truncate(1);
            scene.panels.push(note);
        }
        Ok(scene)
    }

    /// Zoom the world panel by `factor` (below 1: in) about the world point `at`.
    fn zoom(&mut self, factor: f64, at: [f64; 2]) {
        let (x0, x1, y0, y1) = self.view;
        let f = factor.clamp(0.2, 5.0);
        let v =
            (at[0] + (x0 - at[0]) * f, at[0] + (x1 - at[0]) * f, at[1] + (y0 - at[1]) * f, at[1] + (y1 - at[1]) * f);
        if v.1 - v.0 > 1e-3 && v.3 - v.2 > 1e-3 && v.1 - v.0 < 1e6 {
            self.view = v;
        }
    }
}

/// The slider track's ends, px.
fn slider_span(w: u32) -> (f64, f64) {
    (16.0, f64::from(w).max(40.0) - 16.0)
}

/// The panels' size and place in a window of `size`: the largest of width/height `aspect`
/// above the slider, centred.
fn layout(size: PhysicalSize<u32>, aspect: f64) -> ((u32, u32), (u32, u32)) {
    let avail_h = size.height.saturating_sub(SLIDER_PX).max(1);
    let mut w = size.width.max(2);
    let mut h = (f64::from(w) / aspect).floor() as u32;
    if h > avail_h {
        h = avail_h;
        w = ((f64::from(h) * aspect).floor() as u32).max(2);
    }
    let h = h.max(1);
    ((w, h), (size.width.saturating_sub(w) / 2, size.height.saturating_sub(h + SLIDER_PX) / 2))
}

/// The renderer and the window it presents into.
struct Gpu {
    window: Arc<Window>,
    renderer: Renderer,
    presenter: WindowPresenter,
}

/// What was last rendered: its size, where it sits in the window, its world panel's mapping,
/// and its pixels (what `s` saves).
struct Drawn {
    size: (u32, u32),
    origin: (u32, u32),
    world: Option<WorldToPixel>,
    image: RgbaImage,
    help: bool,
}

struct App {
    player: Player,
    requested: (u32, u32),
    backend: BackendChoice,
    gpu: Option<Gpu>,
    drawn: Option<Drawn>,
    dirty: bool,
    cursor: (f64, f64),
    /// Where the left button went down, and whether it has dragged since.
    press: Option<Press>,
    script: VecDeque<Action>,
    wait_until: Option<Instant>,
    /// A scripted `resize`: the size asked for and until when to wait for it.
    resizing: Option<(PhysicalSize<u32>, Instant)>,
    /// The window's inner size as its last `Resized` event gave it (at first: as created).
    window_size: Option<PhysicalSize<u32>>,
    /// A frame has been presented (scripts start after the first).
    shown: bool,
    error: Option<anyhow::Error>,
    saved: usize,
}

#[derive(Clone, Copy)]
enum Press {
    Slider,
    World { at: (f64, f64), dragged: bool },
    Other,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let (w, h) = self.requested;
        let attributes = Window::default_attributes()
            .with_title(self.player.status())
            .with_inner_size(PhysicalSize::new(w, h))
            .with_min_inner_size(PhysicalSize::new(64, 32 + SLIDER_PX));
        let window =
            Arc::new(event_loop.create_window(attributes).map_err(|e| anyhow::anyhow!(no_display(&e.to_string())))?);
        let display = Box::new(event_loop.owned_display_handle());
        let (renderer, mut presenter) = WindowPresenter::open(self.backend, display, Arc::clone(&window))?;
        note!("viewer: renderer {}", renderer.adapter_info());
        let size = window.inner_size();
        presenter.resize(&renderer, size.width, size.height)?;
        self.window_size = Some(size);
        self.gpu = Some(Gpu { window, renderer, presenter });
        self.dirty = true;
        if let Some(gpu) = &self.gpu {
            gpu.window.request_redraw();
        }
        Ok(())
    }

    /// Render (when anything changed) and present.
    fn redraw(&mut self) -> Result<Presented> {
        let Some(gpu) = self.gpu.as_mut() else { return Ok(Presented::Skipped) };
        let size = gpu.window.inner_size();
        let ((w, h), origin) = layout(size, self.player.aspect);
        let stale = self.drawn.as_ref().is_none_or(|d| d.size != (w, h) || d.origin != origin);
        if self.dirty || stale {
            gpu.renderer.check_image_size((w, h + SLIDER_PX))?;
            let scene = self.player.scene(w, h, self.player.help)?;
            let world = scene
                .panels
                .first()
                .and_then(|p| WorldToPixel::new(PixelRect::from_tuple(p.rect_px), p.world, p.equal_aspect).ok());
            let image = gpu.renderer.render(&scene)?;
            self.drawn = Some(Drawn { size: (w, h), origin, world, image, help: self.player.help });
            self.dirty = false;
            gpu.window.set_title(&self.player.status());
        }
        Ok(gpu.presenter.present(&gpu.renderer, origin)?)
    }

    /// Write the current frame (the panels as shown, without the slider or help) to `path`.
    fn save(&mut self, path: &Path) -> Result<()> {
        self.redraw()?;
        let Some(drawn) = self.drawn.as_ref() else { bail!("nothing drawn yet to save") };
        let (w, h) = drawn.size;
        let image = if drawn.help {
            let scene = self.player.panels(w, h)?;
            let Some(gpu) = self.gpu.as_mut() else { bail!("no window") };
            gpu.renderer.render(&scene)?
        } else {
            let row = w as usize * 4;
            RgbaImage { width: w, height: h, pixels: drawn.image.pixels[..row * h as usize].to_vec() }
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("cannot create folder {}", dir.display()))?;
        }
        write_png_atomic(path, &image, png::Compression::Fast)?;
        let focus = self.player.names.get(self.player.focus).map_or("-", String::as_str);
        say!("saved {} (period {}, focus {focus}, {}x{})", path.display(), self.player.period, w, h);
        Ok(())
    }

    fn changed(&mut self) {
        self.dirty = true;
        if let Some(gpu) = &self.gpu {
            gpu.window.request_redraw();
        }
    }

    fn set_playing(&mut self, on: bool) {
        self.player.playing = on;
        self.player.next_tick = on.then(|| Instant::now() + self.player.tick_interval());
        if on && self.player.period == self.player.last() {
            self.player.period = 0;
        }
        self.changed();
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, key: &Key) -> Result<()> {
        match key {
            Key::Named(NamedKey::Space) => self.set_playing(!self.player.playing),
            Key::Named(NamedKey::ArrowRight) => {
                self.player.step(1);
                self.changed();
            }
            Key::Named(NamedKey::ArrowLeft) => {
                self.player.step(-1);
                self.changed();
            }
            Key::Named(NamedKey::Home) => {
                self.player.period = 0;
                self.changed();
            }
            Key::Named(NamedKey::End) => {
                self.player.period = self.player.last();
                self.changed();
            }
            Key::Named(NamedKey::Escape) => event_loop.exit(),
            Key::Character(c) => match c.as_str() {
                "+" | "=" => {
                    self.player.speed = (self.player.speed + 1).min(SPEEDS.len() - 1);
                    self.changed();
                }
                "-" | "_" => {
                    self.player.speed = self.player.speed.saturating_sub(1);
                    self.changed();
                }
                "h" | "H" | "?" => {
                    self.player.help = !self.player.help;
                    self.changed();
                }
                "0" => {
                    self.player.view = self.player.home_view;
                    self.changed();
                }
                "s" | "S" => {
                    self.saved += 1;
                    let path = PathBuf::from(format!("{}_period{:05}.png", self.player.name, self.player.period));
                    self.save(&path)?;
                }
                "q" | "Q" => event_loop.exit(),
                _ => {}
            },
            _ => {}
        }
        Ok(())
    }

    /// The world point under the cursor, if it is over the world panel.
    fn world_at(&self, (x, y): (f64, f64)) -> Option<[f64; 2]> {
        let drawn = self.drawn.as_ref()?;
        let m = drawn.world?;
        let (px, py) = (x - f64::from(drawn.origin.0), y - f64::from(drawn.origin.1));
        let r = m.rect;
        let inside =
            px >= f64::from(r.x) && px <= f64::from(r.x + r.w) && py >= f64::from(r.y) && py <= f64::from(r.y + r.h);
        inside.then(|| [(px - m.origin_px_x) / m.px_per_unit_x, (m.origin_px_y - py) / m.px_per_unit_y])
    }

    /// Whether `(x, y)` is over the slider; the period there.
    fn slider_at(&self, (x, y): (f64, f64)) -> Option<usize> {
        let drawn = self.drawn.as_ref()?;
        let (w, h) = drawn.size;
        let top = f64::from(drawn.origin.1 + h);
        if y < top || y > top + f64::from(SLIDER_PX) {
            return None;
        }
        Some(self.slider_period(x, w))
    }

    fn slider_period(&self, x: f64, w: u32) -> usize {
        let origin = self.drawn.as_ref().map_or(0.0, |d| f64::from(d.origin.0));
        let (x0, x1) = slider_span(w);
        let f = ((x - origin - x0) / (x1 - x0)).clamp(0.0, 1.0);
        (f * self.player.last() as f64).round() as usize
    }

    /// Focus the robot under the cursor (within its body, or 8 px of its centre).
    fn click(&mut self, at: (f64, f64)) {
        let (Some(p), Some(scale)) = (self.world_at(at), self.drawn.as_ref().and_then(|d| d.world)) else { return };
        let frame = self.player.frame();
        let pick = frame
            .robots
            .iter()
            .enumerate()
            .map(|(i, r)| (i, bdmp::math::hypot(r.position[0] - p[0], r.position[1] - p[1]), r.radius_m))
            .filter(|(_, d, radius)| *d <= radius.max(8.0 / scale.px_per_unit_x))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _, _)) = pick {
            self.player.focus = i;
            self.changed();
        }
    }

    /// Run scripted actions until one waits or the script ends.
    fn run_script(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        if !self.shown || self.script.is_empty() {
            return Ok(());
        }
        if let Some(until) = self.wait_until {
            if Instant::now() < until {
                return Ok(());
            }
            self.wait_until = None;
        }
        if let Some((size, deadline)) = self.resizing {
            if self.window_size == Some(size) {
                self.resizing = None;
            } else if Instant::now() < deadline {
                return Ok(());
            } else {
                let now = self.window_size.map_or("?".into(), |s| format!("{}x{}", s.width, s.height));
                bail!(
                    "script: the window did not take the size {}x{} within {} s (it is {now}): the window manager \
                     refused or changed it; fix: ask for a size that fits the screen (under Xvfb: its -screen size)",
                    size.width,
                    size.height,
                    RESIZE_WAIT.as_secs()
                );
            }
        }
        while let Some(action) = self.script.pop_front() {
            match action {
                Action::Step(n) => self.player.step(n),
                Action::Goto(p) => self.player.period = p.unwrap_or(usize::MAX).min(self.player.last()),
                Action::Focus(name) => {
                    self.player.focus = self.player.names.iter().position(|n| *n == name).with_context(|| {
                        format!("script: no robot named {name:?}; fix: use one of {:?}", self.player.names)
                    })?;
                }
                Action::Play(on) => self.set_playing(on),
                Action::Speed(x) => {
                    self.player.speed = SPEEDS.iter().position(|s| *s >= x).unwrap_or(SPEEDS.len() - 1);
                }
                Action::Help => self.player.help = !self.player.help,
                Action::Save(path) => {
                    self.dirty = true;
                    self.save(&path)?;
                }
                Action::Quit => {
                    event_loop.exit();
                    return Ok(());
                }
                Action::Wait(ms) => {
                    self.changed();
                    self.wait_until = Some(Instant::now() + Duration::from_millis(ms));
                    return Ok(());
                }
                Action::Input(input) => {
                    if input.is_pointer() {
                        // The mouse acts on what the window shows: bring it up to date first,
                        // as it is between a person's events.
                        self.redraw()?;
                    }
                    self.input(event_loop, input)?;
                    if event_loop.exiting() {
                        return Ok(());
                    }
                    continue;
                }
                Action::Resize(w, h) => {
                    let size = PhysicalSize::new(w, h);
                    let Some(gpu) = self.gpu.as_ref() else { bail!("script: resize before the window opened") };
                    if self.window_size == Some(size) {
                        continue;
                    }
                    match gpu.window.request_inner_size(size) {
                        // Applied at once (some platforms): no Resized event may follow.
                        Some(now) => self.input(event_loop, Input::Resized(now))?,
                        // Asked of the display server (X11): the Resized event brings it.
                        None => {
                            self.resizing = Some((size, Instant::now() + RESIZE_WAIT));
                            return Ok(());
                        }
                    }
                }
            }
            self.dirty = true;
        }
        self.changed();
        Ok(())
    }

    /// One input event, from the window ([`Input::from_window_event`]) or from a script: the
    /// one place keys, the mouse and resizes act.
    fn input(&mut self, event_loop: &ActiveEventLoop, input: Input) -> Result<()> {
        match input {
            Input::CloseRequested => event_loop.exit(),
            Input::Resized(size) => {
                self.window_size = Some(size);
                if let Some(gpu) = self.gpu.as_mut() {
                    gpu.presenter.resize(&gpu.renderer, size.width, size.height)?;
                }
                self.changed();
            }
            Input::Key(key) => self.key(event_loop, &key)?,
            Input::CursorMoved(x, y) => {
                let (dx, dy) = (x - self.cursor.0, y - self.cursor.1);
                self.cursor = (x, y);
                match self.press {
                    Some(Press::Slider) => {
                        if let Some(w) = self.drawn.as_ref().map(|d| d.size.0) {
                            self.player.period = self.slider_period(x, w);
                            self.changed();
                        }
                    }
                    Some(Press::World { at, dragged }) => {
                        let far = bdmp::math::hypot(x - at.0, y - at.1) > 4.0;
                        if let (true, Some(m)) = (dragged || far, self.drawn.as_ref().and_then(|d| d.world)) {
                            let (ex, ey) = (dx / m.px_per_unit_x, dy / m.px_per_unit_y);
                            let v = self.player.view;
                            self.player.view = (v.0 - ex, v.1 - ex, v.2 + ey, v.3 + ey);
                            self.press = Some(Press::World { at, dragged: true });
                            self.changed();
                        }
                    }
                    _ => {}
                }
            }
            Input::LeftButton(true) => {
                self.press = Some(if let Some(p) = self.slider_at(self.cursor) {
                    self.player.period = p;
                    self.changed();
                    Press::Slider
                } else if self.world_at(self.cursor).is_some() {
                    Press::World { at: self.cursor, dragged: false }
                } else {
                    Press::Other
                });
            }
            Input::LeftButton(false) => {
                if let Some(Press::World { dragged: false, .. }) = self.press {
                    self.click(self.cursor);
                }
                self.press = None;
            }
            Input::Wheel(lines) => {
                if let Some(at) = self.world_at(self.cursor) {
                    self.player.zoom(bdmp::math::powf(0.85, lines), at);
                    self.changed();
                }
            }
        }
        Ok(())
    }

    fn handle(&mut self, event_loop: &ActiveEventLoop, event: WindowEvent) -> Result<()> {
        if let WindowEvent::RedrawRequested = event {
            let shown = self.redraw()? == Presented::Shown;
            self.shown |= shown;
        } else if let Some(input) = Input::from_window_event(&event) {
            self.input(event_loop, input)?;
        }
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_none() {
            if let Err(e) = self.open(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if let Err(e) = self.handle(event_loop, event) {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if bdmp::interrupt::requested() {
            event_loop.exit();
            return;
        }
        if let Err(e) = self.run_script(event_loop) {
            self.fail(event_loop, e);
            return;
        }
        let now = Instant::now();
        if let (true, Some(next)) = (self.player.playing, self.player.next_tick) {
            if now >= next {
                let interval = self.player.tick_interval();
                let behind = ((now - next).as_secs_f64() / interval.as_secs_f64()).floor() as i64;
                self.player.step(1 + behind);
                self.player.next_tick = Some(next + interval * (1 + behind as u32));
                if self.player.period == self.player.last() {
                    self.player.playing = false;
                    self.player.next_tick = None;
                }
                self.changed();
            }
        }
        let wake = [self.player.next_tick, self.wait_until]
            .into_iter()
            .flatten()
            .min()
            .or_else(|| (!self.shown || !self.script.is_empty()).then(|| now + Duration::from_millis(20)));
        event_loop.set_control_flow(match wake {
            Some(t) => ControlFlow::WaitUntil(t),
            None => ControlFlow::Wait,
        });
    }
}
