//! Progress as plain lines, for logs and pipes.

use super::Progress;
use std::io::Write;

/// Prints `label: done/total unit (p%)` each time another tenth of the work is done (every
/// 100 steps when the total is unknown), and one line at the end.
#[derive(Debug)]
pub struct LineProgress<W: Write> {
    label: String,
    unit: String,
    total: Option<u64>,
    done: u64,
    printed_step: u64,
    out: W,
}

impl<W: Write> LineProgress<W> {
    /// Lines for `label`, counted in `unit`, out of `total`, written to `out`.
    pub fn new(label: &str, unit: &str, total: Option<u64>, out: W) -> LineProgress<W> {
        LineProgress { label: label.to_string(), unit: unit.to_string(), total, done: 0, printed_step: 0, out }
    }

    /// The writer (to read back what was printed in a test).
    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<W: Write> Progress for LineProgress<W> {
    fn set_position(&mut self, done: u64) {
        self.done = done;
        let (step, line) = match self.total {
            Some(total) if total > 0 => {
                let step = (10 * done.min(total) / total).min(9);
                let percent = 100 * done.min(total) / total;
                (step, format!("{}: {done}/{total} {} ({percent}%)", self.label, self.unit))
            }
            _ => (done / 100, format!("{}: {done} {}", self.label, self.unit)),
        };
        if step > self.printed_step {
            self.printed_step = step;
            let _ = writeln!(self.out, "{line}");
        }
    }

    fn finish(&mut self, message: &str) {
        let _ = writeln!(self.out, "{}: {} {}, {message}", self.label, self.done, self.unit);
        let _ = self.out.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_per_tenth_and_one_at_the_end() {
        let mut p = LineProgress::new("encode", "frames", Some(50), Vec::new());
        for i in 1..=50 {
            p.set_position(i);
        }
        p.finish("done");
        let text = String::from_utf8(p.into_inner()).expect("utf-8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 10, "9 tenths and the end: {text}");
        assert_eq!(lines[0], "encode: 5/50 frames (10%)", "first tenth");
        assert_eq!(lines[9], "encode: 50 frames, done", "the end");
    }
}
