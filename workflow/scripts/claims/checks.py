"""The pieces of every claim: a check (pass, fail or not evaluable), the verdict over its checks,
the claim entry, and the statistics the checks use (the paper's words as numbers: docs/model.md §17.29).

A check whose decisive number cannot be computed (a Spearman rho over fewer than three Shields numbers,
a spread of NaN means) is "not evaluable", with the reason, never a FAIL; a claim's verdict counts it
as such: "reproduced" only when every check was evaluated and passed.
"""

import numpy as np
from scipy.stats import spearmanr

NOT_EVALUABLE = "not evaluable"
MIN_TREND_POINTS = 3  # a rank correlation over fewer Shields numbers says nothing about a trend


def check(text, passed, reason=None, **numbers):
    """One check: ``passed`` True or False, or not evaluable when ``reason`` says why."""
    entry = {"check": text, "numbers": {k: _num(v) for k, v in numbers.items()}}
    if reason is not None:
        entry.update(passed=None, status=NOT_EVALUABLE, reason=reason)
    else:
        entry.update(passed=bool(passed), status="pass" if passed else "fail")
    return entry


def _num(v):
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_num(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return None if not np.isfinite(v) else round(float(v), 6)
    if isinstance(v, (np.integer, int)):
        return int(v)
    return v


def counts(checks):
    """(passed, evaluated, not evaluable) over ``checks``."""
    evaluated = [c for c in checks if c["passed"] is not None]
    return sum(c["passed"] for c in evaluated), len(evaluated), len(checks) - len(evaluated)


def verdict(checks):
    passed, evaluated, missing = counts(checks)
    if evaluated == 0:
        return NOT_EVALUABLE
    if passed == evaluated and missing == 0:
        return "reproduced"
    return "not reproduced" if passed == 0 else "partly reproduced"


def claim(id, figures, statement, checks, note=None):
    """One entry of the report's "claims", its verdict last."""
    entry = dict(id=id, figures=figures, statement=statement, checks=checks)
    if note is not None:
        entry["note"] = note
    entry["verdict"] = verdict(checks)
    return entry


# --- statistics the checks use ----------------------------------------------------------------------
def rho(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < MIN_TREND_POINTS or np.ptp(y[ok]) == 0:
        return float("nan")
    return float(spearmanr(x[ok], y[ok]).statistic)


def trend_reason(x, *ys):
    """Why a trend over ``x`` cannot be judged from ``ys`` (None when it can). A value that does not
    change over tau* can be judged: it has no trend."""
    for y in ys:
        x_, y_ = np.asarray(x, float), np.asarray(y, float)
        ok = np.isfinite(x_) & np.isfinite(y_)
        if ok.sum() < MIN_TREND_POINTS:
            return (
                f"a trend over tau* needs at least {MIN_TREND_POINTS} Shields numbers with finite values; "
                f"this study has {int(ok.sum())}"
            )
    return None


def finite_reason(**values):
    """Why a check cannot be judged: the names of its decisive numbers that are NaN (None when all are finite)."""
    bad = [k for k, v in values.items() if not np.all(np.isfinite(np.asarray(v, float)))]
    return ("not finite: " + ", ".join(bad)) if bad else None


def significant(diff, se_a, se_b, k=2.0):
    """diff exceeds k combined standard errors (NaN SE, e.g. one seed, counts as not significant)."""
    comb = np.sqrt(se_a**2 + se_b**2)
    return bool(np.isfinite(comb) and diff > k * comb)


def spread(da):
    """Relative spread between bed models at each tau*: (max - min) / mean."""
    return ((da.max("bed_model") - da.min("bed_model")) / da.mean("bed_model")).values


def rel_range(a):
    a = np.asarray(a, float)
    return float(np.nanmax(a) - np.nanmin(a)) / float(np.nanmean(a))


def bed_models(ds):
    return [str(b) for b in ds["bed_model"].values]
