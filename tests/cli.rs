//! End-to-end tests of the `clipsx` command line: subcommands, exit statuses, console flags.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn clipsx(args: &[&str], dir: &std::path::Path, stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_clipsx"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("clipsx runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

/// A fresh folder holding `files`.
fn workspace(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("clipsx-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn check_accepts_good_files_and_exits_zero() {
    let dir = workspace(
        "check-ok",
        &[
            (
                "rules.clp",
                "(deftemplate t (slot a))\n(defrule r (t (a ?x)) => (printout t ?x crlf))\n",
            ),
            ("script.clp", "(load* rules.clp)\n(host-function 1 2)\n"),
        ],
    );
    let out = clipsx(&["check", "rules.clp", "script.clp"], &dir, "");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("checked 2 files: 0 errors"));
}

#[test]
fn check_reports_every_error_with_location_and_exits_one() {
    let dir = workspace("check-bad", &[(
        "bad.clp",
        "(deftemplate person\n  (slot name (type STRNG)))\n(defrule r (a) (b))\n(deffunction ok () 1)\n",
    )]);
    let out = clipsx(&["check", "bad.clp"], &dir, "");
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("bad.clp:2:20"), "{err}");
    assert!(
        err.contains("Check appropriate syntax for type attribute."),
        "{err}"
    );
    assert!(err.contains("PRNTUTIL2"), "{err}");
    assert!(err.contains("found `STRNG`"), "{err}");
    assert!(err.contains("checked 1 file: 2 errors"), "{err}");
}

#[test]
fn check_load_reports_what_load_reports() {
    let dir = workspace(
        "check-load",
        &[
            ("a.clp", "(deffunction helper (?x) (* 2 ?x))\n"),
            (
                "b.clp",
                "(deffunction uses () (helper 1))\n(deffunction broken () (nofn))\n",
            ),
        ],
    );
    let out = clipsx(&["check", "--load", "a.clp", "b.clp"], &dir, "");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        text(&out.stderr),
        "\n[EXPRNPSR3] b.clp, Line 2: Missing function declaration for 'nofn'.\n\nERROR:\n(deffunction MAIN::broken\n   ()\n   (nofn\n"
    );
    let ok = clipsx(&["check", "--load", "a.clp"], &dir, "");
    assert!(ok.status.success());
}

#[test]
fn console_flags_run_in_order_and_exit_stops() {
    let dir = workspace(
        "flags",
        &[
            ("lib.clp", "(deffunction twice (?x) (* 2 ?x))\n"),
            (
                "main.clp",
                "(printout t (twice 21) crlf)\n(exit)\n(printout t \"not reached\" crlf)\n",
            ),
        ],
    );
    let out = clipsx(&["-l", "lib.clp", "-f2", "main.clp"], &dir, "");
    assert!(out.status.success());
    assert_eq!(text(&out.stdout), "42\n");
}

#[test]
fn batch_with_echo_shows_prompts_commands_and_results() {
    let dir = workspace(
        "echo",
        &[("s.clp", "(+ 1 2)\n(printout t \"hi\" crlf)\n(exit)\n")],
    );
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    assert_eq!(
        text(&out.stdout),
        "CLIPS> (+ 1 2)\n3\nCLIPS> (printout t \"hi\" crlf)\nhi\nCLIPS> (exit)\n"
    );
}

#[test]
fn the_console_prints_false_for_a_failing_procedure_call() {
    // As CLIPS's console does (its test suite's gnrcerr and dfnxerr transcripts): a
    // deffunction, generic function or call-next-method that fails, or an unbound variable,
    // still answers FALSE; a builtin's argument error prints nothing more.
    let program = "(defmethod g ((?x INTEGER)) ?x)\n(g a)\n(deffunction f (?x) (+ ?x 1))\n(f a)\n(call-next-method)\n?unbound\n(sqrt a)\n(exit)\n";
    let dir = workspace("procedure-false", &[("s.clp", program)]);
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    let stdout = text(&out.stdout);
    assert_eq!(stdout.matches("FALSE\n").count(), 4, "{stdout}");
    assert!(
        stdout.ends_with("CLIPS> (sqrt a)\nCLIPS> (exit)\n"),
        "{stdout}"
    );
}

#[test]
fn the_console_prints_a_failing_builtins_value() {
    // After its error, a failing builtin still has a value, which CLIPS's console prints:
    // the one its return type gives (FALSE, "", nil, 0, 0.0, ()), a failing argument
    // included, or the one it chose (1.0 after a division by zero in `/`). Expected output
    // from CLIPS 6.4 (clipspy's Eval prints the same value the console does; clips-ref runs
    // batch*, which prints no values).
    let program = "(/ 4 0)\n(div 7 0)\n(mod 7 0)\n(+ 1 (/ 4 0))\n(bind ?x abc)\n(/ 2 ?x)\n(str-cat (/ 4 0) x)\n(sym-cat (/ 4 0))\n(delete$ (create$ a b) 5 5)\n(format nil \"%d\" (/ 4 0))\n(< 1 ?x)\n(exit)\n";
    let dir = workspace("builtin-error-values", &[("s.clp", program)]);
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    // The error messages go to stderr.
    let expected = "CLIPS> (/ 4 0)\n1.0\nCLIPS> (div 7 0)\n1\nCLIPS> (mod 7 0)\n0\nCLIPS> (+ 1 (/ 4 0))\n0\nCLIPS> (bind ?x abc)\nabc\nCLIPS> (/ 2 ?x)\n0.0\nCLIPS> (str-cat (/ 4 0) x)\n\"\"\nCLIPS> (sym-cat (/ 4 0))\nnil\nCLIPS> (delete$ (create$ a b) 5 5)\n()\nCLIPS> (format nil \"%d\" (/ 4 0))\n\"\"\nCLIPS> (< 1 ?x)\nFALSE\nCLIPS> (exit)\n";
    assert_eq!(text(&out.stdout), expected);
}

#[test]
fn control_forms_have_a_value_and_answer_false_when_they_fail() {
    // progn$ and foreach answer their last action's value (none after a break); a failing
    // if, while, switch, loop-for-count, progn$ or progn answers FALSE. Expected output
    // from CLIPS 6.4 (through clipspy's Eval, as for the test above).
    let program = "(progn$ (?x (create$ 1 2 3)) (* ?x 10))\n(progn$ (?x (create$ 1 2 3)) (if (= ?x 2) then (break)) (* ?x 10))\n(progn$ (?x (create$)) 1)\n(progn$ (?x (create$ 1 2)) (printout t ?x))\n(foreach ?x (create$ a b) (sym-cat ?x ?x))\n(loop-for-count 3 (+ 1 2))\n(bind ?i 0)\n(while (< ?i 3) (bind ?i (+ ?i 1)))\n(progn (bind ?x 0) (progn$ (create$ 1 2 3) (bind ?x (+ ?x ?field))))\n(progn (/ 4 0))\n(progn 1 (/ 4 0))\n(if (/ 4 0) then 1)\n(if TRUE then (/ 4 0))\n(while TRUE (/ 4 0))\n(switch 1 (case 1 then (/ 4 0)))\n(exit)\n";
    let dir = workspace("control-form-values", &[("s.clp", program)]);
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    let expected = "CLIPS> (progn$ (?x (create$ 1 2 3)) (* ?x 10))\n30\nCLIPS> (progn$ (?x (create$ 1 2 3)) (if (= ?x 2) then (break)) (* ?x 10))\nCLIPS> (progn$ (?x (create$)) 1)\nFALSE\nCLIPS> (progn$ (?x (create$ 1 2)) (printout t ?x))\n12CLIPS> (foreach ?x (create$ a b) (sym-cat ?x ?x))\nbb\nCLIPS> (loop-for-count 3 (+ 1 2))\nFALSE\nCLIPS> (bind ?i 0)\n0\nCLIPS> (while (< ?i 3) (bind ?i (+ ?i 1)))\nFALSE\nCLIPS> (progn (bind ?x 0) (progn$ (create$ 1 2 3) (bind ?x (+ ?x ?field))))\nFALSE\nCLIPS> (progn (/ 4 0))\nFALSE\nCLIPS> (progn 1 (/ 4 0))\nFALSE\nCLIPS> (if (/ 4 0) then 1)\nFALSE\nCLIPS> (if TRUE then (/ 4 0))\nFALSE\nCLIPS> (while TRUE (/ 4 0))\nFALSE\nCLIPS> (switch 1 (case 1 then (/ 4 0)))\nFALSE\nCLIPS> (exit)\n";
    assert_eq!(text(&out.stdout), expected);
}

#[test]
fn a_failing_fact_set_query_answers_false_or_nothing_found() {
    // Expected output from CLIPS 6.4 (through clipspy's Eval, as above).
    let program = "(deftemplate MAN (slot n))\n(assert (MAN (n 1)))\n(do-for-all-facts ((?i MAN)) TRUE (+ (eval \"(gensym)\") 2))\n(any-factp ((?i MAN)) (> (/ 4 0) 1))\n(find-all-facts ((?i MAN)) (> (/ 4 0) 1))\n(do-for-fact ((?i MAN)) TRUE (/ 4 0))\n(find-fact ((?i MAN)) (> (/ 4 0) 1))\n(exit)\n";
    let dir = workspace("query-error-values", &[("s.clp", program)]);
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    let expected = "CLIPS> (deftemplate MAN (slot n))\nCLIPS> (assert (MAN (n 1)))\n<Fact-1>\nCLIPS> (do-for-all-facts ((?i MAN)) TRUE (+ (eval \"(gensym)\") 2))\nFALSE\nCLIPS> (any-factp ((?i MAN)) (> (/ 4 0) 1))\nFALSE\nCLIPS> (find-all-facts ((?i MAN)) (> (/ 4 0) 1))\n()\nCLIPS> (do-for-fact ((?i MAN)) TRUE (/ 4 0))\nFALSE\nCLIPS> (find-fact ((?i MAN)) (> (/ 4 0) 1))\n()\nCLIPS> (exit)\n";
    assert_eq!(text(&out.stdout), expected);
}

#[test]
fn the_console_prints_strings_quoted_but_not_escaped() {
    // CLIPS's PrintAtom writes a string result between quotes, its contents as they are.
    let program = "(str-cat \"a\" \"\\\"\" \"b\")\n(create$ \"x\" y)\n(exit)\n";
    let dir = workspace("string-results", &[("s.clp", program)]);
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    let stdout = text(&out.stdout);
    assert!(stdout.contains("\n\"a\"b\"\n"), "{stdout}");
    assert!(stdout.contains("\n(\"x\" y)\n"), "{stdout}");
}

#[test]
fn read_in_a_batch_file_takes_the_next_line_of_the_file() {
    // CLIPS's batch makes the file standard input: (read) takes the line after the command
    // (echoed), and the commands go on after it (the suite's drtest04 does this).
    let program = "(assert-string (str-cat \"(\" (read) \")\"))\nanything\n(printout t (readline) crlf)\na whole line\n(facts)\n(exit)\n";
    let dir = workspace("batch-read", &[("s.clp", program)]);
    let out = clipsx(&["-f", "s.clp"], &dir, "");
    assert_eq!(
        text(&out.stdout),
        "CLIPS> (assert-string (str-cat \"(\" (read) \")\"))\nanything\n<Fact-1>\n\
         CLIPS> (printout t (readline) crlf)\na whole line\na whole line\n\
         CLIPS> (facts)\nf-1     (anything)\nFor a total of 1 fact.\nCLIPS> (exit)\n"
    );
}

#[test]
fn the_console_reads_commands_from_standard_input() {
    let dir = workspace("console", &[]);
    let out = clipsx(
        &[],
        &dir,
        "(deffunction sq (?x)\n  (* ?x ?x))\n(sq 7)\n\"str\"\n(exit)\n",
    );
    assert!(out.status.success());
    assert_eq!(
        text(&out.stdout),
        "CLIPS> CLIPS> 49\nCLIPS> \"str\"\nCLIPS> "
    );
}

#[test]
fn run_loads_files_and_fails_on_errors() {
    let dir = workspace(
        "run",
        &[
            ("ok.clp", "(defglobal ?*x* = (+ 1 2))\n"),
            ("bad.clp", "(defrule r (a) (b))\n"),
        ],
    );
    let ok = clipsx(&["run", "ok.clp"], &dir, "");
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    let bad = clipsx(&["run", "bad.clp"], &dir, "");
    assert_eq!(bad.status.code(), Some(1));
    assert!(text(&bad.stderr).contains(
        "[PRNTUTIL2] bad.clp, Line 1: Syntax Error:  Check appropriate syntax for defrule."
    ));
    let missing = clipsx(&["run", "missing.clp"], &dir, "");
    assert_eq!(missing.status.code(), Some(1));
}

#[test]
fn version_and_help() {
    let dir = workspace("version", &[]);
    let v = clipsx(&["--version"], &dir, "");
    assert!(text(&v.stdout).starts_with("clipsx "));
    let h = clipsx(&["--help"], &dir, "");
    let help = text(&h.stdout);
    assert!(
        help.contains("Examples:") && help.contains("clipsx -f2 script.clp"),
        "{help}"
    );
}

#[test]
fn binary_garbage_is_an_error_not_a_crash() {
    let dir = workspace("garbage", &[]);
    let bytes: Vec<u8> = (0..50_000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 11) as u8)
        .collect();
    std::fs::write(dir.join("g.bin"), &bytes).unwrap();
    let check = clipsx(&["check", "g.bin"], &dir, "");
    assert_eq!(check.status.code(), Some(1));
    let load = clipsx(&["-l", "g.bin"], &dir, "(exit)\n");
    assert!(load.status.success());
    let batch = clipsx(&["-f2", "g.bin"], &dir, "(exit)\n");
    assert!(batch.status.success());
}

fn domain(name: &str) -> String {
    format!("{}/domains/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn run_plays_blocksworld_with_the_priority_selector_by_default() {
    let dir = workspace("bw-priority", &[]);
    let out = clipsx(
        &["run", &domain("blocksworld.clp"), "--seed", "1"],
        &dir,
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    // From seed 1's all-on-table start, the priority selector builds the 6-point tower
    // first, then a 2-point one, in 7 of the 8 seconds of budget.
    assert!(
        stdout.contains("[goal] t=0.0 SELECTED TOWER-C2-A-B-C"),
        "{stdout}"
    );
    assert!(
        stdout.ends_with("[bw] episode over at t=7.0 (no-executable-goal): score 8\n"),
        "{stdout}"
    );
}

#[test]
fn run_with_the_random_selector_is_deterministic_for_a_seed() {
    let dir = workspace("bw-random", &[]);
    let bw = domain("blocksworld.clp");
    let play = |seed: &str| {
        let out = clipsx(
            &["run", &bw, "--selector", "random", "--seed", seed],
            &dir,
            "",
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        text(&out.stdout)
    };
    let first = play("3");
    assert_eq!(first, play("3"));
    assert!(first.ends_with("score 2\n"), "{first}");
    assert_ne!(first, play("1"));
}

#[test]
fn run_refuses_an_unknown_selector_and_a_domain_without_goals() {
    let dir = workspace(
        "bw-bad-selector",
        &[("plain.clp", "(defrule r => (printout t hi crlf))\n")],
    );
    let out = clipsx(
        &["run", &domain("blocksworld.clp"), "--selector", "nosuch"],
        &dir,
        "",
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("unknown selector nosuch"),
        "{}",
        text(&out.stderr)
    );
    let out = clipsx(&["run", "plain.clp", "--selector", "random"], &dir, "");
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("needs a goal-reasoning domain"));
    assert_eq!(text(&out.stdout), "");
}

#[test]
fn spaces_prints_blocksworlds_features_actions_and_hash() {
    let dir = workspace("bw-spaces", &[]);
    let out = clipsx(&["spaces", &domain("blocksworld.clp")], &dir, "");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.starts_with("schema hash 9931b957ad82992f\n"),
        "{stdout}"
    );
    assert!(stdout.contains("observation: 36 features (35 predicate groundings, 1 numeric)"));
    assert!(stdout.contains("     6 on(A#B)\n"), "{stdout}");
    assert!(stdout.contains("    35 time\n"), "{stdout}");
    assert!(stdout.contains("actions: 80\n"), "{stdout}");
    assert!(
        stdout.contains("     0 TowerC1#upper#A#lower#B\n"),
        "{stdout}"
    );
    assert!(
        stdout.ends_with("    79 TowerC2#top#E#middle#D#bottom#C\n"),
        "{stdout}"
    );
    // A file that is not a goal-reasoning domain has no spaces.
    let dir = workspace(
        "plain-spaces",
        &[("plain.clp", "(defrule r => (printout t hi crlf))\n")],
    );
    let out = clipsx(&["spaces", "plain.clp"], &dir, "");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("cannot be built"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn run_with_the_rl_selector_needs_a_fitting_policy() {
    let dir = workspace("bw-rl-policy", &[("bad.json", "{not json")]);
    let bw = domain("blocksworld.clp");
    let out = clipsx(&["run", &bw, "--selector", "rl"], &dir, "");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("needs --policy"),
        "{}",
        text(&out.stderr)
    );
    let out = clipsx(
        &["run", &bw, "--selector", "rl", "--policy", "bad.json"],
        &dir,
        "",
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("not valid JSON"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn train_then_eval_and_run_with_the_trained_policy() {
    let dir = workspace("rl-train", &[]);
    let bandit = format!("{}/tests/rl/bandit.clp", env!("CARGO_MANIFEST_DIR"));
    let out = clipsx(
        &[
            "train",
            &bandit,
            "--out",
            "pol/bandit",
            "--steps",
            "256",
            "--envs",
            "2",
            "--n-steps",
            "64",
            "--batch-size",
            "32",
            "--learning-rate",
            "0.003",
            "--seed",
            "3",
        ],
        &dir,
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("trained 256 steps ("), "{stdout}");
    assert!(stdout.contains("wrote pol/bandit.safetensors, pol/bandit.json, pol/bandit.csv"));
    // The progress line: steps, episodes, mean score, steps/s.
    let progress = text(&out.stderr);
    assert!(
        progress.contains("steps       256/256  episodes"),
        "{progress}"
    );
    assert!(
        progress.contains("mean score") && progress.contains("steps/s"),
        "{progress}"
    );
    for f in ["bandit.safetensors", "bandit.json", "bandit.csv"] {
        assert!(dir.join("pol").join(f).exists(), "{f}");
    }

    let out = clipsx(
        &[
            "eval",
            &bandit,
            "--selector",
            "random,central,rl",
            "--policy",
            "pol/bandit",
            "--games",
            "20",
            "--json",
        ],
        &dir,
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for sel in ["random", "central", "rl"] {
        let score = &json[sel]["score"];
        assert_eq!(score["n"], 20, "{json}");
        for k in ["mean", "median", "stdev", "min", "max"] {
            assert!(score[k].is_number(), "{sel} {k}: {json}");
        }
    }
    let out = clipsx(
        &[
            "eval",
            &bandit,
            "--selector",
            "central,random",
            "--games",
            "5",
        ],
        &dir,
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(
        table.starts_with("selector       N     mean   median    stdev      min      max\n"),
        "{table}"
    );
    assert!(table.contains("\ncentral        5 "), "{table}");

    // run --selector rl follows the policy through the library's selection hook.
    assert_bandit_follows(&dir, &bandit, "pol/bandit.json");
}

/// `clipsx run` of the bandit domain with `policy` (seed 2) succeeds and selects a pull.
fn assert_bandit_follows(dir: &std::path::Path, bandit: &str, policy: &str) {
    let out = clipsx(
        &[
            "run",
            bandit,
            "--selector",
            "rl",
            "--policy",
            policy,
            "--seed",
            "2",
        ],
        dir,
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("SELECTED PULL-"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn the_console_trains_saves_and_the_saved_policy_plays() {
    let dir = workspace("rl-console-train", &[]);
    let bandit = format!("{}/tests/rl/bandit.clp", env!("CARGO_MANIFEST_DIR"));
    // Piped input: CLIPS's plain console, the same commands as the REPL.
    let script = format!(
        "(load \"{bandit}\")\n(rl-train 256 2 3 n-steps 64 batch-size 32 learning-rate 0.003)\n(rl-save-policy \"pol/console\")\n(reset)\n(run 1)\n(rl-predict)\n(exit)\n"
    );
    std::fs::create_dir_all(dir.join("pol")).unwrap();
    let out = clipsx(&[], &dir, &script);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout.contains("[rl-train] 256 decisions, 256 episodes on 2 engines: mean score of the last 100 episodes "),
        "{stdout}"
    );
    assert!(stdout.contains("(PULL-"), "rl-predict answers: {stdout}");
    for f in ["console.safetensors", "console.json"] {
        assert!(dir.join("pol").join(f).exists(), "{f}");
    }
    // The saved policy is a policy like clipsx train's: its record names the console's
    // file, and clipsx run follows it.
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("pol/console.json")).unwrap()).unwrap();
    assert_eq!(json["training"]["steps"], 256, "{json}");
    assert_eq!(json["training"]["domain"], bandit.as_str(), "{json}");
    assert_bandit_follows(&dir, &bandit, "pol/console");
}

#[test]
fn the_shipped_blocksworld_policy_fits_the_domain_and_plays() {
    let dir = workspace("bw-shipped-policy", &[]);
    let policy = format!("{}/policies/blocksworld", env!("CARGO_MANIFEST_DIR"));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{policy}.json")).unwrap()).unwrap();
    assert_eq!(meta["schema_hash"], "9931b957ad82992f");
    assert_eq!(meta["format"], "clipsx-policy");
    let out = clipsx(
        &[
            "run",
            &domain("blocksworld.clp"),
            "--selector",
            "rl",
            "--policy",
            &policy,
            "--seed",
            "1",
        ],
        &dir,
        "",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    // From seed 1's all-on-table start it builds the 6-point tower first, then a 2-point one.
    assert!(
        stdout.contains("[goal] t=0.0 SELECTED TOWER-C2-"),
        "{stdout}"
    );
    assert!(stdout.ends_with("score 8\n"), "{stdout}");
}

/// The final line of an RCLL game: `[rcll] game over: points N deliveries D late L`.
fn rcll_final_line(stdout: &str) -> (i64, i64, i64) {
    let last = stdout.lines().last().unwrap_or("");
    let words: Vec<&str> = last.split(' ').collect();
    assert_eq!(
        words.len(),
        9,
        "final line has the wrong shape: {last:?}\n{stdout}"
    );
    assert_eq!(
        (words[0], words[1], words[2], words[3], words[5], words[7]),
        ("[rcll]", "game", "over:", "points", "deliveries", "late"),
        "final line has the wrong shape: {last:?}"
    );
    let n = |w: &str| w.parse::<i64>().expect("a number in the final line");
    (n(words[4]), n(words[6]), n(words[8]))
}

#[test]
fn run_plays_an_rcll_game_deterministically_for_a_seed() {
    // Run from the repository root, as documented: rcll.clp finds domains/rcll/ from there.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let play = |selector: &str, seed: &str| {
        let out = clipsx(
            &[
                "run",
                "domains/rcll.clp",
                "--selector",
                selector,
                "--seed",
                seed,
            ],
            root,
            "",
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert_eq!(text(&out.stderr), "");
        text(&out.stdout)
    };
    let first = play("central", "1");
    assert!(first.contains("[rcll] ---- game report ----"), "{first}");
    assert!(first.contains("[rcll] points by reason:"), "{first}");
    let (points, deliveries, late) = rcll_final_line(&first);
    assert!(
        points > 0 && deliveries > 0 && late <= deliveries,
        "{first}"
    );
    assert_eq!(first, play("central", "1"));
    assert_ne!(first, play("central", "2"));
    let random = play("random", "1");
    rcll_final_line(&random);
    assert_eq!(random, play("random", "1"));
}

#[test]
fn watch_statistics_reports_each_run() {
    let program = "(deftemplate a (slot x))\n\
        (defrule r1 (a (x ?x)) => (assert (b ?x)))\n\
        (defrule r2 (b ?x) => )\n\
        (watch statistics)\n\
        (assert (a (x 1)) (a (x 2)))\n\
        (run)\n\
        (unwatch statistics)\n\
        (run)\n\
        (exit)\n";
    let dir = workspace("statistics", &[("stats.clp", program)]);
    let out = clipsx(&["-f2", "stats.clp"], &dir, "");
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    // The run time varies; everything else is what CLIPS 6.4 prints for this program.
    assert!(lines[0].starts_with("4 rules fired"), "{stdout}");
    let rest: Vec<&str> = lines
        .iter()
        .copied()
        .skip_while(|l| !l.contains("mean number of facts"))
        .collect();
    assert_eq!(
        rest,
        [
            "3 mean number of facts (4 maximum).",
            "0 mean number of instances (0 maximum).",
            "1 mean number of activations (2 maximum).",
        ],
        "{stdout}"
    );
}

#[test]
fn plot_draws_a_training_csv_and_names_what_is_wrong_with_a_bad_one() {
    let csv = "steps,episodes,mean_score\n512,600,3.1\n1024,1200,4.2\n";
    let dir = workspace(
        "plot-csv",
        &[("run.csv", csv), ("bad.csv", "steps,episodes\n1,2\n")],
    );
    let out = clipsx(&["plot", "run.csv"], &dir, "");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), "wrote run.png\n");
    let png = std::fs::read(dir.join("run.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let out = clipsx(&["plot", "bad.csv", "--out", "bad.png"], &dir, "");
    assert!(!out.status.success());
    assert_eq!(
        text(&out.stderr),
        "clipsx plot: bad.csv: no column 'mean_score' in the header\n"
    );
    assert!(!dir.join("bad.png").exists());
}
