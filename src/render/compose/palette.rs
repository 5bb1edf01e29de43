//! Colours per obstacle and robot, shared by the world panel and the decision panel so that
//! an obstacle's DLs have the obstacle's colour.
use crate::render::draw::Rgba;

/// The focus robot's colour.
pub(super) const FOCUS_COLOR: Rgba = Rgba::rgb(31, 119, 180);

/// Colours for everything else (matplotlib's tab10 without the focus blue).
const COLORS: [Rgba; 9] = [
    Rgba::rgb(255, 127, 14),
    Rgba::rgb(44, 160, 44),
    Rgba::rgb(214, 39, 40),
    Rgba::rgb(148, 103, 189),
    Rgba::rgb(140, 86, 75),
    Rgba::rgb(227, 119, 194),
    Rgba::rgb(127, 127, 127),
    Rgba::rgb(188, 189, 34),
    Rgba::rgb(23, 190, 207),
];

/// A colour per name: obstacles in scene order, then the robots other than the focus robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Palette {
    names: Vec<String>,
    focus: String,
}

impl Palette {
    /// The palette of a scene with these obstacle and robot names and this focus robot.
    pub fn new<'a>(
        obstacles: impl IntoIterator<Item = &'a str>,
        robots: impl IntoIterator<Item = &'a str>,
        focus: &str,
    ) -> Palette {
        let mut names: Vec<String> = obstacles.into_iter().map(str::to_string).collect();
        names.extend(robots.into_iter().filter(|r| *r != focus).map(str::to_string));
        Palette { names, focus: focus.to_string() }
    }

    /// The colour of obstacle or robot `name` (grey for a name the scene does not hold).
    pub fn color(&self, name: &str) -> Rgba {
        if name == self.focus {
            return FOCUS_COLOR;
        }
        match self.names.iter().position(|n| n == name) {
            Some(i) => COLORS[i % COLORS.len()],
            None => Rgba::rgb(100, 100, 100),
        }
    }
}
