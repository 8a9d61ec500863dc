"""The figures as drawn (issue #38 item 4, #40's figure papercuts): decimation to the pixels a
line lands on keeps every column's extremes, so a peak never disappears; titles and labels are
whole."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillctl.figures.common import decimate


def _columns(x: np.ndarray, columns: int) -> np.ndarray:
    """The pixel column of each sample, computed here as the figure's x axis maps it."""
    return np.minimum(np.floor((x - x[0]) / (x[-1] - x[0]) * columns).astype(int), columns - 1)


def _signal(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A chirp with noise, a few one-sample spikes up and down, and steps: many local extremes."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 8.0, n)
    y = np.sin(2 * np.pi * (0.5 + 3.0 * t) * t) + 0.2 * rng.standard_normal(n) + np.where(t > 5.0, 2.0, 0.0)
    spikes = rng.choice(n, 12, replace=False)
    y[spikes] += rng.choice([-25.0, 25.0], spikes.size)
    return t, y


@pytest.mark.parametrize("n, columns, seed", [(100_000, 500, 1), (20_000, 960, 2), (4_001, 1000, 3)])
def test_decimation_keeps_the_extremes_of_every_pixel_column(n, columns, seed):
    t, y = _signal(n, seed)
    tx, ty = decimate(t, y, columns)
    assert tx.size <= 4 * columns or tx.size == n
    # a subsequence of the samples, in their order
    idx = np.searchsorted(t, tx)
    assert np.array_equal(t[idx], tx) and np.array_equal(y[idx], ty) and np.all(np.diff(idx) > 0)
    col, kept = _columns(t, columns), _columns(tx, columns)
    for c in np.unique(col):
        here = y[col == c]
        mine = ty[kept == c]
        assert mine.min() == here.min() and mine.max() == here.max(), c       # the column's envelope
        assert mine[0] == here[0] and mine[-1] == here[-1], c                 # joined to its neighbours
    # every spike (a local extreme far out of its column's other values) is drawn
    assert set(np.flatnonzero(np.abs(y) > 20.0)) <= set(idx)


def test_decimation_keeps_every_local_extreme_of_a_signal_with_one_per_column():
    """A slow signal (at most one turn per pixel column) keeps every sample that is larger or
    smaller than both its neighbours."""
    t = np.linspace(0.0, 10.0, 50_001)
    y = np.sin(2 * np.pi * 0.7 * t) + 0.4 * np.sin(2 * np.pi * 2.3 * t) + 0.1 * t
    inner = np.arange(1, t.size - 1)
    extremes = inner[((y[inner] > y[inner - 1]) & (y[inner] > y[inner + 1]))
                     | ((y[inner] < y[inner - 1]) & (y[inner] < y[inner + 1]))]
    assert extremes.size >= 20
    tx, _ = decimate(t, y, 800)
    assert tx.size < 4 * 800 and set(t[extremes]) <= set(tx)


def test_a_short_a_diverged_or_an_unordered_series_is_drawn_whole():
    t = np.linspace(0.0, 1.0, 4000)
    y = np.sin(t)
    assert decimate(t, y, 1000)[0].size == 4000                          # 4 samples a column: nothing gained
    bad = y.copy()
    bad[77] = np.nan
    assert decimate(t, bad, 100)[0].size == 4000                         # a diverged run: every sample
    assert decimate(t[::-1].copy(), y, 100)[0].size == 4000               # not a time axis


def test_a_long_runs_figure_draws_the_decimated_line_with_its_peak():
    """The cost-and-control figure of a 100 000-sample run draws at most 4 points a pixel
    column, and its voltage line still reaches the run's one-sample peak."""
    from drillctl.figures.run import draw_figure
    from drillctl.plant.chain import Plant
    from drillctl.sim.simulate import Trace

    plant = Plant()
    n = 100_001
    t = np.linspace(0.0, 100.0, n)
    u = np.sin(t)
    u[61_234] = 150.0
    x = np.zeros((n, plant.n_states))
    tr = Trace(t=t, x=x, eps=x.copy(), u=u, f=np.zeros((n, 1)), Jx=np.cumsum(np.abs(u)) * 1e-3, Eu=np.zeros(n),
               ctrl_ns=np.zeros(n), info={}, events=0)
    fig = draw_figure("cost_control.png", {"adaptive": tr}, plant, "long")
    line = fig.axes[1].get_lines()[0]
    assert line.get_xdata().size <= 4 * fig.get_figwidth() * 120
    assert np.max(line.get_ydata()) == 150.0 and np.min(line.get_ydata()) == u.min()


# ---- #40's papercuts ----------------------------------------------------------------------------

def _trace(plant, n: int = 201, Jx_end: float = 1.0):
    from drillctl.sim.simulate import Trace

    t = np.linspace(0.0, 2.0, n)
    x = np.outer(np.sin(t), np.arange(1, plant.n_states + 1))
    return Trace(t=t, x=x, eps=0.1 * x, u=np.cos(t), f=np.zeros((n, 1)), Jx=np.linspace(0.0, Jx_end, n),
                 Eu=np.zeros(n), ctrl_ns=np.zeros(n), info={}, events=0)


def _inside(fig, artist, draw: bool = False) -> bool:
    """Whether ``artist`` lies within the figure (no pixel cut at an edge); ``draw`` first for an
    axis label, which takes its place from the tick labels when drawn (a title has its own)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    if draw:
        canvas.draw()
    box = artist.get_window_extent(canvas.get_renderer())
    return box.x0 >= 0.0 and box.x1 <= fig.bbox.width and box.y0 >= 0.0 and box.y1 <= fig.bbox.height


SHIPPED = sorted((Path(__file__).resolve().parents[2] / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("name", ["phase_portrait.png", "cost_control.png"])   # 7.5 and 8 in wide
def test_every_shipped_description_titles_every_figure_whole(name):
    """The title of each figure of each shipped scenario lies inside the figure (the field
    string's phase portrait title was cut at both edges)."""
    from drillctl.figures.common import short_title
    from drillctl.figures.run import draw_figure
    from drillctl.plant.chain import Plant
    from drillctl.scenario import read_yaml

    plant = Plant()
    for path in SHIPPED:
        description = read_yaml(path).get("description") or path.stem
        fig = draw_figure(name, {"adaptive": _trace(plant)}, plant, description, changes=("noise.variance=5",))
        assert _inside(fig, fig._suptitle), (path.name, name)
        assert short_title(description) in fig._suptitle.get_text().replace("\n", " ")


def test_a_jx_of_a_field_string_keeps_its_label_on_the_figure():
    """Jx of 1.8e5 (the field case's torque feedback): the label stays inside the figure."""
    from drillctl.figures.run import draw_figure
    from drillctl.plant.chain import Plant

    plant = Plant()
    fig = draw_figure("cost_control.png", {"adaptive": _trace(plant, Jx_end=1.8e5)}, plant, "field")
    ax_j = fig.axes[0]
    assert "J_x" in ax_j.get_ylabel() and _inside(fig, ax_j.yaxis.label, draw=True)


def test_a_variation_without_its_own_description_is_titled_by_its_name(tmp_path):
    """``base:`` does not hand the base's description (its figures' title) to a variation."""
    from drillctl.scenario import load_scenario

    root = Path(__file__).resolve().parents[2] / "scenarios"
    (tmp_path / "v.yaml").write_text(f"base: {root / 'single_friction.yaml'}\nname: noisier\n"
                                     "noise: {variance: 5.0}\n")
    scn = load_scenario(tmp_path / "v.yaml")
    assert scn.description == "" and (scn.description or scn.name) == "noisier"
    (tmp_path / "w.yaml").write_text(f"base: {root / 'single_friction.yaml'}\nname: mine\ndescription: my own\n")
    assert load_scenario(tmp_path / "w.yaml").description == "my own"


def test_a_single_controllers_sweep_figure_names_the_controller_in_its_legend(tmp_path):
    import pandas as pd

    from drillctl.figures import sweep as fs
    from drillctl.sweep.spec import PlotSpec

    summary = pd.DataFrame({"N": [100, 200, 300], "controller": ["adaptive"] * 3, "Jx": [3.0, 2.0, 1.5],
                            "status": ["ok"] * 3})
    captured = {}
    orig, fs.save_png = fs.save_png, lambda fig, path: captured.setdefault("fig", fig) and path
    try:
        fs.plot_sweep(summary, PlotSpec(kind="line", x="N", file="a.png"), tmp_path / "a.png", "one controller")
    finally:
        fs.save_png = orig
    labels = [t.get_text() for t in captured["fig"].axes[0].get_legend().get_texts()]
    assert labels == ["adaptive"]
