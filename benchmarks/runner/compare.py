"""The pre-registered comparison of a spec (:class:`benchmarks.runner.spec.Comparison`) computed from the rows of
its two arms: units paired on the benchmark's pair fields, the exact two-sided sign test on the discordant pairs."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

__all__ = ["compare", "sign_test_p"]


def sign_test_p(a_only: int, b_only: int) -> float:
    """The exact two-sided sign-test p-value of ``a_only`` against ``b_only`` discordant pairs (1.0 without any):
    twice the binomial(n, 1/2) tail of the smaller count, at most 1."""
    n = a_only + b_only
    if n == 0:
        return 1.0
    k = min(a_only, b_only)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2**n
    return min(1.0, 2.0 * tail)


def compare(comparison, rows_a: Iterable[dict], rows_b: Iterable[dict], pair_fields: Sequence[str]) -> dict:
    """The comparison's record: the pairs (units both arms ran, keyed by ``pair_fields``), how many each arm
    alone succeeded on (``a_only``, ``b_only``), both and neither, the rates on the pairs, the sign test's
    p-value and the answer at ``alpha`` (``"<arm> better"`` or ``"no difference shown"``)."""
    key = lambda r: tuple(r.get(f) for f in pair_fields)  # noqa: E731
    a = {key(r): bool(r[comparison.outcome]) for r in rows_a}
    b = {key(r): bool(r[comparison.outcome]) for r in rows_b}
    pairs = sorted(set(a) & set(b), key=str)
    a_only = sum(a[k] and not b[k] for k in pairs)
    b_only = sum(b[k] and not a[k] for k in pairs)
    both = sum(a[k] and b[k] for k in pairs)
    p = sign_test_p(a_only, b_only)
    arm_a, arm_b = comparison.arms
    if p < comparison.alpha:
        answer = f"{arm_a if a_only > b_only else arm_b} better"
    else:
        answer = "no difference shown"
    n = len(pairs)
    return {
        "question": comparison.question,
        "arms": list(comparison.arms),
        "outcome": comparison.outcome,
        "statistic": comparison.statistic,
        "alpha": comparison.alpha,
        "paired_on": list(pair_fields),
        "pairs": n,
        "unpaired": {arm_a: len(set(a) - set(b)), arm_b: len(set(b) - set(a))},
        "a_only": int(a_only),
        "b_only": int(b_only),
        "both": int(both),
        "neither": int(n - a_only - b_only - both),
        "rate": {arm_a: (a_only + both) / n if n else float("nan"), arm_b: (b_only + both) / n if n else float("nan")},
        "p_value": p,
        "answer": answer,
    }
