//! The font families a draw list can ask for: only fonts bundled with the program (the `dejavu`
//! crate), never a system font, so that every machine draws the same glyphs.

/// The family of every text of a scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FontFamily {
    /// DejaVu Sans (the default).
    #[default]
    Sans,
    /// DejaVu Serif.
    Serif,
}

impl FontFamily {
    /// Every family, with the name a scenario's `[render] font` gives it.
    pub const ALL: [(FontFamily, &'static str); 2] =
        [(FontFamily::Sans, "DejaVu Sans"), (FontFamily::Serif, "DejaVu Serif")];

    /// The family named `name` (`"DejaVu Sans"`, `"DejaVu Serif"`; also `"sans"`, `"serif"`),
    /// case-insensitive.
    pub fn parse(name: &str) -> Option<FontFamily> {
        let name = name.trim().to_ascii_lowercase();
        match name.as_str() {
            "dejavu sans" | "sans" | "sans-serif" => Some(FontFamily::Sans),
            "dejavu serif" | "serif" => Some(FontFamily::Serif),
            _ => None,
        }
    }

    /// The font's family name.
    pub fn name(self) -> &'static str {
        match self {
            FontFamily::Sans => "DejaVu Sans",
            FontFamily::Serif => "DejaVu Serif",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for (family, name) in FontFamily::ALL {
            assert_eq!(FontFamily::parse(name), Some(family));
            assert_eq!(family.name(), name);
        }
        assert_eq!(FontFamily::parse("Comic Sans"), None);
    }
}
