//! The viewer's input events. The window's own (winit's `WindowEvent`, converted by
//! [`Input::from_window_event`]) and those a script injects (`key`, `click`, `drag`, `wheel`,
//! `move`: [`super::script`]) go through one handler, `App::input`, so that a scripted session
//! exercises the code a person's keys and mouse do.
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::keyboard::{Key, NamedKey, SmolStr};

/// Pixels of a touchpad's scroll that count as one wheel line.
const PIXELS_PER_LINE: f64 = 40.0;

/// One input event.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Input {
    /// A key went down (its logical key, what the keyboard layout makes of it).
    Key(Key),
    /// The cursor is at `(x, y)`, window pixels from the top left.
    CursorMoved(f64, f64),
    /// The left button went down (`true`) or up.
    LeftButton(bool),
    /// The wheel turned by this many lines (positive: away from the user; zooms in).
    Wheel(f64),
    /// The window's inner size is now this.
    Resized(PhysicalSize<u32>),
    /// The window was asked to close.
    CloseRequested,
}

impl Input {
    /// The input a window event is, if the viewer acts on it (key releases, other buttons and
    /// the rest are not inputs).
    pub(crate) fn from_window_event(event: &WindowEvent) -> Option<Input> {
        match event {
            WindowEvent::CloseRequested => Some(Input::CloseRequested),
            WindowEvent::Resized(size) => Some(Input::Resized(*size)),
            WindowEvent::KeyboardInput { event, .. } => {
                (event.state == ElementState::Pressed).then(|| Input::Key(event.logical_key.clone()))
            }
            WindowEvent::CursorMoved { position, .. } => Some(Input::CursorMoved(position.x, position.y)),
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => {
                Some(Input::LeftButton(*state == ElementState::Pressed))
            }
            WindowEvent::MouseWheel { delta, .. } => Some(Input::Wheel(match delta {
                MouseScrollDelta::LineDelta(_, y) => f64::from(*y),
                MouseScrollDelta::PixelDelta(p) => p.y / PIXELS_PER_LINE,
            })),
            _ => None,
        }
    }

    /// Whether the event is the mouse's (it acts on what the window shows at the cursor).
    pub(crate) fn is_pointer(&self) -> bool {
        matches!(self, Input::CursorMoved(..) | Input::LeftButton(_) | Input::Wheel(_))
    }
}

/// The key a script names: `space`, `right`, `left`, `up`, `down`, `home`, `end`, `esc` (or
/// `escape`), `plus`, `minus`, in any case, or one character (`s`, `h`, `0`, `q`, `+`, `-`, ...).
pub(crate) fn key_named(name: &str) -> Option<Key> {
    let named = match name.to_ascii_lowercase().as_str() {
        "space" => NamedKey::Space,
        "right" => NamedKey::ArrowRight,
        "left" => NamedKey::ArrowLeft,
        "up" => NamedKey::ArrowUp,
        "down" => NamedKey::ArrowDown,
        "home" => NamedKey::Home,
        "end" => NamedKey::End,
        "esc" | "escape" => NamedKey::Escape,
        "plus" => return Some(Key::Character(SmolStr::new("+"))),
        "minus" => return Some(Key::Character(SmolStr::new("-"))),
        _ => {
            let mut chars = name.chars();
            return match (chars.next(), chars.next()) {
                (Some(c), None) => Some(Key::Character(SmolStr::new(c.to_string()))),
                _ => None,
            };
        }
    };
    Some(Key::Named(named))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_by_name_and_by_character() {
        assert_eq!(key_named("End"), Some(Key::Named(NamedKey::End)));
        assert_eq!(key_named("SPACE"), Some(Key::Named(NamedKey::Space)));
        assert_eq!(key_named("plus"), Some(Key::Character(SmolStr::new("+"))));
        assert_eq!(key_named("0"), Some(Key::Character(SmolStr::new("0"))));
        assert_eq!(key_named("S"), Some(Key::Character(SmolStr::new("S"))));
        assert_eq!(key_named("pgup"), None);
        assert_eq!(key_named(""), None);
    }
}
