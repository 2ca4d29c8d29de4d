"""The paper's stand-in beside the true model, for the book's tables.

A design on the paper's convex stand-in (eq. 9, limits with Coulomb friction neglected) and
the exact design on the true model (eq. 8, every limit with friction kept) of the same task,
side by side: both compliances, both energies of each, and whether each design meets its
limits once friction is kept (:attr:`seadesign.design.SpringDesign.limits_with_friction`).
"""

from __future__ import annotations

import pandas as pd

from ..design import InfeasibleDesignError, design_spring

__all__ = ["compare_models"]


def _verdict(design) -> str:
    broken = [f"{name} {value:.4g} > {bound:.4g}" for name, (value, bound) in design.limits_with_friction.items()
              if not value <= bound * (1 + 1e-9)]
    return "all met" if not broken else "breaks " + "; ".join(broken)


def compare_models(cases) -> pd.DataFrame:
    """Stand-in and true-model designs of each case, two rows per case.

    Parameters
    ----------
    cases : sequence of tuple
        ``(label, trajectory or tasks, actuator, limits)``; ``limits`` are
        :func:`~seadesign.design.design_spring` keywords.

    Returns
    -------
    DataFrame
        Columns ``case``, ``designed on``, ``compliance [mrad/(N·m)]``, ``eq. 9 [J]``, ``eq. 8 [J]``,
        ``limits with friction``; the true model's rows also carry the differences to the stand-in
        in ``compliance change [%]`` and ``eq. 8 saving [%]``.
    """
    rows = []
    for label, traj, act, limits in cases:
        designs = {}
        for model, name in (("convex", "eq. 9, friction neglected (paper)"), ("true", "eq. 8, friction kept (true)")):
            try:
                designs[model] = d = design_spring(traj, act, model=model, **limits)
            except InfeasibleDesignError as exc:
                rows.append({"case": label, "designed on": name, "limits with friction":
                             "infeasible: " + ", ".join(exc.conflicts)})
                continue
            rows.append({"case": label, "designed on": name, "compliance [mrad/(N·m)]": 1e3 * d.compliance_rad_per_nm,
                         "eq. 9 [J]": d.energy_convex_j, "eq. 8 [J]": d.energy_exact_j,
                         "limits with friction": _verdict(d)})
        if len(designs) == 2:
            c, t = designs["convex"], designs["true"]
            rows[-1]["compliance change [%]"] = 100.0 * (t.compliance_rad_per_nm / c.compliance_rad_per_nm - 1.0) if \
                c.compliance_rad_per_nm else float("nan")
            rows[-1]["eq. 8 saving [%]"] = 100.0 * (1.0 - t.energy_exact_j / c.energy_exact_j)
    cols = ["case", "designed on", "compliance [mrad/(N·m)]", "eq. 9 [J]", "eq. 8 [J]", "compliance change [%]",
            "eq. 8 saving [%]", "limits with friction"]
    return pd.DataFrame(rows).reindex(columns=cols)
