"""Pictures of media and droplet paths with matplotlib, in the style of the CLI's PNGs
(experiments/output/render.cpp): grains grey, the grains a droplet touched darker, periodic images cut
at the box's sides, centre-of-mass paths wrapped into the box (blue: exited, red: stuck or
failed), the final ring black."""
from __future__ import annotations

from typing import Optional

import numpy as np

from .medium import Medium
from .session import SearchResult
from .simulation import SimResult, simulate


def _wrapped_segments(x: np.ndarray, y: np.ndarray, width: float, periodic: bool):
    """The path split where it crosses a periodic side, each piece wrapped into [0, W]."""
    if not periodic:
        return [(x, y)]
    cell = np.floor(x / width)
    xs = x - width * cell
    breaks = np.nonzero(np.diff(cell) != 0)[0] + 1
    return [(xs[a:b], y[a:b]) for a, b in zip(np.r_[0, breaks], np.r_[breaks, x.size]) if b - a > 1]


def draw(medium: Medium, result: Optional[SimResult] = None, *, ax=None, title: Optional[str] = None,
         rings: bool = True, alpha: Optional[float] = None):
    """Draws a medium and, optionally, droplets' paths through it.

    Parameters
    ----------
    medium : Medium
        The medium: grains grey, the grains the droplets touched darker.
    result : SimResult, optional
        Droplets from ``simulate(..., record_path=True)``: their centre-of-mass paths (blue:
        exited, red: stuck or failed) and final rings.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    title : str, optional
        The title (default: the porosity, and T of a single droplet or the mean T of several).
    rings : bool
        Draw the final rings.
    alpha : float, optional
        The paths' opacity (default 1 for one droplet, 0.5 for several).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle, Rectangle

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 5 * max(0.5, min(2.0, medium.height / medium.width))))
    W, H = medium.width, medium.height
    touched = set()
    if result is not None:
        for t in result.touched:
            touched.update(int(i) for i in t)
    ax.add_patch(Rectangle((0, 0), W, H, facecolor=(0.96, 0.97, 1.0), edgecolor="none", zorder=0))
    shifts = (-W, 0.0, W) if medium.periodic_x else (0.0,)
    light, dark = [], []
    for i, (x, y, r) in enumerate(zip(medium.x, medium.y, medium.r)):
        for s in shifts:
            if x + s + r < 0 or x + s - r > W:
                continue
            (dark if i in touched else light).append(Circle((x + s, y), r))
    clip = Rectangle((0, -H), W, 3 * H, transform=ax.transData)
    for patches, colour in ((light, (0.72, 0.74, 0.78)), (dark, (0.45, 0.47, 0.52))):
        pc = PatchCollection(patches, facecolor=colour, edgecolor=(0.3, 0.3, 0.35), linewidth=0.5, zorder=1)
        pc.set_clip_path(clip)
        ax.add_collection(pc)
    if result is not None and result.paths is not None:
        single = len(result) == 1
        a = alpha if alpha is not None else (1.0 if single else 0.5)
        for k, path in enumerate(result.paths):
            colour = (0.05, 0.25, 0.8) if result.status_code[k] == 0 else (0.8, 0.2, 0.1)
            for xs, ys in _wrapped_segments(path[:, 1], path[:, 2], W, medium.periodic_x):
                ax.plot(xs, ys, color=colour, alpha=a, linewidth=1.5 if single else 0.8, zorder=2)
            if rings and result.rings is not None and len(result.rings[k]):
                ring = result.rings[k]
                rx = ring[:, 0] - (W * np.floor(path[-1, 1] / W) if medium.periodic_x else 0.0)
                ax.fill(rx, ring[:, 1], facecolor="none", edgecolor=(0.1, 0.1, 0.1), linewidth=1.0, zorder=3)
        # The starts, green, at the start height of the first point of each path.
        starts = np.array([[p[0, 1] % W if medium.periodic_x else p[0, 1], p[0, 2]] for p in result.paths if len(p)])
        if starts.size:
            ax.scatter(starts[:, 0], starts[:, 1], s=12, color=(0.1, 0.6, 0.2), zorder=4)
    ax.set_xlim(0, W)
    ax.set_ylim(-0.1 * H, 1.15 * H)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title is None:
        title = f"porosity {medium.porosity:.3f}"
        if result is not None and len(result) == 1:
            title += f", T = {result.tortuosity[0]:.4f} ({result.status[0]})"
        elif result is not None:
            title += f", {len(result)} droplets, mean T (exited) {result.mean_tortuosity():.4f}"
    ax.set_title(title, fontsize=9)
    return ax


def draw_search(result: SearchResult, *, ax=None, title: Optional[str] = None):
    """The best layout of a search with the path of its middle start replayed.

    Parameters
    ----------
    result : SearchResult
        What :func:`droptort.session.search` or :func:`~droptort.session.load_result` returned.
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure).
    title : str, optional
        The title (default: the optimizer, the objective's value, the middle start's T and the
        held-out means at 1e-3 and across the inlet).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    m = result.medium
    replay = simulate(m, [0.5 * m.width], result.params, record_path=True)
    if title is None:
        title = (f"{result.best['optimizer']['name']}, {result.best['objective']['name']}: value {result.value:.4f}, "
                 f"T(middle) {result.tortuosity:.4f}")
        for name in ("1e-3", "inlet"):  # the held-out levels by name (a report may lack one)
            if name in result.held_out:
                level = result.held_out[name]
                title += f", held out {name} {level.mean:.4f}"
    return draw(m, replay, ax=ax, title=title)
