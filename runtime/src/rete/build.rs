//! Building the network: a new rule's joins are shared with or added to the tree, then
//! primed from what the network already holds (CLIPS's incremental reset); removing a rule
//! and the root-token bookkeeping of `(reset)` live here too.

use super::compile::{self, Disjunct, JoinTest, Step};
use super::*;

impl Environment {
    /// Adds a rule's disjuncts to the network, sharing the joins of common prefixes, and
    /// matches the new joins against what the network already holds.
    pub(crate) fn add_rule_nets(&mut self, head: RuleHead, disjuncts: Vec<Disjunct>) {
        // As CLIPS's incremental reset: every disjunct is built and primed from the state its
        // shared joins already hold, then one pass over the facts feeds the new pattern nodes.
        let mut all_new_joins = Vec::new();
        let mut all_new_alphas = Vec::new();
        let print_marks = self.printing_compilations();
        let first_net = self.matcher.nets.len();
        for Disjunct { steps, vars } in disjuncts {
            let mut new_joins = Vec::new();
            let mut new_alphas = Vec::new();
            // What `watch compilations` shows: `+j` for each join made, `=j` for each shared
            // one, then CLIPS's terminal join, never shared. A rule without patterns shares
            // CLIPS's one empty join with the others.
            let mut marks = String::new();
            if steps.is_empty() {
                let shared = self
                    .matcher
                    .root_children
                    .iter()
                    .any(|c| matches!(c, Child::Terminal(_)));
                marks.push_str(if shared { "=j" } else { "+j" });
            }
            let (last, _) = self.build(
                &steps,
                0..steps.len(),
                None,
                true,
                &mut new_joins,
                &mut new_alphas,
                &mut marks,
            );
            if print_marks {
                marks.push_str("+j\n");
                self.write("stdout", &marks);
            }
            let net = NetId(self.matcher.nets.len() as u32);
            let complexity = compile::complexity(&steps);
            let logical = compile::logical_joins(&steps);
            self.matcher
                .nets_by_rule
                .entry(Arc::clone(&head.rule))
                .or_default()
                .push(net);
            self.matcher.nets.push(Net {
                logical,
                rule: Arc::clone(&head.rule),
                module: head.module,
                auto_focus: head.auto_focus,
                salience: head.salience,
                salience_expr: head.salience_expr.clone(),
                complexity,
                actions: Arc::clone(&head.actions),
                vars,
                last,
                removed: false,
                primed: Vec::new(),
            });
            self.matcher
                .children_of(last)
                .insert(0, Child::Terminal(net));
            self.prime_new(net, &new_joins, &all_new_joins, first_net);
            all_new_joins.extend(new_joins);
            all_new_alphas.extend(new_alphas);
        }
        self.facts_pass(&all_new_alphas, &all_new_joins);
    }

    /// The facts pass of an incremental reset: each fact, oldest first, is matched against
    /// the new alpha memories, and the matches are sent into the new joins only. As in
    /// CLIPS, a fact walks the pattern tree through the new nodes and their ancestors, so an
    /// older pattern whose node is an ancestor of a new one stores the fact once more
    /// (without sending it on: its joins are old), and its joins meet the fact twice later.
    pub(super) fn facts_pass(&mut self, new_alphas: &[AlphaId], new_joins: &[JoinId]) {
        if new_alphas.is_empty() || self.facts.iter().next().is_none() {
            return;
        }
        let m = &self.matcher;
        let ancestors = (0..m.alphas.len()).map(|i| AlphaId(i as u32)).filter(|a| {
            !new_alphas.contains(a)
                && new_alphas.iter().any(|n| {
                    let (x, y) = (&m.alphas[a.index()], &m.alphas[n.index()]);
                    x.pattern.relation == y.pattern.relation
                        && m.pattern_tree.is_ancestor(x.group, y.group)
                })
        });
        let mut walked: Vec<(AlphaId, bool)> = ancestors.map(|a| (a, false)).collect();
        walked.extend(new_alphas.iter().map(|&a| (a, true)));
        // In the order of CLIPS's walk of the tree (a node before its children, newer
        // siblings first); the alphas of one node newest first.
        let mut ranked: Vec<(usize, AlphaId, bool)> = walked
            .into_iter()
            .map(|(a, new)| {
                let group = self.matcher.alphas[a.index()].group;
                (self.matcher.pattern_tree.rank(group), a, new)
            })
            .collect();
        ranked.sort_by(|x, y| x.0.cmp(&y.0).then(y.1.cmp(&x.1)));
        let facts: Vec<Arc<Fact>> = self.facts.iter().cloned().collect();
        for fact in facts {
            let relation = &self.templates.get(fact.template).key;
            let alphas: Vec<(AlphaId, bool)> = ranked
                .iter()
                .filter(|(_, a, _)| self.matcher.alphas[a.index()].pattern.relation == *relation)
                .map(|&(_, a, new)| (a, new))
                .collect();
            for (alpha, new) in alphas {
                let pattern = Arc::clone(&self.matcher.alphas[alpha.index()].pattern);
                let matches = pattern::match_fact(self, &pattern, &fact);
                for m in self.alpha_insert(alpha, &fact, matches, false) {
                    if !new {
                        continue;
                    }
                    let entries = self.matcher.alphas[alpha.index()].entries.clone();
                    for j in entries.into_iter().filter(|j| new_joins.contains(j)) {
                        self.right_activate(j, m);
                    }
                }
            }
        }
    }

    /// Builds the joins for `steps[range]` under `parent`; returns the last join and whether
    /// every join was shared.
    pub(super) fn build(
        &mut self,
        steps: &[Step],
        range: std::ops::Range<usize>,
        mut parent: Option<JoinId>,
        mut share: bool,
        new_joins: &mut Vec<JoinId>,
        new_alphas: &mut Vec<AlphaId>,
        marks: &mut String,
    ) -> (Option<JoinId>, bool) {
        let logical_span = compile::logical_joins(steps);
        let mut i = range.start;
        while i < range.end {
            let (kind, alpha) = match &steps[i] {
                Step::Pattern(p) | Step::Not(p) | Step::Exists(p) => {
                    // A pattern whose memory is hashed for join tests is a node apart from
                    // the same tests unhashed (below), so it has a memory of its own too.
                    // (CLIPS hashes it by the variables it unifies with earlier patterns.)
                    let unified: Vec<_> = p
                        .joins
                        .iter()
                        .filter(|j| matches!(j, compile::JoinTest::Equal { negated: false, .. }))
                        .cloned()
                        .collect();
                    // A match reads the free slots a pattern names from its fact, so a
                    // memory serves patterns naming different ones as it is.
                    let a = match self.matcher.find_alpha(&p.alpha, &unified) {
                        Some(a) => a,
                        None => {
                            let hashed = match unified.is_empty() {
                                true => String::new(),
                                false => format!(" |{unified:?}"),
                            };
                            // The CLIPS pattern node's path: a pattern that tests nothing has
                            // a node of its own at the top; one whose memory is hashed for
                            // join tests is a node apart from the same tests unhashed.
                            let mut group = p.alpha.signature_path();
                            if group.len() == 1 {
                                group.push(" (nothing tested)".to_string());
                            }
                            group.last_mut().expect("a segment").push_str(&hashed);
                            let a = self.matcher.new_alpha(&p.alpha, unified, group);
                            new_alphas.push(a);
                            a
                        }
                    };
                    let kind = match &steps[i] {
                        Step::Pattern(_) => JoinKind::Positive(p.clone()),
                        Step::Not(_) => JoinKind::Not(p.clone()),
                        _ => JoinKind::Exists(p.clone()),
                    };
                    (kind, Some(a))
                }
                Step::Test(e) => (JoinKind::Test(e.clone()), None),
                Step::NotAllBegin { end, exists } => {
                    // The sub-chain hangs from `parent` and is shared like any joins, as in
                    // CLIPS. A new closing join goes where CLIPS puts a join from the right:
                    // second among its parent's successors (right after the newest one).
                    let (last, all_shared) = self.build(
                        steps,
                        i + 1..*end,
                        parent,
                        share,
                        new_joins,
                        new_alphas,
                        marks,
                    );
                    // The closing join too, when another rule closes the same sub-chain.
                    let kind = JoinKind::NotAll { exists: *exists };
                    let siblings = match parent {
                        Some(p) => &self.matcher.joins[p.index()].children,
                        None => &self.matcher.root_children,
                    };
                    let same_close = last.filter(|_| share && all_shared).and_then(|l| {
                        siblings.iter().find_map(|c| match *c {
                            Child::Join(j)
                                if *self.matcher.joins[j.index()].kind == kind
                                    && self.matcher.joins[l.index()]
                                        .children
                                        .contains(&Child::Closes(j)) =>
                            {
                                Some(j)
                            }
                            _ => None,
                        })
                    });
                    if let Some(close) = same_close {
                        marks.push_str("=j");
                        parent = Some(close);
                        i = *end + 1;
                        continue;
                    }
                    let at = usize::from(!self.matcher.children_of(parent).is_empty());
                    let (close, _) = self.matcher.join_for(parent, kind, None, false, Some(at));
                    new_joins.push(close);
                    marks.push_str("+j");
                    if let Some(l) = last {
                        self.matcher.joins[l.index()]
                            .children
                            .insert(0, Child::Closes(close));
                    }
                    parent = Some(close);
                    share = false;
                    i = *end + 1;
                    continue;
                }
                Step::NotAllEnd { .. } => unreachable!("consumed with its opening"),
            };
            // CLIPS's logical join: the one right after the rule's logical CEs.
            let logical = range.start == 0
                && logical_span > 0
                && compile::chain_depth(&steps[..i]) == logical_span;
            let reused = share
                .then(|| self.shareable(parent, &kind, alpha, logical))
                .flatten();
            let (join, new) = match reused {
                Some(j) => {
                    self.bind_also(j, &kind);
                    (j, false)
                }
                None => self.matcher.join_for(parent, kind, alpha, false, None),
            };
            if new && logical {
                self.matcher.logical_joins.insert(join);
            }
            marks.push_str(if new { "+j" } else { "=j" });
            if i == range.start && matches!(steps[i], Step::Test(_)) && parent.is_some() {
                // Only a negated conjunction's sub-chain starts a range below the root.
                self.matcher.joins[join.index()].opens_group = true;
            }
            if new {
                new_joins.push(join);
                share = false;
            }
            parent = Some(join);
            i += 1;
        }
        (parent, share)
    }

    /// The join under `parent` that a new rule's join `kind` on `alpha` reuses, as CLIPS
    /// chooses it: the first successor that is the same join, whether or not its patterns
    /// are inside `logical`. Only the join right after a rule's logical CEs (CLIPS's logical
    /// join, `logical`) is particular: it reuses a join that is not one only while that
    /// join's memories are empty (a first join on a pattern has none).
    fn shareable(
        &self,
        parent: Option<JoinId>,
        kind: &JoinKind,
        alpha: Option<AlphaId>,
        logical: bool,
    ) -> Option<JoinId> {
        if matches!(kind, JoinKind::NotAll { .. }) {
            return None;
        }
        let children = match parent {
            Some(p) => &self.matcher.joins[p.index()].children,
            None => &self.matcher.root_children,
        };
        let memories_empty = match (parent, kind) {
            (None, JoinKind::Positive(_)) => true,
            (None, _) => false,
            (Some(p), _) => self.matcher.joins[p.index()].memory.is_empty(),
        };
        let same = |old: &JoinKind| match (old, kind) {
            _ if old == kind => true,
            (JoinKind::Positive(a), JoinKind::Positive(b))
            | (JoinKind::Not(a), JoinKind::Not(b))
            | (JoinKind::Exists(a), JoinKind::Exists(b)) => a.same_join(b),
            _ => false,
        };
        children.iter().find_map(|c| match *c {
            Child::Join(j) => {
                let join = &self.matcher.joins[j.index()];
                let allowed = !logical || memories_empty || self.matcher.logical_joins.contains(&j);
                (join.alpha == alpha && allowed && same(&join.kind)).then_some(j)
            }
            _ => None,
        })
    }

    /// A rule reuses join `j` for its step `kind`: the join binds that step's variables too
    /// (planned names are the same for every rule sharing the join, so they never clash).
    fn bind_also(&mut self, j: JoinId, kind: &JoinKind) {
        let merged = match (&*self.matcher.joins[j.index()].kind, kind) {
            (JoinKind::Positive(a), JoinKind::Positive(b)) => {
                JoinKind::Positive(a.with_names_of(b))
            }
            (JoinKind::Not(a), JoinKind::Not(b)) => JoinKind::Not(a.with_names_of(b)),
            (JoinKind::Exists(a), JoinKind::Exists(b)) => JoinKind::Exists(a.with_names_of(b)),
            _ => return,
        };
        if merged != *self.matcher.joins[j.index()].kind {
            self.matcher.joins[j.index()].kind = Arc::new(merged);
        }
    }

    /// Matches a new net: new joins are driven from their parents' tokens, and the terminal
    /// from the tokens of the join it hangs from. As CLIPS's incremental reset walks a rule's
    /// joins from the last, the newest join goes first: a negated conjunction's closing join
    /// before its sub-chain (so it passes, then is blocked, as in CLIPS). `earlier` holds the
    /// joins, and `first_net` the first net, that the same definition made before this one.
    pub(super) fn prime_new(
        &mut self,
        net: NetId,
        new_joins: &[JoinId],
        earlier: &[JoinId],
        first_net: usize,
    ) {
        let last = self.matcher.nets[net.index()].last;
        let terminal_on_old_join = last.is_none_or(|l| !new_joins.contains(&l));
        let made = |j: JoinId| new_joins.contains(&j) || earlier.contains(&j);
        for &j in new_joins.iter().rev() {
            let parent = self.matcher.joins[j.index()].parent;
            if parent.is_some_and(|p| new_joins.contains(&p)) {
                continue;
            }
            if parent.is_none()
                && matches!(*self.matcher.joins[j.index()].kind, JoinKind::NotAll { .. })
            {
                // A leading conjunction whose sub-chain an older rule shares: its complete
                // matches count for the new closing join before the root reaches it (CLIPS
                // primes such a join from its right memory). Under an older join, CLIPS
                // primes the closing join from the left only: the sub-chain's existing
                // matches never count for it (only those made later do), so a not passes
                // and an exists fails for them.
                let end = self.matcher.sub_chain_end(j);
                if let Some(end) = end.filter(|e| !new_joins.contains(e)) {
                    let complete: Vec<TokenId> = self.matcher.memory(end).collect();
                    for t in complete {
                        if self.matcher.live(t) {
                            self.closes(j, t);
                        }
                    }
                }
            }
            let Some(p) = parent else {
                self.left_activate(j, self.matcher.root);
                continue;
            };
            let tokens = self.copy_order(p, Child::Join(j), &made, first_net);
            self.give_left_memory(j, !tokens.is_empty());
            for token in tokens {
                if self.matcher.live(token) {
                    // Filed as CLIPS puts each copy at the head of the join's memory, so
                    // the join's later walks (newest first) meet them in reverse.
                    self.file_in_left_index(j, token);
                    self.matcher.copied_late(token, Child::Join(j));
                    self.left_activate(j, token);
                }
            }
        }
        if terminal_on_old_join {
            let tokens: Vec<TokenId> = match last {
                Some(l) => self.copy_order(l, Child::Terminal(net), &made, first_net),
                None => vec![self.matcher.root],
            };
            for &t in &tokens {
                if self.matcher.live(t) {
                    if last.is_some() {
                        self.matcher.copied_late(t, Child::Terminal(net));
                    }
                    self.activate(net, t);
                }
            }
            if last.is_some() {
                self.matcher.nets[net.index()].primed = tokens;
            }
        }
    }

    /// The order in which CLIPS's incremental reset copies `parent`'s partial matches to a
    /// new successor `this`: from the left memory of the first older successor (newest
    /// first), which a hashed memory holds bucket by bucket ([`clips_bucket_order`]); `made`
    /// tells the joins, and `first_net` the nets, of the rule being defined.
    fn copy_order(
        &self,
        parent: JoinId,
        this: Child,
        made: &dyn Fn(JoinId) -> bool,
        first_net: usize,
    ) -> Vec<TokenId> {
        let join = &self.matcher.joins[parent.index()];
        let oldest_first: Vec<TokenId> = self.matcher.memory(parent).collect();
        let sibling = join.children.iter().copied().find(|&c| {
            c != this
                && match c {
                    Child::Join(x) | Child::Closes(x) => !made(x),
                    Child::Terminal(n) => n.index() < first_net,
                }
        });
        match sibling {
            Some(Child::Join(s)) => self.left_memory_walk(s),
            // A join from the right appends to its right memory: oldest first.
            Some(Child::Closes(_)) => oldest_first,
            Some(Child::Terminal(n)) => self.terminal_walk(n),
            None => oldest_first.into_iter().rev().collect(),
        }
    }

    /// A net's complete matches in the order CLIPS walks its terminal's memory from the
    /// head: newest first, except that the matches a primed terminal was given come last,
    /// in the reverse of the order they were copied (each went to the head in turn).
    pub(super) fn terminal_walk(&self, net: NetId) -> Vec<TokenId> {
        let n = &self.matcher.nets[net.index()];
        let Some(last) = n.last else {
            return vec![self.matcher.root];
        };
        let memory = self.matcher.memory(last).rev();
        if n.primed.is_empty() {
            return memory.collect();
        }
        let primed: rustc_hash::FxHashSet<TokenId> = n.primed.iter().copied().collect();
        let mut walk: Vec<TokenId> = memory.filter(|t| !primed.contains(t)).collect();
        walk.extend(n.primed.iter().rev().copied().filter(|&t| {
            self.matcher
                .tokens
                .get(t.0)
                .is_some_and(|token| token.join == Some(last))
        }));
        walk
    }

    /// The complete matches of the sub-chain that closing join `close` closes, in the order
    /// CLIPS walks its right memory: oldest first, bucket by bucket when the sub-chain
    /// unifies variables bound before it (CLIPS hashes the memory on them).
    pub(super) fn right_memory_walk(&self, close: JoinId) -> Vec<TokenId> {
        let Some(end) = self.matcher.sub_chain_end(close) else {
            return Vec::new();
        };
        let oldest_first: Vec<TokenId> = self.matcher.memory(end).collect();
        // The sub-chain's joins, from its end up to the closing join's parent.
        let level = self.matcher.joins[close.index()].parent;
        let mut sub = Vec::new();
        let mut current = Some(end);
        while let Some(j) = current.filter(|j| Some(*j) != level) {
            sub.push(j);
            current = self.matcher.joins[j.index()].parent;
        }
        sub.reverse();
        let mut sources = Vec::new();
        for &j in &sub {
            let join = &self.matcher.joins[j.index()];
            let (JoinKind::Positive(p) | JoinKind::Not(p) | JoinKind::Exists(p)) = &*join.kind
            else {
                continue;
            };
            for (k, test) in p.joins.iter().enumerate() {
                let source = join.sources.get(k).copied().flatten();
                if let (JoinTest::Equal { negated: false, .. }, Some(source)) = (test, source) {
                    if !sub.contains(&source.join) {
                        sources.push(Some(source));
                    }
                }
            }
        }
        if sources.is_empty() {
            return oldest_first;
        }
        clips_buckets(&oldest_first, |t| self.clips_hash(t, &sources), false)
    }

    /// The partial matches of join `j`'s left memory (its parent's tokens) in the order
    /// CLIPS walks that memory from its head: newest first, or bucket by bucket when `j`
    /// hashes it ([`clips_bucket_order`]), or in `j`'s own order when it was primed.
    pub(super) fn left_memory_walk(&self, j: JoinId) -> Vec<TokenId> {
        let join = &self.matcher.joins[j.index()];
        let oldest_first: Vec<TokenId> = match join.parent {
            Some(p) => self.matcher.memory(p).collect(),
            None => vec![self.matcher.root],
        };
        if join.index.as_ref().is_some_and(|ix| !ix.vars.is_empty()) {
            let sources = join.index_sources.clone();
            return clips_bucket_order(&oldest_first, |t| self.clips_hash(t, &sources));
        }
        // A join primed itself keeps its own order (one bucket, see `give_left_memory`).
        let own = join
            .left_index
            .as_ref()
            .and_then(|ix| ix.bucket(self.token_key(self.matcher.root, &[])?));
        match own {
            Some(bucket) => bucket.iter().rev().collect(),
            None => oldest_first.into_iter().rev().collect(),
        }
    }

    /// A primed positive, not or exists join gets a left index of its own (one bucket when
    /// it has no equality tests), so that its left memory keeps CLIPS's order for it.
    fn give_left_memory(&mut self, j: JoinId, needed: bool) {
        let join = &self.matcher.joins[j.index()];
        if !needed || join.left_index.is_some() || join.alpha.is_none() {
            return;
        }
        let Some(alpha) = join.alpha else { return };
        let join = &mut self.matcher.joins[j.index()];
        join.index = Some(index::StepIndex::unkeyed());
        join.left_index = Some(index::LeftIndex::default());
        let existing: Vec<MatchId> = self.matcher.alpha_matches(alpha).collect();
        for m in existing {
            self.matcher.index_insert(j, m);
        }
    }

    /// CLIPS's hash of a partial match for a join's left memory: the values of the earlier
    /// variables its equality tests read (`sources`), the last one first, each weighed by a
    /// power of 509 (wrapping).
    fn clips_hash(&self, token: TokenId, sources: &[Option<VarSource>]) -> u64 {
        let mut hash = 0u64;
        let mut multiplier = 1u64;
        for &source in sources.iter().rev() {
            let bucket = self
                .with_binding(token, source, clips_value_bucket)
                .unwrap_or(0);
            hash = hash.wrapping_add(bucket.wrapping_mul(multiplier));
            multiplier = multiplier.wrapping_mul(509);
        }
        hash
    }

    /// The tokens a join's parent holds, newest first (the root for a first join), appended
    /// to a list the caller reuses.
    pub(super) fn extend_with_parent_tokens(&self, parent: Option<JoinId>, out: &mut Vec<TokenId>) {
        match parent {
            Some(p) => out.extend(self.matcher.memory(p).rev()),
            None => out.push(self.matcher.root),
        }
    }

    /// Activates again every complete match of `rule` that has no activation (`refresh`),
    /// disjunct by disjunct, newest match first (CLIPS walks its terminal memory, where each
    /// match went in at the head).
    pub(crate) fn reactivate(&mut self, rule: &str) {
        for i in 0..self.matcher.nets.len() {
            let n = &self.matcher.nets[i];
            if n.removed || &*n.rule != rule {
                continue;
            }
            let net = NetId(i as u32);
            if n.last
                .is_some_and(|l| self.matcher.joins[l.index()].memory.is_empty())
            {
                // Nothing left of what it was primed with.
                self.matcher.nets[i].primed = Vec::new();
            }
            let tokens = self.terminal_walk(net);
            for t in tokens {
                let active = self.matcher.token(t).activations.iter().any(|a| {
                    self.matcher
                        .agenda
                        .iter()
                        .any(|x| x.id == *a && x.net == net)
                });
                if !active {
                    self.activate(net, t);
                }
            }
        }
    }

    /// Takes a rule out of the matcher (before it is redefined or undefined).
    pub(crate) fn remove_rule_nets(&mut self, rule: &str) {
        let mut freed = Vec::new();
        let nets = self.matcher.nets_by_rule.remove(rule).unwrap_or_default();
        for net in nets {
            let i = net.index();
            let n = &self.matcher.nets[i];
            if n.removed {
                continue;
            }
            let last = n.last;
            self.matcher
                .children_of(last)
                .retain(|c| *c != Child::Terminal(net));
            let on_agenda: Vec<_> = self
                .matcher
                .agenda
                .iter()
                .filter(|a| a.net == net)
                .map(|a| (a.id, a.token))
                .collect();
            for (a, token) in on_agenda {
                self.fired(token, a);
                self.matcher.agenda.remove(a);
            }
            self.matcher.nets[i].removed = true;
            freed.extend(last);
        }
        if !freed.is_empty() {
            self.prune_unused_joins(freed);
        }
    }

    /// Takes the joins no live rule needs out of the network, starting from `candidates` (the
    /// joins removed rules hung from), as CLIPS removes a rule's nodes: they leave their
    /// parent's children and their alpha memory's entries and drop their tokens, so they stop
    /// matching. A join is unused when nothing hangs from it and no live rule's terminal does;
    /// pruning one makes its parent (or the sub-chain that closed into it) a candidate.
    fn prune_unused_joins(&mut self, mut candidates: Vec<JoinId>) {
        let used: rustc_hash::FxHashSet<JoinId> = self
            .matcher
            .nets
            .iter()
            .filter(|n| !n.removed)
            .filter_map(|n| n.last)
            .collect();
        while let Some(j) = candidates.pop() {
            let join = &self.matcher.joins[j.index()];
            if join.pruned || !join.children.is_empty() || used.contains(&j) {
                continue;
            }
            self.matcher.dropping = true;
            let tokens: Vec<TokenId> = self.matcher.memory(j).collect();
            for t in tokens {
                self.remove_token(t);
            }
            self.matcher.dropping = false;
            let parent = self.matcher.joins[j.index()].parent;
            // The parent's tokens forget what they counted at `j`.
            let mut lefts = Vec::new();
            self.extend_with_parent_tokens(parent, &mut lefts);
            for t in lefts {
                if let Some(n) = &mut self.matcher.token_mut(t).negations {
                    n.counts.retain(|(c, _)| *c != j);
                }
            }
            self.matcher
                .children_of(parent)
                .retain(|c| *c != Child::Join(j));
            candidates.extend(parent);
            if matches!(*self.matcher.joins[j.index()].kind, JoinKind::NotAll { .. }) {
                // The sub-chain of a negated conjunction ends in `Closes(j)`.
                for (k, other) in self.matcher.joins.iter_mut().enumerate() {
                    let before = other.children.len();
                    other.children.retain(|c| *c != Child::Closes(j));
                    if other.children.len() != before {
                        candidates.push(JoinId(k as u32));
                    }
                }
            }
            if let Some(a) = self.matcher.joins[j.index()].alpha {
                self.matcher.alphas[a.index()].entries.retain(|e| *e != j);
            }
            let join = &mut self.matcher.joins[j.index()];
            join.index = None;
            join.left_index = None;
            join.pruned = true;
        }
    }

    /// CLIPS's prime joins in the order its reset walks them: first the right-prime ones
    /// (one join that every rule without patterns shares, made with the first such rule,
    /// and one per leading `test`), then the left-prime ones (a leading `not` or `not (and
    /// ...)`), newest join first within each.
    fn prime_order(&self) -> Vec<Prime> {
        let children = &self.matcher.root_children;
        let oldest_terminal = children
            .iter()
            .rposition(|c| matches!(c, Child::Terminal(_)));
        let kind = |j: JoinId| &*self.matcher.joins[j.index()].kind;
        let mut order = Vec::new();
        for (k, child) in children.iter().enumerate() {
            match *child {
                Child::Terminal(_) if Some(k) == oldest_terminal => order.push(Prime::NoPattern),
                Child::Join(j) if matches!(kind(j), JoinKind::Test(_)) => {
                    order.push(Prime::Join(j))
                }
                _ => {}
            }
        }
        // By creation, newest first: a negated conjunction's closing join comes before the
        // joins of its sub-chain, which it follows among the root's children.
        let mut left: Vec<JoinId> = children
            .iter()
            .filter_map(|child| match *child {
                Child::Join(j)
                    if matches!(
                        kind(j),
                        JoinKind::Not(_) | JoinKind::NotAll { exists: false }
                    ) =>
                {
                    Some(j)
                }
                _ => None,
            })
            .collect();
        left.sort_unstable_by_key(|j| std::cmp::Reverse(j.0));
        order.extend(left.into_iter().map(Prime::Join));
        order
    }

    /// The first step of `(reset)`: the root-level matches of the rules CLIPS primes (no
    /// pattern, a leading `test`, a leading `not`) are dropped, prime join by prime join,
    /// the newest activation first within the rules without patterns. Until
    /// [`Environment::rematch_roots`], the leading negations stay unmatched while the facts
    /// go.
    pub(crate) fn unprime_roots(&mut self) {
        // Not `dropping`: as in CLIPS, a negated conjunction whose sub-chain loses a match here
        // passes again, until its own turn marks it.
        let root = self.matcher.root;
        for prime in self.prime_order() {
            match prime {
                Prime::NoPattern => {
                    let mut dropped = std::mem::take(&mut self.matcher.token_mut(root).activations);
                    dropped.sort_by_key(|a| std::cmp::Reverse(*a));
                    for a in dropped {
                        self.deactivate(a);
                    }
                }
                Prime::Join(j) => {
                    if !matches!(*self.matcher.joins[j.index()].kind, JoinKind::Test(_)) {
                        self.matcher.joins[j.index()].unprimed = true;
                    }
                    let tokens: Vec<TokenId> = self.matcher.tokens_at(root, j).rev().collect();
                    for t in tokens {
                        self.remove_token(t);
                    }
                }
            }
        }
    }

    /// After the facts are gone: the root's counts are reset and the rules CLIPS primes are
    /// matched from the root again, prime join by prime join (see [`Self::prime_order`]);
    /// the rules without patterns newest first.
    pub(crate) fn rematch_roots(&mut self) {
        self.matcher.dropping = true;
        let root = self.matcher.root;
        for c in self.matcher.children(root).collect::<Vec<_>>() {
            self.remove_token(c);
        }
        if let Some(n) = &mut self.matcher.token_mut(root).negations {
            n.counts.clear();
        }
        self.matcher.dropping = false;
        for prime in self.prime_order() {
            match prime {
                Prime::NoPattern => {
                    let terminals: Vec<NetId> = self
                        .matcher
                        .root_children
                        .iter()
                        .filter_map(|c| match c {
                            Child::Terminal(net) => Some(*net),
                            _ => None,
                        })
                        .collect();
                    for net in terminals {
                        if !self.matcher.nets[net.index()].removed {
                            self.activate(net, root);
                        }
                    }
                }
                Prime::Join(j) => {
                    self.matcher.joins[j.index()].unprimed = false;
                    self.left_activate(j, root);
                }
            }
        }
    }
}

/// One of CLIPS's prime joins (the joins its reset drives from the root).
enum Prime {
    /// The join shared by the rules without patterns (the root's terminals here).
    NoPattern,
    /// A leading `test`, `not` or `not (and ...)`.
    Join(JoinId),
}

/// The order of `oldest_first` (partial matches in the order they came) in a CLIPS hashed
/// beta memory, walked bucket by bucket from 0, each bucket from its head: 17 buckets, each
/// match put at the head of bucket `hash % size`, and the table grown eleven-fold (keeping
/// each bucket's order, old buckets in turn) when it holds more than eleven per bucket.
fn clips_bucket_order(oldest_first: &[TokenId], hash: impl Fn(TokenId) -> u64) -> Vec<TokenId> {
    clips_buckets(oldest_first, hash, true)
}

/// [`clips_bucket_order`] for a memory that puts each match at the tail of its bucket
/// (`at_head` false: a join's right memory) or at its head.
fn clips_buckets(
    oldest_first: &[TokenId],
    hash: impl Fn(TokenId) -> u64,
    at_head: bool,
) -> Vec<TokenId> {
    use std::collections::VecDeque;
    let mut size = 17usize;
    let mut buckets: Vec<VecDeque<(u64, TokenId)>> = vec![VecDeque::new(); size];
    for (count, &t) in oldest_first.iter().enumerate() {
        let h = hash(t);
        let bucket = &mut buckets[(h % size as u64) as usize];
        match at_head {
            true => bucket.push_front((h, t)),
            false => bucket.push_back((h, t)),
        }
        if count + 1 > size * 11 {
            let grown = size * 11;
            let mut regrouped: Vec<VecDeque<(u64, TokenId)>> = vec![VecDeque::new(); grown];
            for &(h, t) in buckets.iter().flatten() {
                regrouped[(h % grown as u64) as usize].push_back((h, t));
            }
            buckets = regrouped;
            size = grown;
        }
    }
    buckets.into_iter().flatten().map(|(_, t)| t).collect()
}

/// CLIPS's hash bucket of one value (symbol.c's tables): an integer's absolute value, a
/// float's bytes or a lexeme's characters folded by 127 (each byte a signed char), modulo
/// the table's size; multifields and addresses add nothing reproducible (0).
fn clips_value_bucket(value: &Value) -> u64 {
    let fold = |bytes: &[u8]| {
        bytes.iter().fold(0u64, |tally, &b| {
            tally.wrapping_mul(127).wrapping_add(b as i8 as i64 as u64)
        })
    };
    match value {
        Value::Integer(n) => n.unsigned_abs() % 8191,
        Value::Float(f) => fold(&f.to_ne_bytes()) % 8191,
        Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => fold(s.as_bytes()) % 63559,
        _ => 0,
    }
}
