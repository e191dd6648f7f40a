#!/usr/bin/env python3
"""picks.py TEXBENCH RESULTS.json [BUDGET_MS...] - every pick of `texbench
recommend` recomputed from the results by the rule it states (TB_PICK_RULE,
docs/choosing.md), independently of its code: the scenes from `texbench
list`'s families and option roles, the candidates from the cases' statuses,
the pick and runner-up from their costs, FLIPs and memory. For each device,
family scene and budget (default: three per scene, from its own costs:
under the cheapest, the median, above the dearest), without a memory
budget and with one under the scene's median memory, recommend --json
must name the same pick and runner-up, and the same candidates. Exit 1 on any
disagreement, 0 with the count of picks checked.

Used by tests/recommend.sh (make test) on a small real run, and by make
conformance on the whole decision suite.
"""
import json
import re
import subprocess
import sys

SAME_FLIP = 0.01  # recommend's default margin (reports/pick.h TB_SAME_FLIP)


def roles(tb):
    """{technique: (family, [scene option names in order])} from `texbench list --all`."""
    out = subprocess.run([tb, "list", "--all"], capture_output=True, text=True, check=True).stdout
    techs, cur, fam, last = {}, None, None, None
    for line in out.splitlines():
        m = re.match(r"^([a-z_0-9]+)( \(hidden.*\))? - ", line)
        if m:
            cur, fam = m.group(1), None
            techs[cur] = (None, [])
            continue
        m = re.match(r"^  family: (.+?) \(", line)
        if m and cur:
            fam = m.group(1)
            techs[cur] = (fam, [])
            continue
        m = re.match(r"^    ([a-z_0-9]+) +default ", line)
        if m:
            last = m.group(1)
            continue
        m = re.match(r"^ +values  .*\[(scene|variant|control)\]$", line)
        if m and cur and fam and last and m.group(1) == "scene":
            techs[cur][1].append(last)
    return techs


def scene_of(c, techs):
    fam, opts = techs.get(c["technique"], (None, []))
    if not fam or (c["technique"] == "filters" and c["params"].get("levels") == "marked"):
        return None
    return fam, " ".join("%s=%s" % (o, c["params"][o]) for o in opts if o in c["params"])


def rule(cands, budget_ms, budget_bytes, same, skip=None):
    """the pick by TB_PICK_RULE: of those that fit, the cheapest within `same` of the best FLIP; a cost tie
    (95% intervals overlap) goes to less memory, then to less load time, then to the lower FLIP"""
    fit = lambda c: c["cost"] <= budget_ms and not (budget_bytes and c["mem"] > budget_bytes)
    tie = lambda a, b: a["lo"] <= b["hi"] and b["lo"] <= a["hi"]

    def cheaper(a, b):
        if not tie(a, b):
            return a["cost"] < b["cost"]
        if a["mem"] != b["mem"]:
            return a["mem"] < b["mem"]
        if a["load"] != b["load"]:
            return a["load"] < b["load"]
        return a["flip"] < b["flip"] or (a["flip"] == b["flip"] and a["cost"] < b["cost"])
    ok = [c for c in sorted(cands, key=lambda c: (c["flip"], c["cost"])) if c is not skip and fit(c)]
    if not ok:
        return None
    best = min(c["flip"] for c in ok)
    pick = None
    for c in ok:
        if c["flip"] <= best + same and (pick is None or cheaper(c, pick)):
            pick = c
    return pick


def candidates(res, techs):
    """{(backend, family, scene): [candidate]} of the conformant cases with a cost and a FLIP"""
    groups = {}
    for c in res["cases"]:
        s = scene_of(c, techs)
        q = c.get("quality") or {}
        fm = c.get("frame_ms") or {}
        if not s or c["status"] not in ("PASS", "QUALITY_WARNING") or q.get("flip_mean") is None \
                or fm.get("median") is None:
            continue
        ci = fm.get("ci95") or [fm["median"], fm["median"]]
        mem = c.get("memory_bytes")
        m = c.get("metrics") or {}
        load = sum(v for k, v in m.items() if k.startswith("load_") and k.endswith("_ms") and isinstance(v, (int, float)))
        if isinstance(m.get("load_op"), str):
            load += ((c.get("ops") or {}).get(m["load_op"]) or {}).get("ms", {}).get("median") or 0
        groups.setdefault((c["backend"],) + s, []).append(
            {"case": c["case"], "cost": fm["median"], "lo": ci[0], "hi": ci[1], "flip": q["flip_mean"],
             "mem": mem if mem is not None else float("inf"), "load": load})
    return groups


def main(argv):
    tb, path = argv[1], argv[2]
    res = json.load(open(path))
    techs = roles(tb)
    groups = candidates(res, techs)
    checked = failed = 0
    asked = [float(b) for b in argv[3:]]
    for (be, fam, scene), cands in sorted(groups.items()):
        costs = sorted(c["cost"] for c in cands)
        budgets = asked or [costs[0] * 0.5, costs[len(costs) // 2], costs[-1] * 2]
        mems = sorted(c["mem"] for c in cands if c["mem"] != float("inf"))
        mbs = [0] + (["%.6f" % (mems[len(mems) // 2] / 1048576.0 * 0.999)] if mems else [])
        for budget, mb in [(b, m) for b in budgets for m in mbs]:
            b = float("%.9f" % budget)  # recommend gets the budgets as printed
            args = ["--budget-ms", "%.9f" % budget] + (["--budget-mb", mb] if mb else [])
            p = subprocess.run([tb, "recommend", path, "--json", "--backend", be] + args, capture_output=True,
                               text=True)
            fams = json.loads(p.stdout)["devices"][0]["families"] if p.returncode == 0 else []
            f = [x for x in fams if x["family"] == fam and x["scene"] == scene]
            mbytes = float(mb) * 1048576.0 if mb else 0
            want = rule(cands, b, mbytes, SAME_FLIP)
            want_r = rule(cands, b, mbytes, SAME_FLIP, want) if want else None
            got = f[0]["pick"]["case"] if f and f[0].get("pick") else None
            got_r = f[0]["runner_up"]["case"] if f and f[0].get("runner_up") else None
            same_set = f and sorted(f[0].get("costs", {})) == sorted(c["case"] for c in cands)
            ok = f and same_set and got == (want and want["case"]) and got_r == (want_r and want_r["case"])
            checked += 1
            if not ok:
                failed += 1
                print("FAIL %s, %s: %s at %.3f ms%s: recommend picks %s (runner-up %s), the rule %s (%s)%s"
                      % (be, fam, scene, budget, " and %s MiB" % mb if mb else "", got, got_r,
                         want and want["case"], want_r and want_r["case"],
                         "" if same_set else "; the candidates differ"))
    print("%d picks recomputed over %d family scenes, %d disagree" % (checked, len(groups), failed))
    return 1 if failed or not checked else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
