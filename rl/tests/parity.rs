//! The MLP and MaskablePPO math against reference numbers: `fixtures/ppo_reference.json`,
//! made by `fixtures/make_ppo_reference.py` (numpy, float64, sb3-contrib's formulas,
//! finite-difference gradients; torch is not installable here, see the script).

use clipsx_rl::nn::{Linear, Mlp};
use clipsx_rl::policy::Policy;
use clipsx_rl::ppo::{evaluate, Adam, Hyper, Samples};
use serde_json::Value;

fn fixture() -> Value {
    let text = include_str!("fixtures/ppo_reference.json");
    serde_json::from_str(text).unwrap()
}

fn floats(v: &Value) -> Vec<f32> {
    match v {
        Value::Array(a) => a.iter().flat_map(floats).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap() as f32],
        Value::Bool(b) => vec![if *b { 1.0 } else { 0.0 }],
        _ => panic!("not numeric: {v}"),
    }
}

fn tower(v: &Value) -> Mlp {
    Mlp {
        layers: v
            .as_array()
            .unwrap()
            .iter()
            .map(|wb| {
                let w = &wb[0];
                let n_out = w.as_array().unwrap().len();
                let n_in = w[0].as_array().unwrap().len();
                Linear {
                    n_in,
                    n_out,
                    w: floats(w),
                    b: floats(&wb[1]),
                }
            })
            .collect(),
    }
}

fn policy(params: &Value, n_obs: usize, n_act: usize) -> Policy {
    let spaces = clipsx_rl::Spaces::from_names(
        (0..n_obs).map(|i| format!("f{i}()")).collect(),
        (0..n_act).map(|i| format!("A#{i}")).collect(),
    );
    let mut p = Policy::new(&spaces, &[1], &[1], 0);
    p.actor = tower(&params["actor"]);
    p.critic = tower(&params["critic"]);
    p
}

fn close(what: &str, got: &[f32], want: &[f32], tol: f32) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * (1.0 + w.abs()),
            "{what}[{i}]: got {g}, want {w}"
        );
    }
}

fn params_of(p: &Policy) -> Vec<f32> {
    p.actor
        .layers
        .iter()
        .chain(&p.critic.layers)
        .flat_map(|l| l.w.iter().chain(&l.b).copied().collect::<Vec<_>>())
        .collect()
}

fn expected_params(v: &Value) -> Vec<f32> {
    let mut out = Vec::new();
    for t in ["actor", "critic"] {
        for wb in v[t].as_array().unwrap() {
            out.extend(floats(&wb[0]));
            out.extend(floats(&wb[1]));
        }
    }
    out
}

#[test]
fn forward_losses_gradients_and_adam_match_the_reference() {
    let f = fixture();
    let (n_obs, n_act) = (
        f["obs_dim"].as_u64().unwrap() as usize,
        f["n_actions"].as_u64().unwrap() as usize,
    );
    let e = &f["expected"];
    let h = &f["hyper"];
    let hyper = Hyper {
        clip_range: h["clip_range"].as_f64().unwrap() as f32,
        ent_coef: h["ent_coef"].as_f64().unwrap() as f32,
        vf_coef: h["vf_coef"].as_f64().unwrap() as f32,
        max_grad_norm: h["max_grad_norm"].as_f64().unwrap() as f32,
        learning_rate: h["learning_rate"].as_f64().unwrap() as f32,
        ..Hyper::default()
    };
    let mut p = policy(&f["params"], n_obs, n_act);
    let masks: Vec<bool> = floats(&f["masks"]).iter().map(|x| *x != 0.0).collect();
    let samples = Samples {
        obs_dim: n_obs,
        n_actions: n_act,
        obs: floats(&f["obs"]),
        masks,
        actions: floats(&f["actions"]).iter().map(|a| *a as usize).collect(),
        logp: floats(&f["old_logp"]),
        advantages: floats(&f["advantages"]),
        returns: floats(&f["returns"]),
    };

    // Forward: logits of every row.
    let mut scratch = Default::default();
    let logits: Vec<f32> = (0..samples.len())
        .flat_map(|i| p.logits(&samples.obs[i * n_obs..(i + 1) * n_obs], &mut scratch))
        .collect();
    close("logits", &logits, &floats(&e["logits"]), 1e-5);

    let ev = evaluate(&p, &samples, &hyper);
    close("logp", &ev.logp, &floats(&e["logp"]), 1e-5);
    close("entropy", &ev.entropy, &floats(&e["entropy"]), 1e-5);
    close("values", &ev.values, &floats(&e["values"]), 1e-5);
    let l = &ev.losses;
    close(
        "policy loss",
        &[l.policy_gradient_loss],
        &floats(&e["pg"]),
        1e-5,
    );
    close("value loss", &[l.value_loss], &floats(&e["value"]), 1e-5);
    close(
        "entropy loss",
        &[l.entropy_loss],
        &floats(&e["entropy_loss"]),
        1e-5,
    );
    close("loss", &[l.loss], &floats(&e["loss"]), 1e-5);

    let mut g = ev.grads;
    let norm = g.clip(hyper.max_grad_norm);
    close("grad norm", &[norm], &floats(&e["grad_norm"]), 1e-4);
    let got: Vec<f32> = g
        .actor
        .iter()
        .chain(&g.critic)
        .flat_map(|l| l.w.iter().chain(&l.b).copied().collect::<Vec<_>>())
        .collect();
    close(
        "clipped gradients",
        &got,
        &floats(&e["clipped_grads"]),
        1e-4,
    );

    let mut adam = Adam::new(&mut p, hyper.learning_rate);
    adam.step(&mut p, &mut g);
    close(
        "after one Adam step",
        &params_of(&p),
        &expected_params(&e["params_after_1"]),
        2e-5,
    );
    let mut g2 = evaluate(&p, &samples, &hyper).grads;
    g2.clip(hyper.max_grad_norm);
    adam.step(&mut p, &mut g2);
    close(
        "after two Adam steps",
        &params_of(&p),
        &expected_params(&e["params_after_2"]),
        2e-5,
    );
}
