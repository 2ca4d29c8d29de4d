"""Mutation score per module from ``mutmut results --all true`` (lines ``seadesign.module.x_fn__mutmut_3: killed``)."""

import collections
import sys

counts = collections.defaultdict(collections.Counter)
for line in open(sys.argv[1], encoding="utf-8"):
    if ":" not in line or "__mutmut_" not in line:
        continue
    name, status = (x.strip() for x in line.rsplit(":", 1))
    module = name.split(".x")[0].split("__mutmut_")[0].rsplit(".", 1)[0] if ".x" not in name else name.split(".x")[0]
    counts[module][status] += 1
print(f"{'module':<28} {'killed':>7} {'survived':>9} {'other':>6} {'score':>7}")
for module in sorted(counts):
    c = counts[module]
    total = sum(c.values())
    other = total - c["killed"] - c["survived"]
    print(f"{module:<28} {c['killed']:>7} {c['survived']:>9} {other:>6} {100 * c['killed'] / max(total, 1):>6.1f}%")
