//! Searching the history (`/`): "largest avalanche" (the log's avalanches by size), "most slips"
//! (the cycles by their slips), "limit" (where the limit cycle of this training began), or words
//! of a row of the avalanche log ("cycle 3", "size 12", "#5", "(3, 4)"). Enter goes to the
//! first match; the matches are kept, and `;` and `,` go to the next and the previous one. Going
//! there is [`App::seek`]: the rewind of `u`, or forward through what a rewind left.

use std::collections::BTreeMap;

use super::prompt::InputError;
use super::{App, Effect, View};
use crate::session::Session;
use crate::text::plural;

/// What `/` looks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Query {
    /// The avalanches of the log, largest first.
    Largest,
    /// The cycles, the one whose avalanches slipped most first.
    MostSlips,
    /// Where the limit cycle of the current training began.
    Limit,
    /// Rows of the log with these words (lower case, single spaces), oldest first.
    Text(String),
}

impl Query {
    /// Reads what was typed: the three names (and a few other ways to say them), else words
    /// to find in the log's rows.
    pub fn parse(text: &str) -> Result<Query, InputError> {
        let t = text
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_lowercase();
        Ok(match t.as_str() {
            "" => return Err(InputError::NoQuery),
            "largest" | "largest avalanche" | "biggest" | "biggest avalanche" | "max" => {
                Query::Largest
            }
            "most slips" | "most" | "slips" => Query::MostSlips,
            "limit" | "limit cycle" | "the limit cycle" => Query::Limit,
            _ => Query::Text(t),
        })
    }

    /// In words, for messages.
    pub fn label(&self) -> String {
        match self {
            Query::Largest => "largest avalanche".into(),
            Query::MostSlips => "most slips".into(),
            Query::Limit => "limit cycle".into(),
            Query::Text(t) => format!("\"{t}\""),
        }
    }
}

/// One match: the tick the explorer goes to (the state right after it) and what is there.
#[derive(Debug, Clone, PartialEq)]
pub struct Hit {
    /// The session tick.
    pub tick: u64,
    /// What is there, e.g. "the end of avalanche #12, 41 slips".
    pub what: String,
}

/// The last search: its query, its matches and the one the explorer went to last.
#[derive(Debug, Default)]
pub struct Search {
    query: Option<Query>,
    hits: Vec<Hit>,
    at: usize,
    /// What was searched when the log no longer holds every avalanche ("" when it does).
    scope: String,
}

impl Search {
    /// The last query, if any.
    pub fn query(&self) -> Option<&Query> {
        self.query.as_ref()
    }

    /// The matches of the last query, in order.
    pub fn hits(&self) -> &[Hit] {
        &self.hits
    }

    /// Which match the explorer went to last.
    pub fn at(&self) -> usize {
        self.at
    }
}

fn avalanche_words(number: u64, size: u64) -> String {
    format!("the end of avalanche #{number}, {}", plural(size, "slip"))
}

/// Whether `hay` holds `needle` as whole words: not inside a longer number or word.
fn has_words(hay: &str, needle: &str) -> bool {
    let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '.');
    hay.match_indices(needle).any(|(i, m)| {
        let before = hay[..i].chars().next_back();
        let after = hay[i + m.len()..].chars().next();
        let first = needle.chars().next();
        let last = needle.chars().next_back();
        (!word(before) || !word(first)) && (!word(after) || !word(last))
    })
}

/// The row of avalanche `a` (number `number`) as the log shows it, in lower case.
fn row_text(number: u64, a: &crate::session::AvalancheRecord, n: usize) -> String {
    format!(
        "#{number} cycle {} ε {:+.5} size {} trigger ({}, {}) δσ {:+.5}",
        a.cycle,
        a.strain,
        a.size,
        a.trigger % n,
        a.trigger / n,
        a.stress_after - a.stress_before
    )
    .to_lowercase()
}

/// What a search of the log looked through, when the log has dropped its oldest avalanches:
/// " (the log keeps avalanches #901–#1400 of 1400)"; "" while it holds them all, and for the
/// limit cycle, which is found from the cycles rather than the log.
fn scope(q: &Query, s: &Session) -> String {
    let kept = s.avalanches().len() as u64;
    let total = s.avalanche_count();
    if *q == Query::Limit || kept == total {
        return String::new();
    }
    format!(
        " (the log keeps avalanches #{}–#{total} of {total})",
        total - kept + 1
    )
}

/// The matches of `q` in the history of `s`, in the order `;` visits them; an error says why
/// there is none.
pub(super) fn find(q: &Query, s: &Session) -> Result<Vec<Hit>, InputError> {
    let av = s.avalanches();
    let first = s.avalanche_count() - av.len() as u64 + 1;
    let none_yet = || InputError::NoMatch("no avalanche in the log yet (a runs one)".into());
    let hits: Vec<Hit> = match q {
        Query::Largest => {
            let mut order: Vec<usize> = (0..av.len()).collect();
            order.sort_by(|&i, &j| av[j].size.cmp(&av[i].size).then(i.cmp(&j)));
            order
                .into_iter()
                .map(|i| Hit {
                    tick: av[i].tick,
                    what: avalanche_words(first + i as u64, av[i].size),
                })
                .collect()
        }
        Query::MostSlips => {
            // Per cycle of the log: slips, avalanches, the last one's tick.
            let mut per: BTreeMap<u64, (u64, u64, u64)> = BTreeMap::new();
            for a in av {
                let e = per.entry(a.cycle).or_default();
                *e = (e.0 + a.size, e.1 + 1, a.tick);
            }
            let mut order: Vec<(u64, (u64, u64, u64))> = per.into_iter().collect();
            order.sort_by(|a, b| b.1.0.cmp(&a.1.0).then(a.0.cmp(&b.0)));
            order
                .into_iter()
                .map(|(c, (slips, n, tick))| Hit {
                    tick,
                    what: format!(
                        "the end of cycle {c}'s last avalanche, {} in {} that cycle",
                        plural(slips, "slip"),
                        plural(n, "avalanche")
                    ),
                })
                .collect()
        }
        Query::Limit => {
            let Some((entered, found, period)) = s.limit_cycles() else {
                return Err(InputError::NoMatch(
                    "no limit cycle found in this training yet (t trains until one)".into(),
                ));
            };
            s.cycle_tick(entered)
                .map(|tick| Hit {
                    tick,
                    what: format!(
                        "the end of cycle {entered}, where the limit cycle begins (period {}, \
                         found at the end of cycle {found})",
                        period
                    ),
                })
                .into_iter()
                .collect()
        }
        Query::Text(t) => {
            let n = s.lattice().size();
            av.iter()
                .enumerate()
                .filter(|(i, a)| has_words(&row_text(first + *i as u64, a, n), t))
                .map(|(i, a)| Hit {
                    tick: a.tick,
                    what: avalanche_words(first + i as u64, a.size),
                })
                .collect()
        }
    };
    if hits.is_empty() {
        return Err(match q {
            Query::Largest | Query::MostSlips => none_yet(),
            _ => InputError::NoMatch(format!(
                "no row of the log matches {}{} (try words of a row: cycle 3, size 12, #5, \
                 (3, 4); or largest avalanche, most slips, limit)",
                q.label(),
                scope(q, s)
            )),
        });
    }
    Ok(hits)
}

impl App {
    /// The last search.
    pub fn search(&self) -> &Search {
        &self.search
    }

    /// The history a search looks through: the session, or, after a rewind, the history the
    /// rewind left (the session's past and what came after, which a match can go forward to).
    pub(super) fn searched(&self) -> &Session {
        self.future().unwrap_or(&self.session)
    }

    /// What Enter on the search prompt would do: the first match and how many there are.
    pub fn search_preview(&self, q: &Query) -> Result<String, InputError> {
        let hits = find(q, self.searched())?;
        let scope = scope(q, self.searched());
        Ok(match hits.len() {
            1 => format!("go to {} · the only match{scope}", hits[0].what),
            n => format!("go to {} · 1 of {n} matches{scope}", hits[0].what),
        })
    }

    /// Enter on the search prompt: keeps the matches and goes to the first.
    pub(super) fn start_search(&mut self, q: Query) -> Result<Option<Effect>, InputError> {
        let hits = find(&q, self.searched())?;
        let scope = scope(&q, self.searched());
        if q != Query::Limit {
            self.look.show(View::Log);
        }
        self.search = Search {
            query: Some(q),
            hits,
            at: 0,
            scope,
        };
        Ok(self.go_to_match())
    }

    /// `;` and `,`: the next (`d` = 1) or previous (−1) match of the last search.
    pub(super) fn next_match(&mut self, d: i32) -> Option<Effect> {
        let n = self.search.hits.len();
        if n == 0 {
            return Some(Effect::Say(format!(
                "no search yet: {} searches the log (largest avalanche, most slips, limit, \
                 cycle 3…)",
                self.keymap.key_of("search")
            )));
        }
        self.search.at = (self.search.at as i64 + d as i64).rem_euclid(n as i64) as usize;
        self.go_to_match()
    }

    fn go_to_match(&mut self) -> Option<Effect> {
        let s = &self.search;
        let hit = s.hits.get(s.at)?.clone();
        let label = s.query.as_ref().map(Query::label).unwrap_or_default();
        let what = format!(
            "{} · match {}/{} for {label}{}",
            hit.what,
            s.at + 1,
            s.hits.len(),
            s.scope
        );
        self.seek(hit.tick, &what)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn queries_read_as_typed() {
        assert_eq!(Query::parse("  Largest   avalanche "), Ok(Query::Largest));
        assert_eq!(Query::parse("most slips"), Ok(Query::MostSlips));
        assert_eq!(Query::parse("LIMIT"), Ok(Query::Limit));
        assert_eq!(Query::parse("Cycle  3"), Ok(Query::Text("cycle 3".into())));
        assert_eq!(Query::parse("   "), Err(InputError::NoQuery));
    }

    #[test]
    fn words_match_whole() {
        let row = "#12 cycle 3 ε +0.01234 size 41 trigger (3, 4) δσ -0.00100";
        assert!(has_words(row, "cycle 3"));
        assert!(has_words(row, "size 41"));
        assert!(has_words(row, "#12"));
        assert!(has_words(row, "(3, 4)"));
        assert!(!has_words(row, "size 4"), "not inside 41");
        assert!(!has_words(row, "#1"), "not inside #12");
        assert!(!has_words(row, "cycle 30"));
        assert!(has_words(row, "trigger"));
    }
}
