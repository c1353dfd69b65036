//! clipsx-rl: reinforcement-learning goal selection as part of the language.
//!
//! A domain written on the goal-reasoning library declares (or defaults) its spaces in
//! facts (`stdlib/clp/rl.clp`); this crate builds the observation and action spaces from
//! them ([`spaces`]), the observation and mask of a decision ([`observe`]), asks the
//! active selector ([`select`]: a policy, random, or the trainer) through the builtin
//! `(rl-select-goal)` ([`builtins`]), stores policies in SB3's layout ([`policy`]), trains
//! them with sb3-contrib's MaskablePPO ([`ppo`], [`train`]) and compares selectors
//! ([`eval`]). The folder's README has a table of the modules.

pub mod builtins;
pub mod console;
pub mod driver;
pub mod eval;
pub mod facts;
pub mod imitate;
pub mod nn;
pub mod observe;
pub mod plot;
pub mod policy;
pub mod ppo;
pub mod rng;
pub mod select;
pub mod spaces;
pub mod stepper;
pub mod train;

pub use builtins::install;
pub use policy::Policy;
pub use spaces::Spaces;
