"""The book's figure style equals seaborn's theme without importing seaborn, and draws the same pixels."""

import subprocess
import sys

import pytest

SCRIPT = r"""
import io, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
if sys.argv[1] == "seaborn":
    import seaborn as sns
    sns.set_theme(context="notebook", style="whitegrid", palette="colorblind")
    matplotlib.rcParams.update({"figure.dpi": 96, "savefig.dpi": 150, "figure.figsize": (7.5, 4.0),
                                "axes.titlesize": 11})
else:
    from seadesign.book import plotting
    plotting.use_style()
    assert "seaborn" not in sys.modules and "scipy.stats" not in sys.modules, "use_style imported seaborn"
fig, ax = plt.subplots()
x = np.linspace(0, 1, 50)
for k in range(4):
    ax.plot(x, np.sin(x * (k + 1)), label=f"line {k}")
ax.bar([0.2, 0.5], [0.3, -0.2], width=0.1)
ax.set_title("a title"); ax.set_xlabel("x [s]"); ax.legend(title="legend")
buf = io.BytesIO()
fig.savefig(buf, format="raw")
sys.stdout.buffer.write(buf.getvalue())
"""


def _pixels(which):
    return subprocess.run([sys.executable, "-c", SCRIPT, which], capture_output=True, check=True).stdout


def test_theme_equals_seaborns_settings():
    import matplotlib as mpl
    from matplotlib.colors import to_rgb

    sns = pytest.importorskip("seaborn")
    from seadesign.book import plotting

    with mpl.rc_context():
        mpl.rcdefaults()
        base = dict(mpl.rcParams)
        sns.set_theme(context="notebook", style="whitegrid", palette="colorblind")
        theirs = {k: v for k, v in mpl.rcParams.items() if base.get(k) != v}
        mpl.rcdefaults()
    colors = theirs.pop("axes.prop_cycle").by_key()["color"]
    assert [to_rgb(c) for c in plotting.COLORBLIND] == [to_rgb(c) for c in colors]
    assert theirs.pop("image.cmap") == "rocket"  # a colour map no figure of the book uses
    ours = {k: mpl.rcParams.validate[k](v) for k, v in plotting.SEABORN_THEME.items()}
    assert ours == theirs


def test_a_figure_draws_the_same_pixels_as_with_seaborn():
    assert _pixels("ours") == _pixels("seaborn")
