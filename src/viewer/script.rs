//! Scripted viewer sessions (`bdmp view --script FILE`, or the flags `--step`, `--focus`,
//! `--screenshot`, `--quit`): one command a line, `#` starts a comment. The script starts once
//! the window shows its first frame; after its last line the window stays open (for a person)
//! unless the script closed it (`quit`, `key q`).
//!
//! Actions, acting on the player directly:
//!
//! ```text
//! focus R2        # the decision panel shows robot R2
//! step 20         # 20 periods forward (negative: back)
//! goto 0          # period 0 (the first); `goto end` the last
//! play            # start playing; `pause` stops
//! speed 4         # playback speed, periods per planning period (0.25 to 16)
//! wait 500        # let the window run for 500 ms (playing, redrawing)
//! help            # show or hide the help overlay
//! save shot.png   # write the current frame as PNG
//! quit            # close the window
//! ```
//!
//! Input events, handled by the same code as the window's own keys and mouse
//! ([`super::input::Input`]); coordinates are window pixels from the top left, as the window
//! showed them when the event comes:
//!
//! ```text
//! key right              # a key: space, right, left, up, down, home, end, esc, plus, minus,
//!                        # or one character (s, h, 0, q, +, -)
//! click 200 150          # move there, press and release the left button
//! drag 200 150 260 180   # press at the first point, move in 8 steps, release at the second
//! wheel 200 150 3        # move there, turn the wheel 3 lines (negative: the other way)
//! move 200 150           # move the cursor (dragging if the button is down)
//! resize 1000 600        # ask the window for this inner size and wait until it has it
//! ```
use super::input::{key_named, Input};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// Cursor moves of a `drag`, the last at its end point.
const DRAG_STEPS: u32 = 8;
/// The smallest window `resize` asks for (the window's own minimum).
pub(crate) const MIN_WINDOW: (u32, u32) = (64, 60);

/// One scripted action.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Action {
    Step(i64),
    Goto(Option<usize>),
    Focus(String),
    Play(bool),
    Speed(f64),
    Wait(u64),
    Help,
    Save(PathBuf),
    Quit,
    /// An input event, handled as the window's own.
    Input(Input),
    /// Ask the window for this inner size; the script goes on once the window has it.
    Resize(u32, u32),
}

/// Parse a script's text; `origin` names it in errors.
pub(crate) fn parse(text: &str, origin: &str) -> Result<Vec<Action>> {
    let mut actions = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let (word, rest) = line.split_once(char::is_whitespace).map_or((line, ""), |(w, r)| (w, r.trim()));
        let at = || format!("{origin} line {}: `{line}`", n + 1);
        let number = |what: &str| -> Result<f64> {
            rest.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| format!("{}: `{word}` takes {what}", at()))
        };
        // `count` numbers, e.g. the pixel coordinates of `click X Y`.
        let numbers = |count: usize, what: &str| -> Result<Vec<f64>> {
            let v: Vec<f64> = rest.split_whitespace().filter_map(|t| t.parse::<f64>().ok()).collect();
            if v.len() != count || rest.split_whitespace().count() != count || v.iter().any(|x| !x.is_finite()) {
                bail!("{}: `{word}` takes {what}", at());
            }
            Ok(v)
        };
        let mv = |x: f64, y: f64| Action::Input(Input::CursorMoved(x, y));
        match word {
            "step" => actions.push(Action::Step(if rest.is_empty() {
                1
            } else {
                number("a whole number of periods")? as i64
            })),
            "goto" if rest == "end" => actions.push(Action::Goto(None)),
            "goto" => actions.push(Action::Goto(Some(number("a period number or `end`")?.max(0.0) as usize))),
            "focus" if !rest.is_empty() => actions.push(Action::Focus(rest.to_string())),
            "play" => actions.push(Action::Play(true)),
            "pause" => actions.push(Action::Play(false)),
            "speed" => actions.push(Action::Speed(number("a speed, e.g. 2")?)),
            "wait" => actions.push(Action::Wait(number("milliseconds")?.max(0.0) as u64)),
            "help" => actions.push(Action::Help),
            "save" if !rest.is_empty() => actions.push(Action::Save(PathBuf::from(rest))),
            "quit" => actions.push(Action::Quit),
            "key" => {
                let key = key_named(rest).with_context(|| {
                    format!(
                        "{}: unknown key; fix: name one of space, right, left, up, down, home, end, esc, plus, minus, \
                         or give one character (s, h, 0, q, ...)",
                        at()
                    )
                })?;
                actions.push(Action::Input(Input::Key(key)));
            }
            "move" => {
                let v = numbers(2, "the pixel X Y")?;
                actions.push(mv(v[0], v[1]));
            }
            "click" => {
                let v = numbers(2, "the pixel X Y")?;
                actions.extend([
                    mv(v[0], v[1]),
                    Action::Input(Input::LeftButton(true)),
                    Action::Input(Input::LeftButton(false)),
                ]);
            }
            "drag" => {
                let v = numbers(4, "the pixels X1 Y1 X2 Y2")?;
                actions.extend([mv(v[0], v[1]), Action::Input(Input::LeftButton(true))]);
                for i in 1..=DRAG_STEPS {
                    let f = f64::from(i) / f64::from(DRAG_STEPS);
                    actions.push(mv(v[0] + f * (v[2] - v[0]), v[1] + f * (v[3] - v[1])));
                }
                actions.push(Action::Input(Input::LeftButton(false)));
            }
            "wheel" => {
                let v = numbers(3, "the pixel X Y and the lines to turn")?;
                actions.extend([mv(v[0], v[1]), Action::Input(Input::Wheel(v[2]))]);
            }
            "resize" => {
                let v = numbers(2, "the window's inner WIDTH HEIGHT in pixels")?;
                let (w, h) = (v[0], v[1]);
                if w < f64::from(MIN_WINDOW.0) || h < f64::from(MIN_WINDOW.1) || w > 16384.0 || h > 16384.0 {
                    bail!(
                        "{}: the window can be {}x{} to 16384x16384 pixels; fix: give a size in that range",
                        at(),
                        MIN_WINDOW.0,
                        MIN_WINDOW.1
                    );
                }
                actions.push(Action::Resize(w.round() as u32, h.round() as u32));
            }
            _ => bail!(
                "{}: unknown command; fix: use step N, goto N|end, focus NAME, play, pause, speed X, wait MS, help, \
                 save FILE, quit, or an input event: key NAME, click X Y, drag X1 Y1 X2 Y2, wheel X Y LINES, \
                 move X Y, resize W H",
                at()
            ),
        }
    }
    Ok(actions)
}

/// Read and parse the script file at `path`.
pub(crate) fn read(path: &Path) -> Result<Vec<Action>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the viewer script {}; fix: give an existing file", path.display()))?;
    parse(&text, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use winit::keyboard::{Key, NamedKey};

    #[test]
    fn commands_parse_and_unknown_ones_name_the_line() {
        let actions = parse("focus R2\nstep 20 # on\n\nsave a.png\ngoto end\nquit\n", "s").unwrap();
        assert_eq!(
            actions,
            vec![
                Action::Focus("R2".into()),
                Action::Step(20),
                Action::Save("a.png".into()),
                Action::Goto(None),
                Action::Quit
            ]
        );
        let e = parse("step\njump 3\n", "s").unwrap_err().to_string();
        assert!(e.contains("s line 2"), "{e}");
    }

    #[test]
    fn input_events_expand_to_what_the_window_would_send() {
        let actions = parse("key End\nclick 10 20\nwheel 5 6 -2\nresize 900 500\n", "s").unwrap();
        let input = Action::Input;
        assert_eq!(
            actions,
            vec![
                input(Input::Key(Key::Named(NamedKey::End))),
                input(Input::CursorMoved(10.0, 20.0)),
                input(Input::LeftButton(true)),
                input(Input::LeftButton(false)),
                input(Input::CursorMoved(5.0, 6.0)),
                input(Input::Wheel(-2.0)),
                Action::Resize(900, 500),
            ]
        );
        let drag = parse("drag 0 0 80 -40", "s").unwrap();
        assert_eq!(drag.len(), 2 + DRAG_STEPS as usize + 1);
        assert_eq!(drag[1], input(Input::LeftButton(true)));
        assert_eq!(drag[2], input(Input::CursorMoved(10.0, -5.0)));
        assert_eq!(drag[drag.len() - 2], input(Input::CursorMoved(80.0, -40.0)));
        assert_eq!(drag[drag.len() - 1], input(Input::LeftButton(false)));
        for (bad, says) in [
            ("key pgup", "unknown key"),
            ("click 10", "takes the pixel X Y"),
            ("click 10 y", "takes the pixel X Y"),
            ("wheel 1 2", "takes the pixel X Y and the lines"),
            ("drag 1 2 3 4 5", "X1 Y1 X2 Y2"),
            ("resize 10 10", "can be 64x60 to"),
        ] {
            let e = parse(&format!("step 1\n{bad}\n"), "s").unwrap_err().to_string();
            assert!(e.contains("s line 2") && e.contains(says), "{bad}: {e}");
        }
    }
}
