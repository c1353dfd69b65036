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

/// A join as CLIPS's `matches` describes it: its CE number (how many joins lead to it) and
/// the range of patterns it spans.
struct JoinInfo {
    join: JoinId,
    which_ce: usize,
    begin: usize,
    end: usize,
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
            .map(|a| self.activation_basis_text(a))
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
        // The joins in pattern order (a conjunction's sub-chain before its closing join).
        let mut joins: Vec<JoinId> = Vec::new();
        for &j in &chain {
            if let JoinKind::NotAll { .. } = &*self.matcher.joins[j.index()].kind {
                self.push_sub_chain(j, &mut joins);
            }
            joins.push(j);
        }
        let mut patterns = Vec::new();
        let mut partial = Vec::new();
        // The listed joins, as CLIPS's join information array: each with the range of
        // patterns it spans.
        let mut infos: Vec<JoinInfo> = Vec::new();
        for &j in &joins {
            let join = &self.matcher.joins[j.index()];
            let (begin, end) = if join.alpha.is_some() || self.standalone_test(j) {
                let number = patterns.len() + 1;
                let matches = match join.alpha {
                    Some(a) => self
                        .matcher
                        .alpha_matches(a)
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
                (number, number)
            } else if matches!(&*join.kind, JoinKind::NotAll { .. }) {
                // The patterns of its sub-chain (already listed).
                let spanned: Vec<&JoinInfo> = self
                    .sub_chain(j)
                    .into_iter()
                    .filter_map(|s| infos.iter().find(|i| i.join == s))
                    .collect();
                match (spanned.first(), spanned.last()) {
                    (Some(first), Some(last)) => (first.begin, last.end),
                    _ => continue,
                }
            } else {
                continue; // a test CE after another CE belongs to the join before it
            };
            infos.push(JoinInfo {
                join: j,
                which_ce: self.which_ce(j),
                begin,
                end,
            });
            if infos.len() == 1 {
                continue;
            }
            // CLIPS lists the memory of the rule's next join (its left memory: newest first,
            // bucket by bucket when that join hashes it; a conjunction's right memory:
            // oldest first; the terminal's: newest first).
            let position = joins.iter().position(|x| *x == j);
            let next = position.and_then(|k| joins.get(k + 1)).copied();
            let tokens: Vec<TokenId> = match next {
                Some(n) if self.matcher.joins[n.index()].parent == Some(j) => {
                    self.left_memory_walk(n)
                }
                Some(n) => self.right_memory_walk(n),
                None => self.terminal_walk(net),
            };
            let matches = tokens
                .into_iter()
                .map(|t| crate::agenda::basis_text(&self.basis(t).0))
                .collect();
            partial.push(Section::Join {
                label: self.beta_label(&infos),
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

    /// A `test` CE that has a join of its own: the rule's first CE, or the first of a
    /// negated conjunction.
    fn standalone_test(&self, j: JoinId) -> bool {
        let join = &self.matcher.joins[j.index()];
        matches!(&*join.kind, JoinKind::Test(_)) && (join.parent.is_none() || join.opens_group)
    }

    /// How many joins CLIPS would have from the first to `j` (a test after another CE has
    /// none of its own).
    fn which_ce(&self, j: JoinId) -> usize {
        let mut count = 0;
        let mut current = Some(j);
        while let Some(c) = current {
            let join = &self.matcher.joins[c.index()];
            if !matches!(&*join.kind, JoinKind::Test(_)) || self.standalone_test(c) {
                count += 1;
            }
            current = join.parent;
        }
        count
    }

    /// The label of the last join of `infos`, as CLIPS builds it: the joins on its chain
    /// (back to the first), runs of single-pattern CEs as `a - b`, each with its pattern
    /// range once some CE on the chain spans several patterns.
    fn beta_label(&self, infos: &[JoinInfo]) -> String {
        let last = infos.len() - 1;
        let mut marked = vec![false; infos.len()];
        let mut nested = false;
        let mut to_print = 0usize;
        let mut from = last as isize;
        let mut current = Some(infos[last].join);
        while let Some(j) = current {
            if let Some(k) = (0..=from.max(-1))
                .rev()
                .find(|&k| k >= 0 && infos[k as usize].join == j)
            {
                let info = &infos[k as usize];
                marked[k as usize] = true;
                to_print += 1;
                nested |= info.begin != info.end;
                from = k - 1;
            }
            current = self.matcher.joins[j.index()].parent;
        }
        let ce = |info: &JoinInfo| match (nested, info.begin == info.end) {
            (false, _) => format!("{}", info.which_ce),
            (true, true) => format!("{} (P{})", info.which_ce, info.begin),
            (true, false) => format!("{} (P{} - P{})", info.which_ce, info.begin, info.end),
        };
        let mut text = String::from("CEs ");
        let mut i = 0;
        while i <= last {
            if !marked[i] {
                i += 1;
                continue;
            }
            to_print -= 1;
            let start = i;
            let mut end = i;
            if infos[i].begin == infos[i].end {
                for j in i + 1..=last {
                    if !marked[j] {
                        continue;
                    }
                    if infos[j].begin != infos[j].end {
                        break;
                    }
                    to_print -= 1;
                    i = j;
                    end = j;
                }
            }
            text.push_str(&ce(&infos[start]));
            if start != end {
                text.push_str(" - ");
                text.push_str(&ce(&infos[end]));
            }
            if to_print > 0 {
                text.push_str(" , ");
            }
            i += 1;
        }
        text
    }

    /// The joins of the conjunction closed by `close`, first to last, each nested
    /// conjunction's own sub-chain before its closing join.
    fn push_sub_chain(&self, close: JoinId, joins: &mut Vec<JoinId>) {
        for s in self.sub_chain(close) {
            if let JoinKind::NotAll { .. } = &*self.matcher.joins[s.index()].kind {
                self.push_sub_chain(s, joins);
            }
            joins.push(s);
        }
    }

    /// The joins of the negated conjunction closed by `close`, first to last.
    fn sub_chain(&self, close: JoinId) -> Vec<JoinId> {
        let owner = self.matcher.joins[close.index()].parent;
        let Some(end) = self.matcher.sub_chain_end(close) else {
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
