//! `(matches <rule>)`: a rule's pattern matches, the partial matches at each of its joins and
//! its activations, in CLIPS's layout.
//!
//! Patterns are numbered in the order they are written, the patterns of a `not (and ...)`
//! included. A join is labelled by the CEs it spans: `CEs 1 - 3` while every CE is a single
//! pattern, `CEs 1 (P1) , 2 (P2 - P3)` once one spans several. A `test` CE is part of the
//! join before it and is not listed, except as the first CE of the rule or of a `not (and
//! ...)`, where it has a join of its own and stands as a pattern: the rule's first test is
//! matched by `*` once something has passed it, a negated conjunction's by nothing.

use super::*;

/// How much `matches` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verbosity {
    /// Every match.
    Verbose,
    /// One count per pattern and join.
    Succinct,
    /// Nothing: only the returned counts.
    Terse,
}

/// What `matches` counts: pattern matches, partial matches and activations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MatchCounts {
    pub patterns: i64,
    pub partial: i64,
    pub activations: i64,
}

/// One line group of the report: a pattern's matches or a join's partial matches.
enum Section {
    Pattern { number: usize, matches: Vec<String> },
    Join { label: String, matches: Vec<String> },
}

/// A top-level CE of a disjunct, by the range of pattern numbers it holds.
struct CeSpan {
    first: usize,
    last: usize,
}

impl Environment {
    /// Prints what `(matches rule)` prints and returns its counts; `None` if there is no
    /// such rule.
    pub fn print_matches(&mut self, rule: &str, verbosity: Verbosity) -> Option<MatchCounts> {
        let key = self.rule_key(rule)?;
        let rule = key.as_str();
        let nets: Vec<NetId> = (0..self.matcher.nets.len())
            .map(|i| NetId(i as u32))
            .filter(|n| {
                let net = &self.matcher.nets[n.index()];
                !net.removed && &*net.rule == rule
            })
            .collect();
        if nets.is_empty() {
            return None;
        }
        let mut counts = MatchCounts::default();
        let mut text = String::new();
        for &net in &nets {
            for section in self.sections(net) {
                let (heading, short, matches) = match &section {
                    Section::Pattern { number, matches } => (
                        format!("Matches for Pattern {number}"),
                        format!("Pattern {number}"),
                        matches,
                    ),
                    Section::Join { label, matches } => (
                        format!("Partial matches for {label}"),
                        label.clone(),
                        matches,
                    ),
                };
                match section {
                    Section::Pattern { .. } => counts.patterns += matches.len() as i64,
                    Section::Join { .. } => counts.partial += matches.len() as i64,
                }
                match verbosity {
                    Verbosity::Verbose => list(&mut text, &heading, matches),
                    Verbosity::Succinct => text.push_str(&format!("{short}: {}\n", matches.len())),
                    Verbosity::Terse => {}
                }
            }
        }
        let activations: Vec<String> = self
            .matcher
            .agenda
            .iter()
            .filter(|a| nets.contains(&a.net))
            .map(|a| a.basis_text())
            .collect();
        counts.activations = activations.len() as i64;
        match verbosity {
            Verbosity::Verbose => list(&mut text, "Activations", &activations),
            Verbosity::Succinct => text.push_str(&format!("Activations: {}\n", activations.len())),
            Verbosity::Terse => {}
        }
        self.write("stdout", &text);
        Some(counts)
    }

    /// The pattern and join sections of one disjunct, in CLIPS's order: every pattern, then
    /// every join after the first.
    fn sections(&self, net: NetId) -> Vec<Section> {
        let mut chain = Vec::new();
        let mut current = self.matcher.nets[net.index()].last;
        while let Some(j) = current {
            chain.push(j);
            current = self.matcher.joins[j.index()].parent;
        }
        chain.reverse();
        // The joins in pattern order (a negated conjunction's sub-chain before its closing
        // join), each marked whether it lies inside the conjunction.
        let mut joins: Vec<(JoinId, bool)> = Vec::new();
        for &j in &chain {
            if let JoinKind::NotAll { .. } = &*self.matcher.joins[j.index()].kind {
                joins.extend(self.sub_chain(j).into_iter().map(|s| (s, true)));
            }
            joins.push((j, false));
        }
        let mut patterns = Vec::new();
        let mut spans: Vec<CeSpan> = Vec::new();
        let mut partial = Vec::new();
        let mut in_conjunction = false;
        for (position, &(j, inside)) in joins.iter().enumerate() {
            let join = &self.matcher.joins[j.index()];
            // A test that opens the rule or a negated conjunction has a join of its own.
            let first_test = matches!(&*join.kind, JoinKind::Test(_))
                && (join.parent.is_none() || join.opens_group);
            let closes = matches!(&*join.kind, JoinKind::NotAll { .. });
            if join.alpha.is_some() || first_test {
                let number = patterns.len() + 1;
                let matches = match join.alpha {
                    Some(a) => self.matcher.alphas[a.index()]
                        .matches
                        .iter()
                        .map(|m| format!("f-{}", self.matcher.alpha_match(m).fact.0))
                        .collect(),
                    // Its one match, `*`, is listed once something has passed the test; a
                    // test opening a negated conjunction lists none.
                    None if join.parent.is_none() && !join.memory.is_empty() => {
                        vec!["*".to_string()]
                    }
                    None => Vec::new(),
                };
                patterns.push(Section::Pattern { number, matches });
                match spans.last_mut() {
                    // A later pattern of the negated conjunction being read.
                    Some(span) if inside && in_conjunction => span.last = number,
                    _ => spans.push(CeSpan {
                        first: number,
                        last: number,
                    }),
                }
                in_conjunction = inside;
            } else if closes {
                in_conjunction = false;
            } else {
                continue; // a test CE after another CE belongs to the join before it
            }
            if position == 0 {
                continue;
            }
            // Newest first, as CLIPS lists a beta memory (it hashes memories of equality
            // joins, and lists those bucket by bucket: an order not reproduced here).
            let matches = join
                .memory
                .iter()
                .rev()
                .map(|t| crate::agenda::basis_text(&self.basis(t).0))
                .collect();
            partial.push(Section::Join {
                label: label(&spans, patterns.len(), inside),
                matches,
            });
        }
        if patterns.is_empty() {
            // No CEs: one pattern matched by nothing in particular.
            patterns.push(Section::Pattern {
                number: 1,
                matches: vec!["*".to_string()],
            });
        }
        patterns.extend(partial);
        patterns
    }

    /// The joins of the negated conjunction closed by `close`, first to last.
    fn sub_chain(&self, close: JoinId) -> Vec<JoinId> {
        let owner = self.matcher.joins[close.index()].parent;
        let Some(end) = (0..self.matcher.joins.len())
            .map(|i| JoinId(i as u32))
            .find(|&j| {
                self.matcher.joins[j.index()]
                    .children
                    .contains(&Child::Closes(close))
            })
        else {
            return Vec::new();
        };
        let mut chain = Vec::new();
        let mut current = Some(end);
        while let Some(j) = current.filter(|&j| Some(j) != owner) {
            chain.push(j);
            current = self.matcher.joins[j.index()].parent;
        }
        chain.reverse();
        chain
    }
}

/// A join's label: `CEs 1 - n` while each CE is one pattern (inside a negated conjunction,
/// each CE before it), otherwise each CE with its patterns.
fn label(spans: &[CeSpan], patterns: usize, inside: bool) -> String {
    let settled = if inside {
        &spans[..spans.len().saturating_sub(1)]
    } else {
        spans
    };
    if settled.iter().all(|s| s.first == s.last) {
        return format!("CEs 1 - {patterns}");
    }
    let parts: Vec<String> = spans
        .iter()
        .enumerate()
        .map(|(i, s)| {
            if s.first == s.last {
                format!("{} (P{})", i + 1, s.first)
            } else {
                format!("{} (P{} - P{})", i + 1, s.first, s.last)
            }
        })
        .collect();
    format!("CEs {}", parts.join(" , "))
}

fn list(text: &mut String, heading: &str, matches: &[String]) {
    text.push_str(heading);
    text.push('\n');
    if matches.is_empty() {
        text.push_str(" None\n");
    }
    for m in matches {
        text.push_str(m);
        text.push('\n');
    }
}
