"""Writing a figure: PNG (and PDF) files, atomically, with no plotting backend needed."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from ..core.rundir import atomic_write


def save(fig: Figure, png: str | Path, pdf: str | Path | None = None, dpi: int = 150) -> None:
    """Write ``fig`` as PNG (and PDF) atomically, so no half-written figure remains.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; it needs no backend (``savefig`` picks the renderer of the format).
    png : str or Path
        The PNG file.
    pdf : str or Path, optional
        The PDF file, if one is wanted.
    dpi : int
        Resolution of the PNG.
    """
    for path in (png, pdf):
        if path is None:
            continue
        with atomic_write(path, "wb") as fh:
            fig.savefig(fh, format=Path(path).suffix.lstrip("."), dpi=dpi, bbox_inches="tight")
