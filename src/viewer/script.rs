//! Scripted viewer sessions (`bdmp view --script FILE`, or the flags `--step`, `--focus`,
//! `--screenshot`, `--quit`): one command a line, `#` starts a comment.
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
//! quit            # close the window (the session ends here anyway after the last line)
//! ```
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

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
        let action = match word {
            "step" => Action::Step(if rest.is_empty() { 1 } else { number("a whole number of periods")? as i64 }),
            "goto" if rest == "end" => Action::Goto(None),
            "goto" => Action::Goto(Some(number("a period number or `end`")?.max(0.0) as usize)),
            "focus" if !rest.is_empty() => Action::Focus(rest.to_string()),
            "play" => Action::Play(true),
            "pause" => Action::Play(false),
            "speed" => Action::Speed(number("a speed, e.g. 2")?),
            "wait" => Action::Wait(number("milliseconds")?.max(0.0) as u64),
            "help" => Action::Help,
            "save" if !rest.is_empty() => Action::Save(PathBuf::from(rest)),
            "quit" => Action::Quit,
            _ => bail!(
                "{}: unknown command; fix: use step N, goto N|end, focus NAME, play, pause, speed X, wait MS, help, \
                 save FILE, quit",
                at()
            ),
        };
        actions.push(action);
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
}
