//! A MaskablePPO "MlpPolicy": separate actor and critic towers of Tanh layers, stored as
//! `NAME.safetensors` (tensor names and layout of SB3's `policy.state_dict()`) beside
//! `NAME.json` (dimensions, activation, mask fill, the spaces' names and schema hash,
//! training settings and provenance). See `docs` in the crate README.

use crate::nn::{argmax_masked, masked, Linear, Mlp, MASK_FILL};
use crate::rng::Rng;
use crate::spaces::Spaces;
use safetensors::tensor::{Dtype, SafeTensors, TensorView};
use serde_json::{json, Value as Json};
use std::path::{Path, PathBuf};

pub const FORMAT: &str = "clipsx-policy";
pub const FORMAT_VERSION: u64 = 1;

#[derive(Clone, Debug, PartialEq)]
pub struct Policy {
    /// `mlp_extractor.policy_net` layers, then `action_net`.
    pub actor: Mlp,
    /// `mlp_extractor.value_net` layers, then `value_net`.
    pub critic: Mlp,
    pub features: Vec<String>,
    pub actions: Vec<String>,
    pub hash: u64,
    /// Free-form training record written to the JSON (`training`, `provenance`).
    pub training: Json,
}

/// What one forward pass of the actor says about a decision.
pub struct Prediction {
    pub action: usize,
    pub probability: f32,
}

impl Policy {
    /// A fresh policy for `spaces` with SB3's orthogonal initialisation: gain √2 for the
    /// hidden layers, 0.01 for `action_net`, 1 for `value_net`, zero biases.
    pub fn new(spaces: &Spaces, pi: &[usize], vf: &[usize], seed: u64) -> Policy {
        let mut rng = Rng::new(seed);
        let tower = |sizes: &[usize], out: usize, gain_out: f32, rng: &mut Rng| {
            let mut layers = Vec::new();
            let mut n_in = spaces.obs_dim();
            for &h in sizes {
                layers.push(Linear::orthogonal(n_in, h, 2f32.sqrt(), rng));
                n_in = h;
            }
            layers.push(Linear::orthogonal(n_in, out, gain_out, rng));
            Mlp { layers }
        };
        let actor = tower(pi, spaces.n_actions(), 0.01, &mut rng);
        let critic = tower(vf, 1, 1.0, &mut rng);
        Policy {
            actor,
            critic,
            features: spaces.features.clone(),
            actions: spaces.actions.clone(),
            hash: spaces.hash,
            training: Json::Null,
        }
    }

    pub fn obs_dim(&self) -> usize {
        self.actor.n_in()
    }

    pub fn n_actions(&self) -> usize {
        self.actor.n_out()
    }

    pub fn logits(&self, obs: &[f32], scratch: &mut [Vec<f32>; 2]) -> Vec<f32> {
        self.actor.forward_one(obs, scratch)
    }

    pub fn value(&self, obs: &[f32], scratch: &mut [Vec<f32>; 2]) -> f32 {
        self.critic.forward_one(obs, scratch)[0]
    }

    /// The deterministic choice: argmax of the masked logits, with its probability.
    pub fn predict(
        &self,
        obs: &[f32],
        mask: &[bool],
        scratch: &mut [Vec<f32>; 2],
    ) -> Option<Prediction> {
        let logits = self.logits(obs, scratch);
        let action = argmax_masked(&logits, mask)?;
        let m = masked(&logits, mask);
        Some(Prediction {
            action,
            probability: m.prob[action],
        })
    }

    /// Whether this policy was trained for `spaces`; if not, what differs.
    pub fn check(&self, spaces: &Spaces) -> Result<(), String> {
        if self.hash == spaces.hash
            && self.features == spaces.features
            && self.actions == spaces.actions
        {
            return Ok(());
        }
        let mut parts = vec![format!(
            "the policy's schema hash is {:016x}, the domain's {}",
            self.hash,
            spaces.hash_hex()
        )];
        diff(&mut parts, "features", &self.features, &spaces.features);
        diff(&mut parts, "actions", &self.actions, &spaces.actions);
        Err(parts.join("; "))
    }

    fn tensors(&self) -> Vec<(String, &Linear)> {
        let mut out = Vec::new();
        let (a_hidden, a_out) = self.actor.layers.split_at(self.actor.layers.len() - 1);
        for (i, l) in a_hidden.iter().enumerate() {
            out.push((format!("mlp_extractor.policy_net.{}", 2 * i), l));
        }
        let (c_hidden, c_out) = self.critic.layers.split_at(self.critic.layers.len() - 1);
        for (i, l) in c_hidden.iter().enumerate() {
            out.push((format!("mlp_extractor.value_net.{}", 2 * i), l));
        }
        out.push(("action_net".into(), &a_out[0]));
        out.push(("value_net".into(), &c_out[0]));
        out
    }

    /// The metadata object of `NAME.json`.
    pub fn metadata(&self) -> Json {
        let sizes = |m: &Mlp| -> Vec<usize> {
            m.layers[..m.layers.len() - 1]
                .iter()
                .map(|l| l.n_out)
                .collect()
        };
        json!({
            "format": FORMAT,
            "version": FORMAT_VERSION,
            "algorithm": "MaskablePPO",
            "policy": "MlpPolicy",
            "obs_dim": self.obs_dim(),
            "n_actions": self.n_actions(),
            "net_arch": {"pi": sizes(&self.actor), "vf": sizes(&self.critic)},
            "activation": "tanh",
            "mask_fill": MASK_FILL as f64,
            "dtype": "float32",
            "schema_hash": format!("{:016x}", self.hash),
            "features": self.features,
            "actions": self.actions,
            "normalization": Json::Null,
            "training": self.training,
        })
    }

    /// Writes `base.safetensors` and `base.json`, each through a temporary file and a
    /// rename, so a reader never sees half a file.
    pub fn save(&self, base: &Path) -> Result<(), String> {
        let bytes: Vec<(String, Vec<u8>, Vec<usize>)> = self
            .tensors()
            .into_iter()
            .flat_map(|(name, l)| {
                [
                    (
                        format!("{name}.weight"),
                        le_bytes(&l.w),
                        vec![l.n_out, l.n_in],
                    ),
                    (format!("{name}.bias"), le_bytes(&l.b), vec![l.n_out]),
                ]
            })
            .collect();
        let views: Result<Vec<(String, TensorView)>, _> = bytes
            .iter()
            .map(|(n, b, s)| TensorView::new(Dtype::F32, s.clone(), b).map(|v| (n.clone(), v)))
            .collect();
        let views = views.map_err(|e| format!("cannot build the tensors: {e}"))?;
        let data = safetensors::serialize(views, None)
            .map_err(|e| format!("cannot serialise the tensors: {e}"))?;
        let meta = serde_json::to_string_pretty(&self.metadata()).unwrap_or_default() + "\n";
        if let Some(dir) = base.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir)
                    .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            }
        }
        write_atomic(&with_ext(base, "safetensors"), &data)?;
        write_atomic(&with_ext(base, "json"), meta.as_bytes())
    }

    /// Reads a policy saved by [`Policy::save`] (or exported from SB3 the same way). `path`
    /// may name either file or the common base.
    pub fn load(path: &Path) -> Result<Policy, String> {
        let base = base_of(path);
        let json_path = with_ext(&base, "json");
        let st_path = with_ext(&base, "safetensors");
        let text = std::fs::read_to_string(&json_path)
            .map_err(|e| format!("cannot read {}: {e}", json_path.display()))?;
        let meta: Json = serde_json::from_str(&text)
            .map_err(|e| format!("{} is not valid JSON: {e}", json_path.display()))?;
        let bytes = std::fs::read(&st_path)
            .map_err(|e| format!("cannot read {}: {e}", st_path.display()))?;
        Policy::from_parts(&meta, &bytes).map_err(|e| format!("{}: {e}", base.display()))
    }

    pub fn from_parts(meta: &Json, bytes: &[u8]) -> Result<Policy, String> {
        let format = meta["format"].as_str().unwrap_or("");
        if format != FORMAT {
            return Err(format!("format is {format:?}, expected {FORMAT:?}"));
        }
        let version = meta["version"].as_u64().unwrap_or(0);
        if version != FORMAT_VERSION {
            return Err(format!(
                "format version {version} (this clipsx reads version {FORMAT_VERSION})"
            ));
        }
        let activation = meta["activation"].as_str().unwrap_or("");
        if activation != "tanh" {
            return Err(format!(
                "activation {activation:?} (only tanh is supported)"
            ));
        }
        let names = |key: &str| -> Result<Vec<String>, String> {
            meta[key]
                .as_array()
                .ok_or(format!("metadata has no list {key:?}"))?
                .iter()
                .map(|v| {
                    v.as_str()
                        .map(String::from)
                        .ok_or(format!("{key}: not a string"))
                })
                .collect()
        };
        let features = names("features")?;
        let actions = names("actions")?;
        let obs_dim = meta["obs_dim"].as_u64().ok_or("metadata has no obs_dim")? as usize;
        let n_actions = meta["n_actions"]
            .as_u64()
            .ok_or("metadata has no n_actions")? as usize;
        if obs_dim != features.len() {
            return Err(format!(
                "obs_dim is {obs_dim} but {} feature names are listed",
                features.len()
            ));
        }
        if n_actions != actions.len() {
            return Err(format!(
                "n_actions is {n_actions} but {} action names are listed",
                actions.len()
            ));
        }
        let hash_text = meta["schema_hash"]
            .as_str()
            .ok_or("metadata has no schema_hash")?;
        let hash = u64::from_str_radix(hash_text, 16)
            .map_err(|_| format!("schema_hash {hash_text:?} is not 16 hex digits"))?;
        let computed = crate::spaces::schema_hash(&features, &actions);
        if computed != hash {
            return Err(format!(
                "schema_hash {hash_text} does not match its own feature and action names ({computed:016x})"
            ));
        }
        let arch = |key: &str| -> Result<Vec<usize>, String> {
            meta["net_arch"][key]
                .as_array()
                .ok_or(format!("metadata has no net_arch.{key}"))?
                .iter()
                .map(|v| {
                    v.as_u64()
                        .map(|x| x as usize)
                        .ok_or(format!("net_arch.{key}: not a size"))
                })
                .collect()
        };
        let (pi, vf) = (arch("pi")?, arch("vf")?);
        let st = SafeTensors::deserialize(bytes)
            .map_err(|e| format!("the safetensors file is corrupt: {e}"))?;
        let read = |name: &str, n_in: usize, n_out: usize| -> Result<Linear, String> {
            let w = tensor(&st, &format!("{name}.weight"), &[n_out, n_in])?;
            let b = tensor(&st, &format!("{name}.bias"), &[n_out])?;
            Ok(Linear { n_in, n_out, w, b })
        };
        let tower =
            |prefix: &str, sizes: &[usize], head: &str, out: usize| -> Result<Mlp, String> {
                let mut layers = Vec::new();
                let mut n_in = obs_dim;
                for (i, &h) in sizes.iter().enumerate() {
                    layers.push(read(&format!("{prefix}.{}", 2 * i), n_in, h)?);
                    n_in = h;
                }
                layers.push(read(head, n_in, out)?);
                Ok(Mlp { layers })
            };
        let actor = tower("mlp_extractor.policy_net", &pi, "action_net", n_actions)?;
        let critic = tower("mlp_extractor.value_net", &vf, "value_net", 1)?;
        Ok(Policy {
            actor,
            critic,
            features,
            actions,
            hash,
            training: meta["training"].clone(),
        })
    }
}

fn tensor(st: &SafeTensors, name: &str, shape: &[usize]) -> Result<Vec<f32>, String> {
    let t = st
        .tensor(name)
        .map_err(|_| format!("the safetensors file has no tensor {name}"))?;
    if t.dtype() != Dtype::F32 {
        return Err(format!("tensor {name} is {:?}, expected F32", t.dtype()));
    }
    if t.shape() != shape {
        return Err(format!(
            "tensor {name} has shape {:?}, the metadata says {:?}",
            t.shape(),
            shape
        ));
    }
    let v: Vec<f32> = t
        .data()
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(format!("tensor {name} holds a non-finite number at {i}"));
    }
    Ok(v)
}

fn diff(parts: &mut Vec<String>, what: &str, policy: &[String], domain: &[String]) {
    if policy == domain {
        return;
    }
    let only_policy: Vec<&String> = policy.iter().filter(|n| !domain.contains(n)).collect();
    let only_domain: Vec<&String> = domain.iter().filter(|n| !policy.contains(n)).collect();
    let show = |v: &[&String]| {
        let mut s: Vec<&str> = v.iter().take(5).map(|s| s.as_str()).collect();
        if v.len() > 5 {
            s.push("...");
        }
        s.join(" ")
    };
    let mut t = format!(
        "{what}: the policy has {}, the domain {}",
        policy.len(),
        domain.len()
    );
    if !only_policy.is_empty() {
        t += &format!("; only in the policy: {}", show(&only_policy));
    }
    if !only_domain.is_empty() {
        t += &format!("; only in the domain: {}", show(&only_domain));
    }
    if only_policy.is_empty() && only_domain.is_empty() {
        t += " (the same names in another order)";
    }
    parts.push(t);
}

fn le_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// `base` with extension `ext` added (`policies/bw` → `policies/bw.json`).
pub fn with_ext(base: &Path, ext: &str) -> PathBuf {
    let mut s = base.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// The base of a policy path: without `.json` or `.safetensors`.
pub fn base_of(path: &Path) -> PathBuf {
    match path.extension().and_then(|e| e.to_str()) {
        Some("json") | Some("safetensors") => path.with_extension(""),
        _ => path.to_path_buf(),
    }
}

/// Replaces `path` with `data` atomically (the runtime's temporary-file, sync and rename), so
/// a crash mid-write leaves the previous file.
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), String> {
    clipsx_runtime::atomic_write::write_atomically(path, data)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spaces() -> Spaces {
        Spaces::from_names(
            vec!["a()".into(), "b(X)".into(), "b(Y)".into()],
            vec!["G#p#X".into(), "G#p#Y".into()],
        )
    }

    #[test]
    fn save_load_round_trip() {
        let dir = std::env::temp_dir().join(format!("clipsx-rl-policy-{}", std::process::id()));
        let base = dir.join("p");
        let p = Policy::new(&spaces(), &[4, 4], &[3], 9);
        p.save(&base).unwrap();
        let q = Policy::load(&with_ext(&base, "json")).unwrap();
        assert_eq!(p.actor, q.actor);
        assert_eq!(p.critic, q.critic);
        assert_eq!(q.check(&spaces()), Ok(()));
        // Corrupt tensors are refused with a reason.
        std::fs::write(with_ext(&base, "safetensors"), b"garbage").unwrap();
        let e = Policy::load(&base).unwrap_err();
        assert!(e.contains("corrupt"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn mismatch_says_what_differs() {
        let p = Policy::new(&spaces(), &[4], &[4], 1);
        let other = Spaces::from_names(
            vec!["a()".into(), "b(X)".into(), "b(Z)".into()],
            vec!["G#p#X".into(), "G#p#Y".into()],
        );
        let e = p.check(&other).unwrap_err();
        assert!(e.contains("only in the policy: b(Y)"), "{e}");
        assert!(e.contains("only in the domain: b(Z)"), "{e}");
        assert!(!e.contains("actions:"), "{e}");
    }

    #[test]
    fn metadata_errors_are_specific() {
        let p = Policy::new(&spaces(), &[4], &[4], 1);
        let mut meta = p.metadata();
        meta["obs_dim"] = json!(7);
        let e = Policy::from_parts(&meta, b"").unwrap_err();
        assert!(e.contains("obs_dim is 7"), "{e}");
        let mut meta = p.metadata();
        meta["schema_hash"] = json!("0000000000000000");
        let e = Policy::from_parts(&meta, b"").unwrap_err();
        assert!(e.contains("does not match"), "{e}");
    }
}
