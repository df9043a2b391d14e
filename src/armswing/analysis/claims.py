"""What differs between the arm modes: the tests of every metric (``tests.csv``), the paper's directional
claims with their verdicts (``claims.csv``) and the comparison with Collins et al. 2009 (``collins.csv``).

Tests between modes use one value per policy seed (:func:`seed_values`; on rough: the seed's median over
terrains): Kruskal–Wallis with η²_H across the modes, then pairwise two-sided Mann–Whitney U with the
configured correction; on training (Table 6) normal vs anti-normal only, as in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from armswing.analysis.inference import StatsOptions, adjust_pvalues, kruskal_eta, mann_whitney, modes_present
from armswing.analysis.schema import ARM_MODES

#: the eight columns of Tables 7 and 8, in the paper's order
TABLE_METRICS: tuple[str, ...] = (
    "V_y", "abs_V_x", "dz", "abs_X", "abs_P", "abs_P_per_V_y", "abs_tau", "abs_tau_per_V_y",
)
#: further per-rollout metrics reported beside them (Figure 3 (j)–(l) and beyond the paper)
EXTRA_METRICS: tuple[str, ...] = (
    "W_step", "W_dist", "CoT", "step_count", "cadence", "stride_length",
    "free_moment_peak", "free_moment_rms", "angmom_z_range",
)
ALL_METRICS = TABLE_METRICS + EXTRA_METRICS


def seed_values(gm: pd.DataFrame, scope: str, metric: str) -> dict[str, np.ndarray]:
    """One value per policy seed per mode: flat → the flat rollout; rough → median over terrains."""
    part = gm[gm["terrain"] == "flat"] if scope == "flat" else gm[gm["terrain"] != "flat"]
    per_seed = part.groupby(["mode", "seed"])[metric].median().reset_index()
    return {m: per_seed.loc[per_seed["mode"] == m, metric].to_numpy() for m in modes_present(part)}


def between_mode_tests(gm: pd.DataFrame, runs: pd.DataFrame, opt: StatsOptions) -> pd.DataFrame:
    """KW + η²_H across modes for every metric and scope, then pairwise two-sided MWU with correction."""
    rows = []
    scopes = [s for s in ("flat", "rough") if ((gm["terrain"] == "flat") == (s == "flat")).any()]
    for scope in scopes:
        for metric in ALL_METRICS:
            groups = seed_values(gm, scope, metric)
            rows.append({"scope": scope, "metric": metric, **kruskal_eta(groups)})
            pair_rows = []
            names = list(groups)
            for i in range(len(names)):
                for j in range(i + 1, len(names)):
                    r = mann_whitney(groups[names[i]], groups[names[j]])
                    pair_rows.append({"scope": scope, "metric": metric, "groups": f"{names[i]}|{names[j]}", **r})
            adj = adjust_pvalues([r["p"] for r in pair_rows], opt.correction)
            for r, pa in zip(pair_rows, adj, strict=True):
                r["p_adjusted"], r["correction"] = pa, opt.correction
            rows += pair_rows
    for metric in ("average_reward", "q0", "plateau_generation"):
        groups = {m: runs.loc[runs["mode"] == m, metric].to_numpy() for m in ("normal", "anti_normal")
                  if m in set(runs["mode"])}
        rows.append({"scope": "training", "metric": metric, **kruskal_eta(groups),
                     "correction": "none (normal vs anti-normal only; fixed excluded as in the paper)"})
    cols = ["scope", "metric", "test", "groups", "n", "k", "statistic", "p", "p_adjusted", "correction",
            "eta2_H", "note"]
    return pd.DataFrame(rows).reindex(columns=cols)


# --------------------------------------------------------------------------------- claims
@dataclass(frozen=True)
class Claim:
    """A directional claim: every (greater, metric, smaller) comparison must hold in ``scope``."""

    claim_id: str
    text: str
    source: str
    scope: str                     # flat | rough | training
    comparisons: tuple[tuple[str, str, str], ...]   # (mode_a, ">"|"<", mode_b)
    metric: str
    test: str = "mannwhitney"      # mannwhitney (one-sided per comparison) | kruskal (2-group KW + direction)


CLAIMS: tuple[Claim, ...] = (
    Claim("C1", "anti-normal walks faster than normal (flat)", "§4 Table 7, §5", "flat",
          (("anti_normal", ">", "normal"),), "V_y"),
    Claim("C2", "anti-normal walks faster than normal (rough)", "§4 Table 8, §5", "rough",
          (("anti_normal", ">", "normal"),), "V_y"),
    Claim("C3", "normal has lower |P|/V_y than anti-normal (flat)", "§4 Table 7", "flat",
          (("normal", "<", "anti_normal"),), "abs_P_per_V_y"),
    Claim("C4", "normal has lower |P|/V_y than anti-normal (rough)", "§4 Table 8, §5", "rough",
          (("normal", "<", "anti_normal"),), "abs_P_per_V_y"),
    Claim("C5", "anti-normal has lower |τ|/V_y than normal (flat)", "§4 Table 7, §5", "flat",
          (("anti_normal", "<", "normal"),), "abs_tau_per_V_y"),
    Claim("C6", "anti-normal has lower |τ|/V_y than normal (rough)", "§4 Table 8", "rough",
          (("anti_normal", "<", "normal"),), "abs_tau_per_V_y"),
    Claim("C7", "fixed arms walk markedly slower than both swinging modes (flat)", "§4 Table 7", "flat",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "V_y"),
    Claim("C8", "fixed arms walk markedly slower than both swinging modes (rough)", "§4 Table 8", "rough",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "V_y"),
    Claim("C9", "normal reaches a higher average reward than anti-normal (significant KW)", "§4 Table 6, Fig 3(b)",
          "training", (("normal", ">", "anti_normal"),), "average_reward", "kruskal"),
    Claim("C10", "normal reaches a higher Q0 than anti-normal (significant KW)", "§4 Table 6, Fig 3(c)",
          "training", (("normal", ">", "anti_normal"),), "q0", "kruskal"),
    Claim("C11", "anti-normal keeps a lower |X| than normal on rough terrain", "§4 Table 8, §5", "rough",
          (("anti_normal", "<", "normal"),), "abs_X"),
    Claim("C12", "normal keeps a slightly lower |X| than anti-normal on flat ground", "§4 Table 7", "flat",
          (("normal", "<", "anti_normal"),), "abs_X"),
    Claim("C13", "anti-normal has higher |V_x| than normal (flat)", "§4 Table 7", "flat",
          (("anti_normal", ">", "normal"),), "abs_V_x"),
    Claim("C14", "anti-normal has lower |V_x| than normal (rough)", "§4 Table 8", "rough",
          (("anti_normal", "<", "normal"),), "abs_V_x"),
    Claim("C15", "anti-normal needs more total joint power |P| than normal (flat)", "§4 Fig 3(h)", "flat",
          (("anti_normal", ">", "normal"),), "abs_P"),
    Claim("C16", "anti-normal needs less total joint torque |τ| than normal (flat)", "§4 Fig 3(i)", "flat",
          (("anti_normal", "<", "normal"),), "abs_tau"),
    Claim("C17", "fixed arms use less total power |P| than both swinging modes (flat)", "§4 Table 7", "flat",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "abs_P"),
    Claim("C18", "fixed arms use less total torque |τ| than both swinging modes (flat)", "§4 Table 7", "flat",
          (("fixed", "<", "normal"), ("fixed", "<", "anti_normal")), "abs_tau"),
    Claim("C19", "anti-normal has higher work per distance W_dist than normal (flat)", "§4 Fig 3(k)", "flat",
          (("anti_normal", ">", "normal"),), "W_dist"),
    Claim("C20", "anti-normal has a higher mechanical CoT than normal (flat)", "§4 Fig 3(l)", "flat",
          (("anti_normal", ">", "normal"),), "CoT"),
    Claim("C21", "anti-normal has higher work per step W_step than normal (flat)", "§4 Fig 3(j)", "flat",
          (("anti_normal", ">", "normal"),), "W_step"),
    Claim("C22", "anti-normal's dz is more negative than normal's (flat)", "§4 Table 7", "flat",
          (("anti_normal", "<", "normal"),), "dz"),
    Claim("C23", "normal reaches the reward plateau at an earlier generation than anti-normal",
          "§4 Fig 3(a), end of §4", "training", (("normal", "<", "anti_normal"),), "plateau_generation"),
)


def _groups_for(claim: Claim, gm: pd.DataFrame, runs: pd.DataFrame) -> dict[str, np.ndarray]:
    if claim.scope == "training":
        return {m: runs.loc[runs["mode"] == m, claim.metric].to_numpy() for m in ARM_MODES
                if m in set(runs["mode"])}
    return seed_values(gm, claim.scope, claim.metric)


def evaluate_claim(claim: Claim, groups: dict[str, np.ndarray], alpha: float) -> dict[str, Any]:
    """Verdict from the data: reproduced (every comparison significant in the claimed direction),
    not reproduced (any comparison significant in the opposite direction), else inconclusive."""
    details, verdicts = [], []
    ps = []
    for a, op, b in claim.comparisons:
        xa, xb = groups.get(a, np.array([])), groups.get(b, np.array([]))
        med_a = float(np.nanmedian(xa)) if np.isfinite(xa).any() else float("nan")
        med_b = float(np.nanmedian(xb)) if np.isfinite(xb).any() else float("nan")
        if claim.test == "kruskal":
            r = kruskal_eta({a: xa, b: xb})
            p_claim = r["p"] if ((med_a > med_b) if op == ">" else (med_a < med_b)) else 1.0
            p_opp = r["p"] if ((med_a < med_b) if op == ">" else (med_a > med_b)) else 1.0
            if not np.isfinite(r["p"]):
                p_claim = p_opp = float("nan")
            test = f"Kruskal–Wallis (η²_H = {r['eta2_H']:.3f})" if np.isfinite(r["eta2_H"]) else "Kruskal–Wallis"
            p_report = r["p"]
        else:
            alt = "greater" if op == ">" else "less"
            p_claim = mann_whitney(xa, xb, alt)["p"]
            p_opp = mann_whitney(xa, xb, "less" if alt == "greater" else "greater")["p"]
            test, p_report = "one-sided Mann–Whitney U", p_claim
        ps.append(p_report)
        if np.isfinite(p_claim) and p_claim < alpha:
            verdicts.append("reproduced")
        elif np.isfinite(p_opp) and p_opp < alpha:
            verdicts.append("not reproduced")
        else:
            verdicts.append("inconclusive")
        details.append(f"median {a} {med_a:.4g} vs {b} {med_b:.4g} (claimed {op})")
    if "not reproduced" in verdicts:
        verdict = "not reproduced"
    elif all(v == "reproduced" for v in verdicts):
        verdict = "reproduced"
    else:
        verdict = "inconclusive"
    finite = [p for p in ps if np.isfinite(p)]
    return {"claim_id": claim.claim_id, "claim": claim.text, "source": claim.source, "scope": claim.scope,
            "metric": claim.metric, "test": test, "p": max(finite) if finite else float("nan"),
            "medians": "; ".join(details), "verdict": verdict,
            "n_per_mode": "/".join(f"{m}={int(np.isfinite(groups.get(m, np.array([]))).sum())}"
                                   for m in dict.fromkeys(x for c in claim.comparisons for x in (c[0], c[2])))}


#: claims a shared-legs set cannot test (``train.init: shared_legs``, D-walk-33), with the reason the table gives
SHARED_LEGS_UNTESTABLE = {
    "C23": "not testable under shared legs: the reward plateau falls inside the fixed parent every mode shares; "
           "judge it on from-scratch curves (train.init scratch)",
}


def evaluate_claims(gm: pd.DataFrame, runs: pd.DataFrame, alpha: float, init: str = "scratch") -> pd.DataFrame:
    """Every claim's verdict; under ``init`` shared_legs the :data:`SHARED_LEGS_UNTESTABLE` claims are
    "inconclusive" with their reason (C9 and C10 read the continuations' Table 3 curves as they are)."""
    rows = []
    for c in CLAIMS:
        row = evaluate_claim(c, _groups_for(c, gm, runs), alpha)
        if init == "shared_legs" and c.claim_id in SHARED_LEGS_UNTESTABLE:
            row.update(verdict="inconclusive", p=float("nan"), medians=SHARED_LEGS_UNTESTABLE[c.claim_id])
        rows.append(row)
    return pd.DataFrame(rows)


# ------------------------------------------------------------------ Collins 2009 comparison
def collins_comparison(gm: pd.DataFrame) -> pd.DataFrame:
    """Our flat-ground relative differences (median over seeds) beside Collins et al. 2009."""
    flat = gm[gm["terrain"] == "flat"]
    med = flat.groupby("mode")[list(ALL_METRICS)].median()
    specs = [
        ("held arms vs normal: metabolic cost +12 %", "fixed", "normal", ("CoT", "W_dist", "abs_P_per_V_y"), 12.0),
        ("anti-normal vs normal: metabolic cost +26 %", "anti_normal", "normal",
         ("CoT", "W_dist", "abs_P_per_V_y"), 26.0),
        ("no arm swing vs normal: vertical free moment +63 %", "fixed", "normal",
         ("free_moment_peak", "free_moment_rms", "angmom_z_range"), 63.0),
    ]
    rows = []
    for label, a, b, metrics, human in specs:
        for metric in metrics:
            ours = float("nan")
            if a in med.index and b in med.index and med.loc[b, metric]:
                ours = float(100.0 * (med.loc[a, metric] / med.loc[b, metric] - 1.0))
            test = mann_whitney(flat.loc[flat["mode"] == a, metric], flat.loc[flat["mode"] == b, metric])
            rows.append({"comparison": label, "mode": a, "reference_mode": b, "metric": metric,
                         "collins_2009_pct": human, "ours_pct": ours, "p_two_sided": test["p"],
                         "same_direction": bool(np.isfinite(ours) and ours > 0)})
    return pd.DataFrame(rows)
