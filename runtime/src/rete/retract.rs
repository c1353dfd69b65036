//! Taking matches away: a retracted fact's alpha matches and the tokens made from them, a
//! token's descendants and activations in the order CLIPS deletes partial matches, and what
//! a not, exists or negated conjunction does when the matches that held it go.

use super::*;

impl Environment {
    /// Removes a retracted fact's matches, the tokens built on them, and lets through the
    /// tokens they blocked.
    pub(crate) fn match_retract(&mut self, fact: FactId) {
        let Some(ids) = self.matcher.matches_by_fact.remove(&fact) else {
            return;
        };
        self.matcher.matches_by_fact.release_spare();
        // The newest match first: CLIPS keeps a fact's pattern matches newest first.
        for id in ids.into_iter().rev() {
            let m = &mut self.matcher;
            let record = m.matches.get_mut(id.0).expect("live match");
            record.dying = true;
            let a = record.alpha;
            m.alphas[a.index()].matches.unlink(&mut m.matches, id.0);
            m.unfile_match(id);
            // Newest first, as CLIPS walks the partial matches made from an alpha match.
            let tokens: SmallVec<[TokenId; 8]> = m.tokens_of_match(id).rev().collect();
            for token in tokens {
                self.remove_token(token);
            }
            let record = self
                .matcher
                .matches
                .get_mut(id.0)
                .expect("kept while dying");
            let blocking = record.blocking.take().unwrap_or_default();
            self.matcher.matches.free(id.0);
            // The most recently blocked first, as CLIPS takes them.
            for (token, join) in blocking.iter().rev() {
                self.unblock(token, join, id);
            }
        }
    }

    /// Removes `parent`'s tokens at join `j` (a not that became blocked, an exists or a
    /// negated conjunction whose state changed).
    pub(super) fn remove_child_at(&mut self, parent: TokenId, j: JoinId) {
        let children: SmallVec<[TokenId; 8]> = self.matcher.tokens_at(parent, j).collect();
        for c in children {
            self.remove_token(c);
        }
    }

    /// Match `m`, which satisfied `token`'s not/exists join `j`, is gone.
    pub(super) fn unblock(&mut self, token: TokenId, j: JoinId, m: MatchId) {
        if !self.matcher.live(token) {
            return;
        }
        let negations = self.matcher.negations_mut(token);
        negations.blocked_by.retain(|b| *b != (m, j));
        let count = self.matcher.count_mut(token, j);
        *count = count.saturating_sub(1);
        if *count > 0 {
            return;
        }
        match self.matcher.joins[j.index()].kind.shape() {
            JoinShape::Not => {
                if !(self.matcher.joins[j.index()].unprimed && token == self.matcher.root)
                    && self.secondary_holds(j, token)
                {
                    self.pass(j, token, None);
                }
            }
            JoinShape::Exists => self.remove_child_at(token, j),
            JoinShape::Positive | JoinShape::Other => {}
        }
    }

    /// Removes a token, its descendants and their activations. The token leaves its lists
    /// first, so nothing walks it while its descendants go; its slot is freed last.
    pub(super) fn remove_token(&mut self, id: TokenId) {
        if !self.matcher.live(id) {
            return;
        }
        self.unlink_token(id);
        self.tms_token_removed(id);
        self.remove_descendants(id);
        // What the rest needs is taken out, and the token dropped where it lies.
        let token = self.matcher.token_mut(id);
        let join = token.join;
        let negations = token.negations.take();
        let indexed = std::mem::take(&mut token.indexed);
        self.matcher.tokens.free(id.0);
        if join.is_some() {
            self.left_index_remove(id, &indexed);
        }
        let (blocked_by, counts_for) = match &negations {
            Some(n) => (&n.blocked_by[..], n.counts_for),
            None => (&[][..], None),
        };
        for (m, j) in blocked_by {
            if let Some(record) = self.matcher.matches.get_mut(m.0) {
                if let Some(blocking) = &mut record.blocking {
                    blocking.remove((id, *j));
                }
            }
        }
        if let Some(first) = counts_for {
            let more = if self.matcher.more_counts_for.is_empty() {
                Vec::new()
            } else {
                self.matcher.more_counts_for.remove(&id).unwrap_or_default()
            };
            if !self.matcher.dropping {
                // The newest count first, as CLIPS deletes the copies it made.
                for (owner, c) in more.into_iter().rev().chain(std::iter::once(first)) {
                    self.uncount_complete_match(owner, c);
                }
            }
        }
    }

    /// Takes token `id` out of its parent's children, its join's memory and its alpha
    /// match's tokens, and marks it dying. Its parent and its match stay in their arenas
    /// until all that was made from them is gone, so their lists are there to leave.
    fn unlink_token(&mut self, id: TokenId) {
        let m = &mut self.matcher;
        let token = m.tokens.get_mut(id.0).expect("live token");
        token.dying = true;
        let (parent, join, matched) = (token.parent, token.join, token.matched);
        if let Some(p) = parent {
            let mut siblings = m.token(p).children;
            siblings.unlink(&mut m.tokens, id.0);
            m.token_mut(p).children = siblings;
        }
        if let Some(j) = join {
            m.joins[j.index()].memory.unlink(&mut m.tokens, id.0);
        }
        if let Some(a) = matched {
            let record = m.matches.get_mut(a.0).expect("a token's match outlives it");
            record.tokens.unlink(&mut m.tokens, id.0);
        }
    }

    /// A complete match of the sub-chain of the negated (or exists) conjunction `c` that
    /// counted for `owner` is gone: the owner may pass again (or stop passing).
    pub(super) fn uncount_complete_match(&mut self, owner: TokenId, c: JoinId) {
        if !self.matcher.live(owner) {
            return;
        }
        let count = self.matcher.count_mut(owner, c);
        if *count == 0 {
            return; // it was not counted (it came while `c` was unprimed)
        }
        *count -= 1;
        if *count == 0 {
            if self.conjunction_exists(c) {
                self.remove_child_at(owner, c);
            } else if !(self.matcher.joins[c.index()].unprimed && owner == self.matcher.root) {
                self.pass(c, owner, None);
            }
        }
    }

    /// Removes what was made from `token` (out of its lists) the way CLIPS deletes the
    /// partial matches made from one: CLIPS makes one copy of a partial match per successor
    /// of its join, in successor order (newest successor first), and deletes them newest
    /// first, so here the oldest successor goes first, after the successors a later rule's
    /// incremental reset copied the token to (newer copies, newest first; see
    /// [`Matcher::late_copies`]); at a successor join, the newest child token first, each
    /// with what was made from it. Without child tokens, only the activations show, and
    /// their ids give the order of their making exactly (also for a rule added after the
    /// token).
    pub(super) fn remove_descendants(&mut self, id: TokenId) {
        let late = match self.matcher.late_copies.is_empty() {
            true => None,
            false => {
                let late = self.matcher.late_copies.remove(&id);
                self.matcher.late_copies.release_spare();
                late
            }
        };
        // A dying token's activations are only read here.
        let token = self.matcher.token_mut(id);
        let activations = std::mem::take(&mut token.activations);
        let (join, childless) = (token.join, token.children.is_empty());
        let successors = match join {
            Some(j) => self.matcher.joins[j.index()].children.len(),
            None => self.matcher.root_children.len(),
        };
        if childless {
            let mut activations = activations;
            activations.sort_unstable_by_key(|a| std::cmp::Reverse(*a));
            for a in activations {
                self.deactivate(a);
            }
            return;
        }
        // Each removal unlinks the child, so the children are listed before any goes.
        let children: SmallVec<[TokenId; 8]> = self.matcher.children(id).collect();
        if successors <= 1 {
            for &t in children.iter().rev() {
                self.remove_token(t);
            }
            for &a in activations.iter().rev() {
                self.deactivate(a);
            }
            return;
        }
        // The whole order is settled before anything goes: removing one token can make
        // others, which may reuse the ids of tokens already removed, so each id is visited
        // once.
        let mut plan: Vec<Made> = Vec::with_capacity(children.len() + activations.len());
        let late = late.unwrap_or_default();
        let in_order: SmallVec<[Child; 4]> = (0..successors)
            .rev()
            .map(|k| match join {
                Some(j) => self.matcher.joins[j.index()].children[k],
                None => self.matcher.root_children[k],
            })
            .collect();
        let order = late
            .iter()
            .rev()
            .copied()
            .filter(|c| in_order.contains(c))
            .chain(in_order.iter().copied().filter(|c| !late.contains(c)));
        for child in order {
            match child {
                Child::Terminal(net) => plan.extend(
                    activations
                        .iter()
                        .rev()
                        .filter(|a| self.matcher.agenda.get(**a).is_some_and(|a| a.net == net))
                        .map(|a| Made::Activation(*a)),
                ),
                Child::Join(c) => plan.extend(
                    children
                        .iter()
                        .rev()
                        .filter(|t| self.matcher.token(**t).join == Some(c))
                        .map(|t| Made::Token(*t)),
                ),
                Child::Closes(_) => {}
            }
        }
        for made in plan {
            match made {
                Made::Token(t) => self.remove_token(t),
                Made::Activation(a) => self.deactivate(a),
            }
        }
    }

    /// Takes an activation off the agenda, with the watch trace.
    pub(super) fn deactivate(&mut self, a: ActivationId) {
        if let Some(activation) = self.matcher.agenda.remove(a) {
            if self.watch.activations {
                let line = format!("<== Activation {}\n", self.activation_line(&activation));
                self.write("wtrace", &line);
            }
        }
    }
}
