"""Plot a run's log with matplotlib, no notebook: the load's path against its reference and
the tracking error over time, from ``flotilla.run_with_log`` (or ``read_log(run_dir)`` of an
existing run directory).

``python examples/python/plot_log.py [controller] [out.png]``
"""

import sys

import numpy as np

import flotilla


def main(controller: str = "geometric", out: str = "paper_tank.png") -> str:
    import matplotlib  # type: ignore[import-not-found, unused-ignore]

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # type: ignore[import-not-found, unused-ignore]

    metrics, log = flotilla.run_with_log("paper_tank", controller)
    err = np.hypot(log["load_x"] - log["ref_x"], log["load_y"] - log["ref_y"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(log["ref_x"], log["ref_y"], "k--", label="reference")
    ax1.plot(log["load_x"], log["load_y"], label="load")
    for i in range(2):
        ax1.plot(log[f"v{i}_x"], log[f"v{i}_y"], lw=0.8, label=f"vehicle {i}")
    ax1.set_aspect("equal")
    ax1.set_xlabel("x (m, east)")
    ax1.set_ylabel("y (m, north)")
    ax1.legend()
    ax2.semilogy(log["t"], np.maximum(err, 1e-6))
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("tracking error (m)")
    ax2.set_title(f"{controller}: settled RMS {metrics['tracking_rms_settled_m'] * 1000:.1f} mm")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    main(*sys.argv[1:3])
