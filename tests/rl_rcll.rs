//! RCLL's RL spaces at work: a game played through `(rl-select-goal)` sees every parameter
//! of its predicates (the original work's observation grounded only the first one and so
//! was mostly empty), numeric features that move, and production sub-goals in the mask.

use clipsx::rl::observe::Decision;
use clipsx::rl::select::{set_selector, with_state, Choice, Selector};
use std::sync::{Arc, Mutex};

/// A uniformly random selector that keeps every decision it saw.
struct Recorder {
    seen: Arc<Mutex<Vec<Decision>>>,
    state: u64,
}

impl Selector for Recorder {
    fn name(&self) -> &'static str {
        "recorder"
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String> {
        self.seen.lock().unwrap().push(d.clone());
        let legal: Vec<usize> = (0..d.mask.len()).filter(|&i| d.mask[i]).collect();
        if legal.is_empty() {
            return Ok(Choice::Decline);
        }
        self.state = self
            .state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        Ok(Choice::Action(
            legal[(self.state >> 33) as usize % legal.len()],
        ))
    }
}

#[test]
fn an_rcll_game_through_rl_select_goal_observes_every_parameter() {
    // domains/rcll.clp finds its parts relative to the working directory (the package root).
    let mut env = clipsx::Environment::new();
    env.set_output(Box::new(clipsx::runtime::router::Capture::default()));
    let source = std::fs::read_to_string("domains/rcll.clp").unwrap();
    assert!(env.load_str(&source), "domains/rcll.clp did not load");
    let seen = Arc::new(Mutex::new(Vec::new()));
    set_selector(
        &mut env,
        Box::new(Recorder {
            seen: seen.clone(),
            state: 7,
        }),
    );
    let ep = clipsx::rl::driver::play(&mut env, "rl", 4242);
    let spaces = with_state(&mut env, |s, e| s.spaces(e)).unwrap();
    let seen = seen.lock().unwrap();
    assert!(ep.ended, "the game ends the episode");
    assert!(ep.score > 0.0, "a random player scores some points");
    assert!(seen.len() >= 30, "only {} decisions in a game", seen.len());
    assert_eq!(ep.decisions as usize, seen.len());

    let feature = |name: &str| {
        (spaces.features.iter().position(|f| f == name)).unwrap_or_else(|| panic!("no {name}"))
    };
    let set = |d: &Decision, name: &str| d.obs[feature(name)] == 1.0;
    // Two-parameter predicates are observed as the facts are (order-complexity, mps-state).
    let first = &seen[0];
    let complexities = ["C0", "C1", "C2", "C3"];
    for o in 1..=10 {
        let n = complexities
            .iter()
            .filter(|c| set(first, &format!("order-complexity(O{o}#{c})")))
            .count();
        assert_eq!(n, 1, "order O{o} has exactly one complexity");
    }
    assert!(seen.iter().any(|d| set(d, "mps-state(C-BS#IDLE)")));
    assert!(seen.iter().any(|d| !set(d, "mps-state(C-CS1#IDLE)")));
    // The observation changes during the game: predicates and numeric features.
    let ones = |d: &Decision| {
        d.obs[..spaces.n_predicate]
            .iter()
            .filter(|x| **x == 1.0)
            .count()
    };
    let counts: std::collections::BTreeSet<usize> = seen.iter().map(ones).collect();
    assert!(
        counts.len() > 3,
        "predicate features barely change: {counts:?}"
    );
    assert!(ones(first) > 20, "the first observation is nearly empty");
    let time = feature("time");
    assert!(seen.last().unwrap().obs[time] > 0.5);
    assert!(first.obs[feature("end-O1")] > 0.9, "O1 is a standing order");
    // Production steps, sub-goals of the order trees, are chosen through the mask.
    let chosen_production = seen
        .iter()
        .any(|d| (0..d.mask.len()).any(|a| d.mask[a] && spaces.actions[a].starts_with("MOUNT-")));
    assert!(chosen_production, "no MOUNT-* action was ever legal");
    for d in seen.iter() {
        for a in 0..d.mask.len() {
            assert_eq!(
                d.mask[a],
                d.goal[a].is_some(),
                "legal actions name their goal"
            );
        }
    }
}
