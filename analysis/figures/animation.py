"""An animated GIF of a run: every frame of its complete windows drawn as a snapshot
(:mod:`analysis.figures.snapshot`), on request only (the workflow's ``animate`` rule)."""

from __future__ import annotations

from pathlib import Path

from ..core.runmeta import RunMeta
from ..core.settings import AnalysisSettings
from ..runpass import stream
from ..runpass.snapshot_data import DEFAULT_QUANTITY, check_quantity, window_snapshots
from .snapshot import (
    CMAP,
    GID_FLOW,
    MAX_WIDTH_DM,
    PANEL_WIDTH_IN,
    chain_width_pt,
    color_norm,
    draw_snapshot,
    largest_normal_force,
    run_title,
    snapshot_figure,
)


def animate_run(
    run_dir: str | Path,
    path: str | Path,
    settings: AnalysisSettings | dict | None = None,
    quantity: str = DEFAULT_QUANTITY,
    fps: float = 5.0,
    dpi: int = 100,
    panel_width_in: float = PANEL_WIDTH_IN,
    max_width_dm: float = MAX_WIDTH_DM,
    cmap: str = CMAP,
) -> int:
    """Write an animated GIF of every frame of the complete windows of a run.

    The transient windows are included (the start of shearing is worth seeing).
    The colour and force scales are those of the first window, so that the
    frames are comparable; one window is held at a time.  Written with
    matplotlib's Pillow writer (no external encoder needed) to a temporary
    file that is renamed over ``path`` once complete.

    Parameters
    ----------
    run_dir, settings, quantity
        As in :func:`run_snapshot`.
    path : path
        The ``.gif`` to write.
    fps : float
        Frames per second.
    dpi : int
        Resolution [dots per inch].
    panel_width_in, max_width_dm, cmap
        As in :func:`snapshot_figure`.

    Returns
    -------
    int
        Number of frames written.
    """
    from matplotlib.animation import PillowWriter

    check_quantity(quantity)
    meta = RunMeta.read(run_dir)
    layout = meta.layout(settings)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.gif")
    writer, fig, n = PillowWriter(fps=fps), None, 0
    try:
        for window in stream.iter_windows(layout, include_transient=True):
            snaps = window_snapshots(window, quantity)
            for snap in snaps:
                title = f"frame {snap.frame}, t = {snap.time:.4g} $\\tau$"
                if fig is None:  # the first window fixes the layout and both scales
                    norm, fn_max = color_norm(snaps), largest_normal_force(snaps)
                    fig = snapshot_figure(
                        [snap],
                        [title],
                        run_title(meta),
                        panel_width_in,
                        max_width_dm,
                        cmap,
                        norm,
                        fn_max,
                    )
                    ax = fig.axes[0]
                    cmap_obj = next(c.cmap for c in ax.collections if c.get_gid() == GID_FLOW)
                    max_width_pt = chain_width_pt(max_width_dm, panel_width_in, snap.L_x)
                    writer.setup(fig, tmp, dpi=dpi)
                else:  # redraw the panel in place: the writer grabs this figure
                    for coll in list(ax.collections):
                        coll.remove()
                    draw_snapshot(ax, snap, norm, cmap_obj, fn_max, max_width_pt)
                    ax.set_title(title, fontsize=9)
                writer.grab_frame()
                n += 1
        if fig is not None:
            writer.finish()
            tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)
    return n
