//! The console's commands share their variables: a `bind` at the prompt (and under `-f`,
//! which echoes as the prompt does) lasts for the next commands, as in CLIPS's console;
//! under `batch*` (`-f2`) each command starts with none.

use clipsx_lang::SourceFile;
use clipsx_runtime::router::SharedCapture;
use clipsx_runtime::BatchMode;
use std::sync::Arc;

fn run(mode: BatchMode) -> String {
    let mut env = clipsx_stdlib::environment();
    let out = SharedCapture::default();
    env.set_output(Box::new(out.clone()));
    let file = SourceFile::new("cmds", "(bind ?x 5)\n(+ ?x 1)\n");
    env.batch_source(Arc::new(file), mode);
    out.take()
}

#[test]
fn a_bind_at_the_prompt_lasts_for_the_next_commands() {
    assert_eq!(
        run(BatchMode::Echo),
        "CLIPS> (bind ?x 5)\n5\nCLIPS> (+ ?x 1)\n6\nCLIPS> "
    );
}

#[test]
fn under_batch_star_each_command_starts_without_variables() {
    let text = run(BatchMode::Silent);
    assert!(
        text.contains("[EVALUATN1] Variable ?x is unbound."),
        "{text}"
    );
}
