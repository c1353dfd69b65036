"""Moving policies between sb3-contrib's MaskablePPO and clipsx's policy files.

A clipsx policy is ``NAME.safetensors`` (the tensors of SB3's ``policy.state_dict()``:
``mlp_extractor.policy_net.{0,2,..}``, ``mlp_extractor.value_net.{0,2,..}``,
``action_net``, ``value_net``, float32) beside ``NAME.json`` (dimensions, net_arch, Tanh,
the domain's feature and action names and their schema hash), as ``rl/src/policy.rs`` reads
and writes them. So a model trained in Python runs in ``clipsx run --selector rl --policy
NAME``, and a policy from ``clipsx train`` loads into MaskablePPO.

    python -m clipsx.interop export model.zip policies/bw --domain domains/blocksworld.clp
    python -m clipsx.interop import policies/bw model.zip --domain domains/blocksworld.clp

The file format needs only numpy; :func:`export_sb3` and :func:`load_sb3` need torch and
sb3-contrib.
"""

import argparse
import json
import os
import struct
import sys

import numpy as np

from . import _native

FORMAT = "clipsx-policy"
FORMAT_VERSION = 1
MASK_FILL = -1e8
_HEADS = ("mlp_extractor.policy_net.", "mlp_extractor.value_net.", "action_net.", "value_net.")


def _base(path):
    path = os.fspath(path)
    for ext in (".json", ".safetensors"):
        if path.endswith(ext):
            return path[: -len(ext)]
    return path


# safetensors, in numpy: an 8-byte little-endian header length, a JSON header naming each
# tensor's dtype, shape and byte range, then the bytes.
def write_safetensors(path, tensors):
    header, blobs, offset = {}, [], 0
    for name in sorted(tensors):
        a = np.ascontiguousarray(tensors[name], dtype="<f4")
        header[name] = {"dtype": "F32", "shape": list(a.shape), "data_offsets": [offset, offset + a.nbytes]}
        blobs.append(a.tobytes())
        offset += a.nbytes
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for b in blobs:
            f.write(b)
    os.replace(tmp, path)


def read_safetensors(path):
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8 : 8 + n])
    body = data[8 + n :]
    out = {}
    for name, t in header.items():
        if name == "__metadata__":
            continue
        if t["dtype"] != "F32":
            raise ValueError(f"tensor {name} is {t['dtype']}, clipsx policies are F32")
        start, end = t["data_offsets"]
        out[name] = np.frombuffer(body[start:end], "<f4").reshape(t["shape"]).copy()
    return out


def _tower(tensors, prefix):
    sizes, i = [], 0
    while f"{prefix}.{2 * i}.weight" in tensors:
        sizes.append(int(tensors[f"{prefix}.{2 * i}.weight"].shape[0]))
        i += 1
    return sizes


def write_policy(base, tensors, features, actions, training=None):
    """Writes ``base.safetensors`` and ``base.json`` from SB3-named float32 tensors and the
    domain's names, then reads them back through clipsx's own loader (which checks every
    shape and the schema hash): what it refuses raises ValueError."""
    base = _base(base)
    features, actions = list(features), list(actions)
    tensors = {k: np.asarray(v, np.float32) for k, v in tensors.items()}
    unknown = [k for k in tensors if not k.startswith(_HEADS)]
    if unknown:
        raise ValueError(
            f"tensors clipsx's MlpPolicy does not have: {unknown[:5]} (a features extractor with "
            "parameters, or a shared network, cannot be exported)"
        )
    meta = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "algorithm": "MaskablePPO",
        "policy": "MlpPolicy",
        "obs_dim": len(features),
        "n_actions": len(actions),
        "net_arch": {"pi": _tower(tensors, "mlp_extractor.policy_net"), "vf": _tower(tensors, "mlp_extractor.value_net")},
        "activation": "tanh",
        "mask_fill": MASK_FILL,
        "dtype": "float32",
        "schema_hash": _native.schema_hash(features, actions),
        "features": features,
        "actions": actions,
        "normalization": None,
        "training": training,
    }
    directory = os.path.dirname(base)
    if directory:
        os.makedirs(directory, exist_ok=True)
    write_safetensors(base + ".safetensors", tensors)
    tmp = f"{base}.json.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    os.replace(tmp, base + ".json")
    _native.check_policy(base)
    return meta


def read_policy(base):
    """``(metadata, tensors)`` of a clipsx policy, after clipsx's own checks."""
    base = _base(base)
    meta = json.loads(_native.check_policy(base))
    return meta, read_safetensors(base + ".safetensors")


def predict(tensors, obs, mask):
    """The deterministic action of SB3-named tensors for one observation, in numpy (Tanh
    towers, masked argmax): a reference for the Rust and torch forward passes."""
    x = np.asarray(obs, np.float32)
    for i in range(len(_tower(tensors, "mlp_extractor.policy_net"))):
        p = f"mlp_extractor.policy_net.{2 * i}"
        x = np.tanh(tensors[p + ".weight"] @ x + tensors[p + ".bias"])
    logits = tensors["action_net.weight"] @ x + tensors["action_net.bias"]
    mask = np.asarray(mask, bool)
    if not mask.any():
        return None
    return int(np.argmax(np.where(mask, logits, MASK_FILL)))


def _spaces_of(env_or_domain):
    if isinstance(env_or_domain, (str, os.PathLike, list, tuple)):
        from .gym import GoalSelectionEnv

        env_or_domain = GoalSelectionEnv(env_or_domain)
    e = getattr(env_or_domain, "venv", env_or_domain)
    e = getattr(e, "unwrapped", e)
    return list(e.features), list(e.actions), e.schema_hash


def export_sb3(model, base, env_or_domain, training=None):
    """Exports a MaskablePPO model (or the path of its ``.zip``) as the clipsx policy
    ``base``; the domain's names come from a clipsx env or a domain path."""
    import torch

    if isinstance(model, (str, os.PathLike)):
        from sb3_contrib import MaskablePPO

        model = MaskablePPO.load(os.fspath(model), device="cpu")
    policy = model.policy
    activation = getattr(policy, "activation_fn", None)
    if activation is not torch.nn.Tanh:
        raise ValueError(f"clipsx policies use Tanh; this model uses {activation}")
    if getattr(policy, "share_features_extractor", True) is False and any(
        True for _ in policy.pi_features_extractor.parameters()
    ):
        raise ValueError("a features extractor with parameters cannot be exported")
    features, actions, _ = _spaces_of(env_or_domain)
    tensors = {
        k: v.detach().cpu().numpy().astype(np.float32)
        for k, v in policy.state_dict().items()
        if k.startswith(_HEADS)
    }
    record = {"produced_by": "sb3-contrib MaskablePPO via clipsx.interop",
              "steps": int(getattr(model, "num_timesteps", 0))}
    if training:
        record.update(training)
    return write_policy(base, tensors, features, actions, record)


def load_sb3(base, env, **kwargs):
    """A MaskablePPO model with the weights of the clipsx policy ``base``, for ``env`` (a
    clipsx gymnasium env or VecEnv of the same domain: the schema hashes must agree)."""
    import torch
    from sb3_contrib import MaskablePPO

    meta, tensors = read_policy(base)
    _, _, schema = _spaces_of(env)
    if schema != meta["schema_hash"]:
        raise ValueError(f"the policy's schema hash is {meta['schema_hash']}, the environment's {schema}")
    policy_kwargs = dict(net_arch=dict(pi=meta["net_arch"]["pi"], vf=meta["net_arch"]["vf"]), activation_fn=torch.nn.Tanh)
    model = MaskablePPO("MlpPolicy", env, policy_kwargs=policy_kwargs, device="cpu", **kwargs)
    state = model.policy.state_dict()
    for k, v in tensors.items():
        if k not in state or tuple(state[k].shape) != v.shape:
            raise ValueError(f"tensor {k} {v.shape} does not fit the model")
        state[k] = torch.from_numpy(v)
    model.policy.load_state_dict(state)
    return model


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m clipsx.interop", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    ex = sub.add_parser("export", help="MaskablePPO .zip -> clipsx policy")
    ex.add_argument("model")
    ex.add_argument("out", help="the policy's base path, e.g. policies/NAME")
    ex.add_argument("--domain", required=True, nargs="+")
    im = sub.add_parser("import", help="clipsx policy -> MaskablePPO .zip")
    im.add_argument("policy")
    im.add_argument("out")
    im.add_argument("--domain", required=True, nargs="+")
    args = ap.parse_args(argv)
    try:
        if args.command == "export":
            meta = export_sb3(args.model, args.out, args.domain)
            print(f"wrote {_base(args.out)}.safetensors and .json (schema {meta['schema_hash']})")
        else:
            from .gym import GoalSelectionEnv

            load_sb3(args.policy, GoalSelectionEnv(args.domain)).save(args.out)
            print(f"wrote {args.out}")
    except (ValueError, OSError, RuntimeError) as e:
        print(f"clipsx.interop: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
