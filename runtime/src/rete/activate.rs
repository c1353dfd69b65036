//! Matches arriving: a new fact's alpha matches sent into their joins (right activation), a
//! new token meeting a join's matches (left activation), not, exists and negated
//! conjunctions counting what satisfies them, and the join tests that read earlier
//! variables in place.

use super::alpha_index::Candidate;
use super::*;

/// The matches a fact's list has room for when its first is made.
const FACT_MATCHES_ROOM: usize = 8;

impl Environment {
    /// Matches a new fact against the alpha memories of its relation. As in CLIPS's pattern
    /// network, newer pattern nodes come first; the alphas of one node (same tests) feed
    /// their entry joins together, newest join first.
    pub(crate) fn match_assert(&mut self, fact: &Arc<Fact>) {
        let relation = &self.templates.get(fact.template).key;
        let matcher = &mut self.matcher;
        let Some(of_relation) = matcher.alphas_by_relation.get_mut(relation) else {
            return;
        };
        let alphas = &matcher.alphas;
        let tree = &mut matcher.pattern_tree;
        let candidates = of_relation.candidates(
            fact,
            |a| Arc::clone(&alphas[a.index()].pattern),
            |a| tree.rank(alphas[a.index()].group),
        );
        // The matches of memories that others share, made by the first of them reached.
        let mut made: SmallVec<[(AlphaId, pattern::Matches); 4]> = SmallVec::new();
        let mut matches_of = |env: &mut Self, c: Candidate| {
            if let Some((_, m)) = made.iter().find(|(a, _)| *a == c.same_as) {
                return m.clone();
            }
            let pattern = Arc::clone(&env.matcher.alphas[c.alpha.index()].pattern);
            let m = pattern::match_fact(env, &pattern, fact);
            if c.shared {
                made.push((c.same_as, m.clone()));
            }
            m
        };
        // A pattern node's alphas feed their entry joins together.
        for run in candidates.chunk_by(|x, y| x.node == y.node) {
            if let [only] = run {
                let matches = matches_of(self, *only);
                self.alpha_insert(only.alpha, fact, matches, true);
                continue;
            }
            let mut fed: Vec<(JoinId, MatchId)> = Vec::new();
            for &c in run {
                let matches = matches_of(self, c);
                for m in self.alpha_insert(c.alpha, fact, matches, false) {
                    for &j in &self.matcher.alphas[c.alpha.index()].entries {
                        fed.push((j, m));
                    }
                }
            }
            // Newest join first; a join's matches in the order they were found.
            fed.sort_by(|x, y| y.0.cmp(&x.0));
            for (j, m) in fed {
                self.right_activate(j, m);
            }
        }
    }

    /// Adds `fact`'s `matches` (its captures) to an alpha memory; with `propagate`, sends
    /// each into the memory's entry joins. Returns the new matches.
    pub(super) fn alpha_insert(
        &mut self,
        alpha: AlphaId,
        fact: &Arc<Fact>,
        matches: pattern::Matches,
        propagate: bool,
    ) -> SmallVec<[MatchId; 1]> {
        let mut created = SmallVec::new();
        for captures in matches {
            let m = &mut self.matcher;
            let record = AlphaMatch {
                fact: fact.id,
                source: Arc::clone(fact),
                captures,
                alpha,
                in_alpha: Link::default(),
                dying: false,
                tokens: List::default(),
                blocking: None,
                filed: SmallVec::new(),
            };
            let id = MatchId(m.matches.insert(record));
            m.alphas[alpha.index()].matches.push(&mut m.matches, id.0);
            // Room for the several matches a fact usually has (one growth instead of two).
            m.matches_by_fact
                .entry(fact.id)
                .or_insert_with(|| Vec::with_capacity(FACT_MATCHES_ROOM))
                .push(id);
            m.file_match(alpha, id);
            created.push(id);
            if propagate {
                // Matching never changes an alpha memory's entries, so they are read by
                // position, not copied.
                let mut k = 0;
                while let Some(&j) = self.matcher.alphas[alpha.index()].entries.get(k) {
                    self.right_activate(j, id);
                    k += 1;
                }
            }
        }
        created
    }

    /// A new alpha match reaches join `j` from the right.
    pub(super) fn right_activate(&mut self, j: JoinId, m: MatchId) {
        let shape = self.matcher.joins[j.index()].kind.shape();
        let parent = self.matcher.joins[j.index()].parent;
        let mut lefts = self.matcher.spare_tokens.pop().unwrap_or_default();
        match &self.matcher.joins[j.index()].left_index {
            Some(left_index) => {
                let key = self
                    .matcher
                    .filed_key(j, m)
                    .expect("a left index goes with an equality index");
                if let Some(set) = left_index.bucket(key) {
                    lefts.extend(set.iter().rev());
                }
            }
            None => self.extend_with_parent_tokens(parent, &mut lefts),
        }
        for &left in &lefts {
            if !self.matcher.live(left) || !self.matcher.match_live(m) {
                continue;
            }
            match shape {
                JoinShape::Positive => {
                    if self.joins(j, left, m) {
                        self.pass(j, left, Some(m));
                    }
                }
                JoinShape::Not | JoinShape::Exists => {
                    if self.joins(j, left, m) {
                        self.record_block(left, j, m);
                        let count = self.matcher.count_mut(left, j);
                        *count += 1;
                        if *count == 1 {
                            if shape == JoinShape::Not {
                                self.remove_child_at(left, j);
                            } else if self.secondary_holds(j, left) {
                                self.pass(j, left, None);
                            }
                        }
                    }
                }
                JoinShape::Other => {}
            }
        }
        if lefts.capacity() <= SPARE_LIST_ROOM {
            lefts.clear();
            self.matcher.spare_tokens.push(lefts);
        }
    }

    /// Match `m` satisfies not/exists join `j` for token `left`: each remembers the other, so
    /// that retracting either undoes the count.
    pub(super) fn record_block(&mut self, left: TokenId, j: JoinId, m: MatchId) {
        if let Some(record) = self.matcher.matches.get_mut(m.0) {
            record.blocking.get_or_insert_default().push((left, j));
        }
        self.matcher.negations_mut(left).blocked_by.push((m, j));
    }

    /// Token `left` (which passed `j`'s parent) reaches join `j`.
    pub(super) fn left_activate(&mut self, j: JoinId, left: TokenId) {
        let shape = self.matcher.joins[j.index()].kind.shape();
        match shape {
            JoinShape::Positive => {
                let candidates = self.candidates(j, left);
                for &m in &candidates {
                    if self.matcher.match_live(m) && self.joins(j, left, m) {
                        self.pass(j, left, Some(m));
                    }
                }
                self.give_back(candidates);
                return;
            }
            JoinShape::Not | JoinShape::Exists => {
                let mut count = 0;
                let candidates = self.candidates(j, left);
                for &m in &candidates {
                    if self.joins(j, left, m) {
                        self.record_block(left, j, m);
                        count += 1;
                    }
                }
                self.give_back(candidates);
                self.matcher.set_count(left, j, count);
                let passes = match shape {
                    JoinShape::Not => count == 0,
                    _ => count > 0,
                };
                if passes && self.secondary_holds(j, left) {
                    self.pass(j, left, None);
                }
                return;
            }
            JoinShape::Other => {}
        }
        // A test evaluates, and may change the network: the join's kind is held by a count.
        let kind = Arc::clone(&self.matcher.joins[j.index()].kind);
        match &*kind {
            JoinKind::Positive(_) | JoinKind::Not(_) | JoinKind::Exists(_) => {}
            JoinKind::Test(expr) => {
                let mut frame = self.token_frame(left);
                if self
                    .eval(expr, &mut frame)
                    .map(|v| v.is_true())
                    .unwrap_or(false)
                {
                    self.pass(j, left, None);
                }
            }
            JoinKind::NotAll { exists } => {
                // The sub-chain ran first (it comes first among the parent's children).
                let count = self.matcher.count(left, j);
                // An exists conjunction whose sub-chain completed while this token was being
                // propagated has passed already (see `closes`).
                if (count == 0) != *exists && !(*exists && self.has_child_at(left, j)) {
                    self.pass(j, left, None);
                }
            }
        }
    }

    /// The alpha matches worth testing for `left` at join `j`: by the equality index when
    /// there is one, else the whole memory, oldest first.
    pub(super) fn candidates(&mut self, j: JoinId, left: TokenId) -> Vec<MatchId> {
        let mut out = self.matcher.spare_matches.pop().unwrap_or_default();
        let join = &self.matcher.joins[j.index()];
        if let Some(ix) = &join.index {
            // The key `left` was filed under in this join's left index when it was made.
            let filed = self
                .matcher
                .token(left)
                .indexed
                .iter()
                .find(|(c, _)| *c == j);
            let key = match filed {
                Some(&(_, key)) => Some(key),
                None => self.token_key(left, &join.index_sources),
            };
            if let Some(set) = key.and_then(|key| ix.bucket(key)) {
                out.extend(set.iter());
            }
        } else {
            out.extend(
                self.matcher
                    .alpha_matches(join.alpha.expect("pattern join")),
            );
        }
        out
    }

    /// Returns a candidate list to the pool (unless it grew large: the pool is not to keep
    /// the room of a wave of matches once it is gone).
    pub(super) fn give_back(&mut self, mut candidates: Vec<MatchId>) {
        if candidates.capacity() <= SPARE_LIST_ROOM {
            candidates.clear();
            self.matcher.spare_matches.push(candidates);
        }
    }

    /// `left` passed join `j` (with `matched` for a positive join): the new token goes into
    /// the join's memory and on to each child.
    pub(super) fn pass(&mut self, j: JoinId, left: TokenId, matched: Option<MatchId>) {
        let token = self.new_token(Token::new(Some(left), Some(j), matched));
        let m = &mut self.matcher;
        let mut siblings = m.token(left).children;
        siblings.push(&mut m.tokens, token.0);
        m.token_mut(left).children = siblings;
        m.joins[j.index()].memory.push(&mut m.tokens, token.0);
        if let Some(a) = matched {
            let record = m.matches.get_mut(a.0).expect("live");
            record.tokens.push(&mut m.tokens, token.0);
        }
        self.file_in_child_indexes(j, token);
        // Matching never changes a join's children, so they are read by position.
        for k in 0..self.matcher.joins[j.index()].children.len() {
            let child = self.matcher.joins[j.index()].children[k];
            if !self.matcher.live(token) {
                break;
            }
            match child {
                Child::Join(c) => self.left_activate(c, token),
                Child::Terminal(net) => self.activate(net, token),
                Child::Closes(c) => self.closes(c, token),
            }
        }
    }

    /// Files a token that passed join `j` in the left indexes of `j`'s child joins.
    pub(super) fn file_in_child_indexes(&mut self, j: JoinId, token: TokenId) {
        // Filing does not change the children, so they are read in place, not copied.
        for k in 0..self.matcher.joins[j.index()].children.len() {
            if let Child::Join(c) = self.matcher.joins[j.index()].children[k] {
                self.file_in_left_index(c, token);
            }
        }
    }

    pub(super) fn new_token(&mut self, t: Token) -> TokenId {
        TokenId(self.matcher.tokens.insert(t))
    }

    /// `sub` completed the sub-chain of the negated conjunction closed by `c`: it blocks the
    /// token that entered the conjunction.
    pub(super) fn closes(&mut self, c: JoinId, sub: TokenId) {
        if self.matcher.joins[c.index()].unprimed {
            return; // only root-level joins are unprimed, and their owner is the root
        }
        let level = self.matcher.joins[c.index()].parent;
        let mut owner = sub;
        while self.matcher.token(owner).join != level {
            owner = self
                .matcher
                .token(owner)
                .parent
                .expect("the owner is an ancestor");
        }
        let negations = self.matcher.negations_mut(sub);
        match negations.counts_for {
            None => negations.counts_for = Some((owner, c)),
            Some(_) => self
                .matcher
                .more_counts_for
                .entry(sub)
                .or_default()
                .push((owner, c)),
        }
        let count = self.matcher.count_mut(owner, c);
        *count += 1;
        if *count == 1 {
            if self.conjunction_exists(c) {
                self.pass(c, owner, None);
            } else {
                self.remove_child_at(owner, c);
            }
        }
    }

    pub(super) fn has_child_at(&self, parent: TokenId, j: JoinId) -> bool {
        let m = &self.matcher;
        m.tokens_at(parent, j).next().is_some()
    }

    /// Whether the secondary test of not/exists pattern `p` (the tests after it) holds for
    /// `token`.
    pub(super) fn secondary_holds(&mut self, j: JoinId, token: TokenId) -> bool {
        let kind = &self.matcher.joins[j.index()].kind;
        if kind.pattern().is_none_or(|p| p.secondary.is_empty()) {
            return true;
        }
        // The tests evaluate: the join's kind is held by a count while they run.
        let kind = Arc::clone(kind);
        let Some(p) = kind.pattern() else {
            return true;
        };
        let mut frame = self.token_frame(token);
        p.secondary.iter().all(|e| {
            self.eval(e, &mut frame)
                .map(|v| v.is_true())
                .unwrap_or(false)
        })
    }

    /// Whether the closing join `c` is an exists conjunction's.
    pub(super) fn conjunction_exists(&self, c: JoinId) -> bool {
        matches!(
            *self.matcher.joins[c.index()].kind,
            JoinKind::NotAll { exists: true }
        )
    }

    /// Whether match `m` passes the join tests of pattern `p` against `token`.
    pub(super) fn joins(&mut self, j: JoinId, token: TokenId, m: MatchId) -> bool {
        if let Some(holds) = self.equalities_hold(j, token, m) {
            return holds;
        }
        // Some test evaluates (and may change the network): the kind is held by a count.
        let kind = Arc::clone(&self.matcher.joins[j.index()].kind);
        match kind.pattern() {
            Some(p) => self.joins_evaluating(j, token, p, m),
            None => true,
        }
    }

    /// Whether `m` passes join `j`'s tests against `token` when they are all equalities
    /// (compared in place, nothing evaluated); `None` when some test evaluates.
    fn equalities_hold(&self, j: JoinId, token: TokenId, m: MatchId) -> Option<bool> {
        let join = &self.matcher.joins[j.index()];
        let p = join.kind.pattern()?;
        let mut holds = true;
        for (k, test) in p.joins.iter().enumerate() {
            let JoinTest::Equal {
                capture, negated, ..
            } = test
            else {
                return None;
            };
            if !holds {
                continue; // settled, but a later test may still need evaluating: see above
            }
            let source = join.sources.get(k).copied().flatten();
            let value = self.matcher.alpha_match(m).capture(*capture);
            let same = self
                .with_binding(token, source, |v| v.same(value))
                .unwrap_or(false);
            if same == *negated {
                holds = false;
            }
        }
        Some(holds)
    }

    /// [`Environment::joins`] for a pattern with a test that evaluates.
    fn joins_evaluating(&mut self, j: JoinId, token: TokenId, p: &PatternStep, m: MatchId) -> bool {
        if p.joins.is_empty() {
            return true;
        }
        // Equality tests compare in place; the captures and the fact are shared (an atomic
        // count each) only for the tests that evaluate expressions.
        let shared = |env: &Self| {
            let record = env.matcher.alpha_match(m);
            (Arc::clone(&record.captures), Arc::clone(&record.source))
        };
        let mut captures: Option<(Arc<[Value]>, Arc<Fact>)> = None;
        let mut frame: Option<Frame> = None;
        for (k, test) in p.joins.iter().enumerate() {
            match test {
                JoinTest::Equal {
                    capture, negated, ..
                } => {
                    let source = self.matcher.joins[j.index()]
                        .sources
                        .get(k)
                        .copied()
                        .flatten();
                    let value = self.matcher.alpha_match(m).capture(*capture);
                    let same = self
                        .with_binding(token, source, |v| v.same(value))
                        .unwrap_or(false);
                    if same == *negated {
                        return false;
                    }
                }
                JoinTest::Field {
                    capture,
                    alternatives,
                    ..
                } => {
                    let (values, fact) = &*captures.get_or_insert_with(|| shared(self));
                    if frame.is_none() {
                        let mut f = self.token_frame(token);
                        for (name, c) in &p.alpha.locals {
                            f.set_shared(name, captured(values, fact, *c).clone());
                        }
                        frame = Some(f);
                    }
                    let frame = frame.as_mut().expect("just made");
                    let value = captured(values, fact, *capture);
                    let ok = alternatives.iter().any(|alt| {
                        alt.iter()
                            .all(|term| term_matches(self, term, value, frame))
                    });
                    if !ok {
                        return false;
                    }
                }
                JoinTest::Expr(expr) => {
                    let (values, fact) = &*captures.get_or_insert_with(|| shared(self));
                    // The test sees every variable of the token and of this pattern.
                    let mut f = self.token_frame(token);
                    for (name, c) in p.alpha.locals.iter().chain(&p.binds) {
                        if f.get(name).is_none() {
                            f.set_shared(name, captured(values, fact, *c).clone());
                        }
                    }
                    if let Some(a) = &p.address {
                        let fact = self.matcher.alpha_match(m).fact;
                        f.set(a, Value::Fact(fact));
                    }
                    let ok = self
                        .eval(expr, &mut f)
                        .map(|v| v.is_true())
                        .unwrap_or(false);
                    if !ok {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Applies `f` to the value of an earlier variable for `token`, read in place where
    /// `source` says the variable is bound (`None`: nothing above binds it).
    pub(super) fn with_binding<R>(
        &self,
        token: TokenId,
        source: Option<VarSource>,
        f: impl FnOnce(&Value) -> R,
    ) -> Option<R> {
        let source = source?;
        let mut current = Some(token);
        while let Some(id) = current {
            let t = self.matcher.token(id);
            if t.join == Some(source.join) {
                let record = self.matcher.alpha_match(t.matched?);
                return Some(match source.capture {
                    Some(c) => f(record.capture(c)),
                    None => f(&Value::Fact(record.fact)),
                });
            }
            current = t.parent;
        }
        None
    }

    /// A frame with every variable `token`'s chain binds (for tests and the actions).
    pub(crate) fn token_frame(&self, token: TokenId) -> Frame {
        let mut frame = Frame::with_capacity(8);
        let mut current = Some(token);
        while let Some(id) = current {
            let t = self.matcher.token(id);
            if let (Some(j), Some(m)) = (t.join, t.matched) {
                if let JoinKind::Positive(p) = &*self.matcher.joins[j.index()].kind {
                    let record = self.matcher.alpha_match(m);
                    // Walking up, an earlier pattern's binding replaces a later one's: the
                    // first binding of a variable is the one that counts.
                    for (name, c) in &p.binds {
                        frame.set_shared(name, record.capture(*c).clone());
                    }
                    if let Some(a) = &p.address {
                        frame.set_shared(a, Value::Fact(record.fact));
                    }
                }
            }
            current = t.parent;
        }
        frame
    }
}

/// Whether `value` satisfies one constraint term, with the variables of `frame`.
fn term_matches(env: &mut Environment, term: &Term, value: &Value, frame: &mut Frame) -> bool {
    let ok = match &term.kind {
        TermKind::Literal(l) => pattern::literal_same(l, value),
        TermKind::Wildcard | TermKind::MultiWildcard => true,
        TermKind::Variable(v) | TermKind::MultiVariable(v) => {
            frame.get(v).is_none_or(|b| b.same(value))
        }
        TermKind::Predicate(e) => env.eval(e, frame).map(|v| v.is_true()).unwrap_or(false),
        TermKind::ReturnValue(e) => env.eval(e, frame).map(|v| v.same(value)).unwrap_or(false),
    };
    ok != term.negated
}
