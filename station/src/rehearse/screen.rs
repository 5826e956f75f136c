//! The console's screen as the rehearsal reads it (what the instructor
//! reads): the cars table's cells by their column's header, the way an eye
//! follows a column down. Pure: the captured text in, the cells out.

use std::collections::BTreeMap;

/// Each car's cells, by column name (`m/s`, `SPaT`, `GPS`, `hold`, ...).
pub type Table = BTreeMap<String, BTreeMap<String, String>>;

/// The cars table of `screen`: the header is the line that names `car`
/// and `m/s`; each column spans from its header's first character to the
/// next header's. Rows are read until the table's frame closes.
#[must_use]
pub fn cars(screen: &str) -> Table {
    let lines: Vec<Vec<char>> = screen.lines().map(|l| l.chars().collect()).collect();
    let mut out = Table::new();
    let Some(h) = lines.iter().position(|l| {
        let s: String = l.iter().collect();
        s.trim_start_matches(['│', ' ']).starts_with("car ")
            && s.contains("m/s")
            && s.contains("SPaT")
    }) else {
        return out;
    };
    let header = &lines[h];
    let starts = column_starts(header);
    for row in &lines[h + 1..] {
        let s: String = row.iter().collect();
        let inner = s.trim_start_matches(['│', '║', ' ']);
        if inner.starts_with('└') || inner.is_empty() || s.trim_start().starts_with('└') {
            break;
        }
        let mut cells = BTreeMap::new();
        for (k, (name, from)) in starts.iter().enumerate() {
            let to = starts.get(k + 1).map_or(row.len(), |(_, t)| *t);
            let cell: String = row
                .get(*from..to.min(row.len()))
                .unwrap_or_default()
                .iter()
                .collect();
            cells.insert(
                name.clone(),
                cell.trim().trim_end_matches('│').trim().to_owned(),
            );
        }
        if let Some(car) = cells.get("car").filter(|c| !c.is_empty()).cloned() {
            out.insert(car, cells);
        }
    }
    out
}

/// Where each header name starts (in characters).
fn column_starts(header: &[char]) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    let mut k = 0;
    while k < header.len() {
        let c = header[k];
        if c.is_whitespace() || c == '│' {
            k += 1;
            continue;
        }
        let from = k;
        while k < header.len() && !header[k].is_whitespace() && header[k] != '│' {
            k += 1;
        }
        let word: String = header[from..k].iter().collect();
        // The one header of two words.
        match out.last_mut() {
            Some((last, _)) if last == "stop" && word == "m" => last.push_str(" m"),
            _ => out.push((word, from)),
        }
    }
    out
}

/// A cell as a number (`-` and the like: `None`).
#[must_use]
pub fn number(t: &Table, car: &str, column: &str) -> Option<f64> {
    t.get(car)?.get(column)?.parse().ok()
}

/// A cell as text.
#[must_use]
pub fn text<'a>(t: &'a Table, car: &str, column: &str) -> Option<&'a str> {
    t.get(car)?.get(column).map(String::as_str)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCREEN: &str = "\
┌ cars (∫|a|dt m/s, stops, red crossings so far; SPaT age ms) ─────────────────────────────────────────┐
│car     driver       m/s   target stop m advice                  ∫|a|   stops red SPaT  clock  GPS     hold   │
│car1    glide        2.31  2.40   12.5   glide to 2.4 m/s        0.52   0     0   41    +0.0   0.9/9   held   │
│car2    glide        0.00  0.00   -      stop                    0.10   1     0   56    -0.1   -       NO ACK │
└──────────────────────────────────────────────────────────────────────────────────────────────────────┘
";

    #[test]
    fn each_cell_is_read_under_its_header() {
        let t = cars(SCREEN);
        assert_eq!(t.len(), 2, "{t:?}");
        assert_eq!(number(&t, "car1", "m/s"), Some(2.31));
        assert_eq!(text(&t, "car1", "advice"), Some("glide to 2.4 m/s"));
        assert_eq!(text(&t, "car1", "GPS"), Some("0.9/9"));
        assert_eq!(number(&t, "car2", "clock"), Some(-0.1));
        assert_eq!(text(&t, "car2", "hold"), Some("NO ACK"));
        assert_eq!(number(&t, "car2", "stop m"), None);
        assert_eq!(number(&t, "car1", "SPaT"), Some(41.0));
    }

    #[test]
    fn a_screen_without_the_table_has_no_cars() {
        assert!(cars("the console is starting\n").is_empty());
    }
}
