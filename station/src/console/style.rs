//! The colours and words the console's components share.

use ratatui::style::{Color, Style};
use rsu::LightState;

/// Each car's colour, in the order of their names.
pub const CAR_COLOURS: [Color; 6] = [
    Color::Cyan,
    Color::Magenta,
    Color::Yellow,
    Color::Blue,
    Color::LightGreen,
    Color::LightRed,
];

/// A light state's colour.
pub fn light_style(s: LightState) -> Style {
    match s {
        LightState::Green => Style::new().fg(Color::Green),
        LightState::Red => Style::new().fg(Color::Red),
        LightState::Yellow => Style::new().fg(Color::Yellow),
        LightState::Dark => Style::new().fg(Color::DarkGray),
    }
}

/// A light state in a word.
pub fn state_word(s: LightState) -> &'static str {
    match s {
        LightState::Green => "green",
        LightState::Red => "red",
        LightState::Yellow => "yellow",
        LightState::Dark => "dark",
    }
}
