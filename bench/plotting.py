"""What the benchmarks' log-log plots share: an off-screen figure of panels side by side,
and its finish (labels, a title naming the machine, the file)."""

from __future__ import annotations

import os
import platform


def figure(panels: int, size):
    """(fig, axes) of `panels` panels side by side sharing y, drawn without a screen."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt.subplots(1, panels, figsize=size, sharey=True)


def finish(fig, axes, x_label: str, title: str, path: str, legend_size: int = 8) -> None:
    """Grid, axis labels and a legend; the title with the machine it ran on; saved."""
    for ax in axes:
        ax.set_xlabel(x_label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("seconds (best run)")
    axes[-1].legend(fontsize=legend_size)
    fig.suptitle(f"{title} ({platform.machine()}, {os.cpu_count()} cores, Python "
                 f"{platform.python_version()})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"plot: {path}\n")
