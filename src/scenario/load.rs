//! Loading a scenario file: TOML parse, then validation, with every problem located.

use super::error::{Problem, ScenarioError};
use super::locate::{line_column, path_string, SourceIndex};
use super::model::Scenario;
use super::validate::validate;
use std::path::{Path, PathBuf};

/// Reads, parses and validates a scenario file.
pub fn load_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let bytes = std::fs::read(path).map_err(|source| ScenarioError::Read { file: path.to_path_buf(), source })?;
    parse_bytes(&bytes, path)
}

/// Parses and validates the bytes of a scenario file (which must be UTF-8); `file` is used in
/// messages only.
pub fn parse_bytes(bytes: &[u8], file: &Path) -> Result<Scenario, ScenarioError> {
    match std::str::from_utf8(bytes) {
        Ok(source) => parse_str(source, file),
        Err(e) => {
            // Locate the first byte that is not UTF-8 in the text before it.
            let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
            let (line, column) = line_column(valid, valid.len());
            let problem = Problem {
                key: String::new(),
                line,
                column,
                message: format!("byte 0x{:02x} is not UTF-8 text", bytes[e.valid_up_to()]),
                hint: "save the file as UTF-8 (TOML files must be UTF-8); remove or retype the character here".into(),
            };
            Err(invalid(file, vec![problem]))
        }
    }
}

/// Parses and validates scenario text; `file` is used in messages only.
pub fn parse_str(source: &str, file: &Path) -> Result<Scenario, ScenarioError> {
    let index = SourceIndex::new(source);
    let scenario: Scenario = match toml::from_str(source) {
        Ok(s) => s,
        Err(e) => {
            let offset = e.span().map_or(0, |s| s.start);
            let (line, column) = line_column(source, offset);
            let message = e.message().trim().to_string();
            // A key missing from the top level comes with an empty span at the start: it is
            // not the first key's problem (that key was named here), and below a header the
            // key would belong to that table.
            let top_level = e.span().is_some_and(|s| s.is_empty() && s.start == 0);
            let (key, hint) = if top_level && message.contains("missing field") {
                let hint = "add the missing key at the top of the file, above the first [table] or [[table]] header \
                            (a key below a header belongs to that table)";
                (String::new(), hint.to_string())
            } else {
                (path_string(&index.path_at(offset)), hint_for(&message))
            };
            return Err(invalid(file, vec![Problem { key, line, column, message, hint }]));
        }
    };
    let problems = validate(&scenario, &index);
    if problems.is_empty() {
        Ok(scenario)
    } else {
        Err(invalid(file, problems))
    }
}

fn invalid(file: &Path, problems: Vec<Problem>) -> ScenarioError {
    ScenarioError::Invalid { file: PathBuf::from(file), problems }
}

fn hint_for(message: &str) -> String {
    let m = message.to_ascii_lowercase();
    let hint = if m.contains("unknown field") {
        "remove this key or correct its spelling (the README lists every key)"
    } else if m.contains("unknown variant") {
        "use one of the values listed in the message"
    } else if m.contains("missing field") {
        "add the missing key"
    } else if m.contains("invalid type") || m.contains("invalid length") {
        "give a value of the type the message asks for (numbers like 1.0, points like [x, y])"
    } else if m.contains("duplicate key") {
        "keep one of the two definitions"
    } else {
        "fix the TOML syntax at this position"
    };
    hint.to_string()
}
