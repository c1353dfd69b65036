//! The procedural special forms. Their syntax is read by `clipsx-lang` and their evaluation
//! is the evaluator's; registering them here makes them known names with CLIPS's arities.

use clipsx_runtime::Registry;

pub fn install(r: &mut Registry) {
    for name in [
        "if",
        "while",
        "loop-for-count",
        "switch",
        "progn",
        "progn$",
        "foreach",
        "bind",
        "return",
        "break",
        "any-factp",
        "find-fact",
        "find-all-facts",
        "do-for-fact",
        "do-for-all-facts",
        "delayed-do-for-all-facts",
    ] {
        r.special_form(name);
    }
}
