#!/bin/bash
# bin/analyze-contacts on a settled frictional packing: the network file holds exactly the
# touching pairs of the checkpoint's contact history, its forces follow from the file by the
# linear law with damping (recomputed here with numpy), segments take the short way across the
# periodic boundary, every key is documented, and provenance names the input.
set -euo pipefail
doc="$EXAMPLES/../docs/checkpoint-format.md"

"$PYTHON" "$EXAMPLES/bonded_pack_scene.py" --out scene.h5 >/dev/null
"$BIN/shear" -q --in scene.h5 --out state.h5 --steps 3000
"$BIN/analyze-contacts" --in state.h5 --network net.h5 --groups grains >stdout.txt
cat stdout.txt
[ -s net.xdmf ] || { echo "no sidecar net.xdmf"; exit 1; }
ls | grep -q 'part-' && { echo "a temporary file was left behind"; exit 1; }

# Without --network nothing is written; --network naming the input is a usage error.
before=$(ls | sort)
"$BIN/analyze-contacts" -q --in state.h5 --groups grains >/dev/null
status=0
"$BIN/analyze-contacts" --in state.h5 --network state.h5 2>/dev/null || status=$?
[ "$status" = 2 ] || { echo "--network = --in: exit status $status, expected 2"; exit 1; }
[ "$(ls | sort)" = "$before" ] || { echo "files changed: $(ls)"; exit 1; }
# Captured first: grep -q in a pipe may exit at the first match and kill the writer (pipefail).
help=$("$BIN/analyze-contacts" --help)
grep -q -- '--network' <<<"$help" || { echo "--help does not list --network"; exit 1; }

DOC="$doc" "$PYTHON" - <<'EOF'
import hashlib
import os
import re
import sys

import h5py
import numpy as np

failures = []
def check(ok, what):
    if not ok:
        failures.append(what)

def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)

with h5py.File("state.h5", "r") as f:
    p = f["particles/all"]
    x, v, w = p["position/value"][-1], p["velocity/value"][-1], p["angular_velocity/value"][-1]
    r, m, ids, group = p["radius"][()], p["mass"][()], p["id"][()], p["group"][()]
    kinematic = p["kinematic"][()].astype(bool)
    grains = [text(n) for n in p["group"].attrs["names"]].index("grains")
    edges = np.diag(p["box/edges/value"][-1])
    periodic = np.array([text(b) == "periodic" for b in p["box"].attrs["boundary"]])
    par = {k: text(val) for k, val in f["parameters"].attrs.items()}
    history = {(int(a), int(b)): (s, int(sl)) for (a, b), s, sl in
               zip(f["gouge/contacts/ids"][()], f["gouge/contacts/spring"][()], f["gouge/contacts/sliding"][()])}
row = {int(i): k for k, i in enumerate(ids)}

with h5py.File("net.h5", "r") as f:
    g = f["contact_network"]
    c = g["fn"].shape[0]
    shapes = {"points": ((2 * c, 3), "f8"), "segments": ((c, 2), "i8"), "particle_index": ((c, 2), "i8"),
              "ids": ((c, 2), "i8"), "fn": ((c,), "f8"), "ft": ((c,), "f8"), "strong": ((c,), "i1"),
              "branch": ((c, 3), "f8"), "contact_point": ((c, 3), "f8")}
    for name, (shape, dtype) in shapes.items():
        check(g[name].shape == shape and g[name].dtype == np.dtype(dtype), f"{name}: {g[name].shape} {g[name].dtype}")
    net = {name: g[name][()] for name in shapes}
    attrs = dict(g.attrs)
    prov = f["gouge/provenance"]
    check(text(prov.attrs["tool"]) == "analyze-contacts", "provenance should name the tool")
    check(text(prov["parents/0"].attrs["path"]) == "state.h5", "provenance should name the input")
    check(text(prov["parents/0"].attrs["sha256"]) == hashlib.sha256(open("state.h5", "rb").read()).hexdigest(),
          "provenance should carry the input's SHA-256")
    check(text(f["h5md/modules/gouge"].attrs["version"]) == "1", "module version")
    names = []
    f.visititems(lambda name, obj: names.append((name, list(obj.attrs))))

# The same pairs as the checkpoint's contact history (those involving a grain).
i, j = net["particle_index"][:, 0], net["particle_index"][:, 1]
check(np.array_equal(net["ids"], np.stack([ids[i], ids[j]], axis=1)), "ids should be those of the rows")
listed = {tuple(sorted(map(int, pair))) for pair in net["ids"]}
expected = {tuple(sorted(pair)) for pair in history
            if group[row[pair[0]]] == grains or group[row[pair[1]]] == grains}
check(len(listed) == c, "a pair is listed twice")
check(listed == expected, f"network pairs differ from the contact history: {len(listed)} vs {len(expected)}")
check(c > 100, f"the settled packing should have over 100 grain contacts, has {c}")

# Geometry: branch = minimum image x_j - x_i, segments x_i -> x_i + branch, contact point mid-overlap.
d = x[j] - x[i]
d[:, periodic] -= edges[periodic] * np.round(d[:, periodic] / edges[periodic])
dist = np.linalg.norm(d, axis=1)
n = d / dist[:, None]
overlap = r[i] + r[j] - dist
check(np.allclose(net["branch"], d, rtol=0, atol=1e-12), "branch should be the minimum image of x_j - x_i")
check(np.all(overlap > 0), "every listed pair should touch")
check(np.array_equal(net["segments"], np.arange(2 * c).reshape(c, 2)), "segments should be (2k, 2k+1)")
check(np.array_equal(net["points"][0::2], x[i]), "first segment points should be the centres x_i")
check(np.allclose(net["points"][1::2], x[i] + d, rtol=0, atol=1e-12), "second points should be x_i + branch")
across = np.sum(np.any(np.abs(x[j] - x[i]) > edges / 2, axis=1))
check(across > 0, "some contacts should cross the periodic boundary (the case this guards)")
check(np.max(np.linalg.norm(net["points"][1::2] - net["points"][0::2], axis=1)) < 2 * r.max(),
      "no segment may span the box")
check(np.allclose(net["contact_point"], x[i] + (r[i] - overlap / 2)[:, None] * n, rtol=0, atol=1e-12),
      "contact points should sit in the middle of the overlap")

# Normal force by the linear law with restitution damping, from the file alone.
check(par["contact.model"] == "linear" and par["contact.scale_by_radius"] == "false", "scene law changed")
kn, e = float(par["contact.kn"]), float(par["contact.restitution"])
beta = -np.log(e) / np.sqrt(np.pi**2 + np.log(e) ** 2)
inv = np.where(kinematic, 0.0, 1.0 / m)
damping = 2 * beta * np.sqrt(kn / (inv[i] + inv[j]))
ai, aj = r[i] - overlap / 2, r[j] - overlap / 2
vrel = (v[j] - aj[:, None] * np.cross(w[j], n)) - (v[i] + ai[:, None] * np.cross(w[i], n))
fn = kn * overlap - damping * np.sum(vrel * n, axis=1)
check(np.allclose(net["fn"], fn, rtol=1e-9, atol=1e-9 * kn * overlap.max()),
      f"fn differs from k delta - c v_n: max |diff| {np.abs(net['fn'] - fn).max():.3g}")

# Friction: the stored spring's force kt |s|, capped at mu fn.
kt, mu_s, mu_d = float(par["contact.kt"]), float(par["contact.mu_static"]), float(par["contact.mu_dynamic"])
spring = np.array([history.get((int(a), int(b)), history.get((int(b), int(a)), (np.zeros(3), 0)))[0]
                   for a, b in net["ids"]])
elastic = kt * np.linalg.norm(spring, axis=1)
capped = np.minimum(elastic, mu_s * np.maximum(net["fn"], 0))
check(np.all(net["ft"] <= elastic * (1 + 1e-9) + 1e-12), "ft should not exceed kt |s|")
check(np.all(net["ft"] <= mu_s * np.maximum(net["fn"], 0) * (1 + 1e-9) + 1e-12), "ft should not exceed mu_static fn")
free = elastic < 0.99 * mu_d * np.maximum(net["fn"], 0)
check(np.allclose(net["ft"][free], elastic[free], rtol=1e-9, atol=1e-12), "below the cap ft should be kt |s|")
check(net["ft"].max() > 0, "a sheared, frictional packing should carry friction")

# Strong contacts and the summary.
mean = net["fn"].mean()
check(np.isclose(attrs["mean_fn"], mean, rtol=1e-12), "mean_fn attribute")
check(np.array_equal(net["strong"], (net["fn"] >= mean).astype(np.int8)), "strong should be fn >= mean fn")
check(np.isclose(attrs["strong_fraction"], net["strong"].mean(), rtol=1e-12), "strong_fraction attribute")
check(text(attrs["groups"]) == "grains", "groups attribute")
out = open("stdout.txt").read()
check(f"contacts {c}," in out, "stdout should give the number of contacts")
check(re.search(r"mean fn ([0-9.e+-]+)", out) and
      np.isclose(float(re.search(r"mean fn ([0-9.e+-]+)", out).group(1)), mean, rtol=1e-5),
      "stdout should give the mean normal force")

# Everything in the file is documented.
doc = open(os.environ["DOC"]).read()
prose = re.sub(r"^```.*?^```$", "", doc, flags=re.S | re.M)
words = set()
for item in re.findall(r"`([^`]+)`", prose):
    words.update(re.split(r"[/@{},\s]+", item))
for name, attr_names in names:
    parts = [q for q in name.split("/") if not q.isdigit()]
    check(parts[-1] in words, f"/{name} is not documented")
    for a in attr_names:
        check(a in words, f"/{name}@{a} is not documented")

print(f"network: {c} contacts ({across} across the periodic boundary), mean fn {mean:.4g}, "
      f"strong {net['strong'].mean():.3f}, max |fn - numpy| {np.abs(net['fn'] - fn).max():.2g}")
if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
EOF
