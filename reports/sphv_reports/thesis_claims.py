"""The thesis's claims (method.md §3, the paper's section 2.2.1), evaluated from
the results table rather than asserted.

Each claim is checked on every comparable set of rows: rows that agree on every
column except the one the claim varies (the formula, or the constant C), with
the formula's name removed from the case name so that otherwise identical
cases pair up. A claim PASSES when it holds in every comparison (ties within
round-off are counted apart and do not count as holding), and FAILS otherwise,
with the counts and the worst counter-example, so a reader sees how it fails.
"""
import math
import re
from dataclasses import dataclass, field

from .convergence_fit import EXACT_ERROR

# Two errors within this relative difference are a tie (round-off): on a
# symmetric lattice BGAF and DGAF are algebraically equal in the interior
# (sum_j gradW_ij = 0), and their computed errors then differ in the last digits.
TIE_RELATIVE = 1e-6

MATCH_COLUMNS = ("study", "operator", "kernel", "field", "layout", "jitter", "path", "level",
                 "region", "norm", "h_over_dx", "dim", "band")

_CONSTANT_PATTERNS = (re.compile(r"(?:^|[^A-Za-z])C\s*=\s*([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)"),
                      re.compile(r"constant[-_ ]?([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)"))


def is_constant_field(name):
    return name == "constant" or name.startswith("constant")


def constant_value(row):
    """The C of a constant field f = C, when the field or case name states it (C=5, constant-5)."""
    for text in (row["field"], row["case"]):
        for pattern in _CONSTANT_PATTERNS:
            m = pattern.search(text)
            if m:
                try:
                    return float(m.group(1))
                except ValueError:
                    pass
    return None


def _case_without(case, word):
    return re.sub(r"(?<![A-Za-z0-9])" + re.escape(word) + r"(?![A-Za-z0-9])", "*", case)


def _strip_constant(text):
    """text with the value of C (as matched by constant_value) replaced by '*'."""
    for pattern in _CONSTANT_PATTERNS:
        text = pattern.sub(lambda m: m.group(0)[:m.start(1) - m.start(0)] + "*", text)
    return text


def _match_key(row, without):
    """The comparison key of a row, ignoring `without` ('formula' or 'constant') and its
    mention in the case name."""
    case, field_name = row["case"], row["field"]
    if without == "formula":
        case = _case_without(case, row["formula"])
    elif without == "constant":
        case, field_name = _strip_constant(case), _strip_constant(field_name)
    cols = [c for c in MATCH_COLUMNS if c not in (without, "field")]
    return (case, field_name) + tuple(row.get(c, "") for c in cols)


@dataclass
class Claim:
    statement: str
    source: str
    status: str = "NOT EVALUATED"      # PASS, FAIL, NOT EVALUATED
    holds: int = 0
    ties: int = 0
    ties_exact: int = 0                 # ties where both errors are at round-off
    violations: int = 0
    evidence: str = ""
    worst: str = ""
    by_layout: dict = field(default_factory=dict)  # layout -> [holds, ties, violations]

    @property
    def total(self):
        return self.holds + self.ties + self.violations

    def record(self, row, outcome):
        layout = row["layout"] + {"true": " + band", "false": " no band"}.get(row.get("band", ""), "")
        counts = self.by_layout.setdefault(layout, [0, 0, 0])
        if outcome == "tie-exact":
            self.ties_exact += 1
            outcome = "tie"
        index = {"hold": 0, "tie": 1, "violation": 2}[outcome]
        counts[index] += 1
        if outcome == "hold":
            self.holds += 1
        elif outcome == "tie":
            self.ties += 1
        else:
            self.violations += 1

    def conclude(self, what):
        if self.total == 0:
            self.status = "NOT EVALUATED"
            self.evidence = f"the table has no rows for this comparison ({what})"
            return
        self.status = "PASS" if self.violations == 0 and self.ties == 0 else "FAIL"
        self.evidence = (f"holds in {self.holds} of {self.total} comparisons"
                         + (f", ties in {self.ties} ({self.ties_exact} with both errors at round-off "
                            f"≤ {EXACT_ERROR:g}, {self.ties - self.ties_exact} equal to {TIE_RELATIVE:g} "
                            f"relative)" if self.ties else "")
                         + (f", violated in {self.violations}" if self.violations else "")
                         + f" ({what})")


def _finite(rows):
    return [r for r in rows if math.isfinite(r["error"])]


def _describe(row):
    return (f"{row['kernel']}, {row['layout']} jitter {row['jitter']:g}, {row['path']}, "
            f"level {row['level']}, {row['region']} {row['norm']}")


def _claim_exactness(rows, formula, exact, statement, label):
    claim = Claim(statement, "method.md §3 (paper §2.2.1)")
    worst = None
    for r in _finite(rows):
        if r["formula"] != formula:
            continue
        is_exact = r["error"] <= EXACT_ERROR
        outcome = "hold" if is_exact == exact else "violation"
        claim.record(r, outcome)
        if outcome == "violation":
            badness = r["error"] if exact else -r["error"]
            if worst is None or badness > worst[0]:
                worst = (badness, r)
    claim.conclude(f"{label}; exact means error ≤ {EXACT_ERROR:g}")
    if worst is not None:
        claim.worst = f"{_describe(worst[1])}: error {worst[1]['error']:.3g}"
    return claim


def _pairs(rows, better, worse):
    """Comparable (better-formula row, worse-formula row) pairs."""
    index = {}
    for r in _finite(rows):
        if r["formula"] in (better, worse):
            index.setdefault(_match_key(r, "formula"), {})[r["formula"]] = r
    return [(d[better], d[worse]) for d in index.values() if better in d and worse in d]


def _outcome(smaller, larger):
    """'hold' when smaller < larger beyond round-off; 'tie-exact' when both are at round-off,
    'tie' when equal to TIE_RELATIVE; else 'violation'."""
    scale = max(smaller, larger)
    if scale <= EXACT_ERROR:
        return "tie-exact"
    if abs(larger - smaller) <= TIE_RELATIVE * scale:
        return "tie"
    return "hold" if smaller < larger else "violation"


def _claim_ordering(rows, better, worse, statement, label, source="method.md §3 (paper §2.2.1)"):
    claim = Claim(statement, source)
    worst = None
    for b, w in _pairs(rows, better, worse):
        outcome = _outcome(b["error"], w["error"])
        claim.record(b, outcome)
        if outcome == "violation":
            ratio = b["error"] / w["error"] if w["error"] > 0 else math.inf
            if worst is None or ratio > worst[0]:
                worst = (ratio, b, w)
    claim.conclude(label)
    if worst is not None:
        _, b, w = worst
        claim.worst = (f"{_describe(b)}: {better} {b['error']:.3g} vs {worse} {w['error']:.3g}")
    return claim


def _claim_grows_with_constant(rows, formula):
    claim = Claim(f"{formula_label(formula)}'s error on f = C grows with C (C > 0)",
                  "method.md §3 (paper §2.2.1)")
    groups = {}
    for r in _finite(rows):
        if r["formula"] != formula:
            continue
        c = constant_value(r)
        if c is not None:
            groups.setdefault(_match_key(r, "constant"), []).append((abs(c), r))
    worst = None
    for members in groups.values():
        members.sort(key=lambda m: m[0])
        if len({m[0] for m in members}) < 2:
            continue
        for (c0, r0), (c1, r1) in zip(members, members[1:]):
            if c1 == c0:
                continue
            outcome = _outcome(r0["error"], r1["error"])
            claim.record(r0, outcome)
            if outcome == "violation" and worst is None:
                worst = (c0, r0, c1, r1)
    claim.conclude("consecutive constants C in otherwise identical cases")
    if claim.total == 0:
        claim.evidence = ("not evaluable: the table does not give two constants C for the same case "
                          "(C is read from the field or case name, as `C=5` or `constant-5`)")
    if worst is not None:
        c0, r0, c1, r1 = worst
        claim.worst = (f"{_describe(r0)}: C={c0:g} error {r0['error']:.3g}, "
                       f"C={c1:g} error {r1['error']:.3g}")
    return claim


THESIS_NAMES = {("gradient", "basic"): "BGAF", ("gradient", "difference"): "DGAF",
                ("gradient", "symmetric"): "SGAF", ("laplacian", "basic"): "BLAF"}


def formula_label(formula, operator="gradient"):
    return THESIS_NAMES.get((operator, formula), formula)


def evaluate(rows):
    """All claims of method.md §3, in the order the thesis states them."""
    grad = [r for r in rows if r["operator"] == "gradient"]
    lap = [r for r in rows if r["operator"] == "laplacian"]
    constant = [r for r in grad if is_constant_field(r["field"])]
    claims = [
        _claim_exactness(constant, "difference", True, "DGAF is exact for f = C",
                         "gradient, constant fields, every row"),
        _claim_exactness(constant, "basic", False, "BGAF is not exact for f = C",
                         "gradient, constant fields, every row"),
        _claim_exactness(constant, "symmetric", False, "SGAF is not exact for f = C",
                         "gradient, constant fields, every row"),
        _claim_grows_with_constant(constant, "basic"),
        _claim_grows_with_constant(constant, "symmetric"),
        _claim_ordering(constant, "basic", "symmetric", "SGAF's error is larger than BGAF's for f = C",
                        "gradient, constant fields, BGAF vs SGAF on the same particles"),
    ]
    for field_name, text in (("linear", "f = x + 2y + 1"), ("quadratic-abc", "f = Ax² + By² + C")):
        subset = [r for r in grad if r["field"] == field_name]
        claims.append(_claim_ordering(subset, "difference", "basic",
                                      f"DGAF is more accurate than BGAF for {text}",
                                      f"gradient, field {field_name}"))
        claims.append(_claim_ordering(subset, "basic", "symmetric",
                                      f"BGAF is more accurate than SGAF for {text}",
                                      f"gradient, field {field_name}"))
    quadratic = [r for r in lap if r["field"] == "quadratic"]
    claims.append(_claim_ordering(quadratic, "difference", "basic",
                                  "The difference Laplacian is more accurate than BLAF for f = x² + y²",
                                  "laplacian, field quadratic", source="method.md §3 (thesis)"))
    return claims
