//! Scenario errors: each problem says what is wrong, where (file, key, line:column) and how to
//! fix it.

use std::fmt;
use std::path::PathBuf;

/// A number as a message shows it: as `{}` writes it, except where that takes more than a few
/// digits (from 1e16 on, and below 1e-5 but not 0), in exponent form (`1e300`, not 301 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && a != 0.0 && !(1e-5..1e16).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// One thing wrong with a scenario file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The key path, e.g. `robots[1].radius_m` (empty for the whole document).
    pub key: String,
    /// 1-based line of the offending text (0 when unknown).
    pub line: usize,
    /// 1-based column of the offending text (0 when unknown).
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub hint: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let key = if self.key.is_empty() { "(document)" } else { &self.key };
        write!(f, "{}:{}: `{}`: {}; fix: {}", self.line, self.column, key, self.message, self.hint)
    }
}

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {file}: {source}; fix: check the path and its permissions")]
    Read {
        /// The file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file was read but is not a valid scenario.
    #[error("{}", format_problems(file, problems))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// Every problem found, in file order.
        problems: Vec<Problem>,
    },
}

fn format_problems(file: &std::path::Path, problems: &[Problem]) -> String {
    let mut s = format!(
        "{} is not a valid scenario ({} problem{}):",
        file.display(),
        problems.len(),
        if problems.len() == 1 { "" } else { "s" }
    );
    for p in problems {
        s.push_str(&format!("\n  {}:{p}", file.display()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::Shown;

    #[test]
    fn a_number_is_shown_in_a_few_digits_whatever_its_size() {
        let shown = |x: f64| Shown(x).to_string();
        // As `{}` writes them where that is short (the limits' own values among them).
        for (x, s) in
            [(0.0, "0"), (-0.0, "-0"), (0.1, "0.1"), (40.0, "40"), (1e6, "1000000"), (-2.5, "-2.5"), (1e-4, "0.0001")]
        {
            assert_eq!(shown(x), s, "{x:?}");
        }
        // In exponent form where `{}` takes hundreds of digits.
        for (x, s) in [(1e300, "1e300"), (-1e300, "-1e300"), (1e16, "1e16"), (1e-320, "1e-320"), (2.5e-7, "2.5e-7")] {
            assert_eq!(shown(x), s, "{x:?}");
        }
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(f64::INFINITY), "inf");
        for x in [f64::MAX, -f64::MAX, f64::MIN_POSITIVE, 5e-324, 123456.789, 9.999e15] {
            let s = shown(x);
            assert!(s.len() <= 24, "{x:?} shown as {s}");
            assert_eq!(s.parse::<f64>().expect("a number"), x, "{x:?} shown as {s}: the same value");
        }
    }
}
