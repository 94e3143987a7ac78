"""What a notebook user does with the wip Python module: the basin of attraction of the PD-stabilised
pendulum with the separatrix that bounds it, a PID stability map with its boundary, and a tuning run.

    PYTHONPATH=build/python python3 examples/phase_plane_and_pid.py [OUT_DIR]

writes basin.png, stability_map.png and tuning.png into OUT_DIR (default docs/python/). The test
python.example runs it headless (the Agg backend) so that it cannot rot.
"""
import os
import sys

import matplotlib

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

import wip  # noqa: E402


def basin_figure(out):
    """Draws basin.png; returns, per ground (flat, incline), the basin, separatrix and equilibria."""
    drawn = []
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8), sharey=True)
    fates = ListedColormap(["#9ecae1", "#fdd0a2", "#d9d9d9"])  # caught, fell, undecided
    for ax, ground in zip(axes, [dict(), dict(surface="incline", eps=0.2)]):
        b = wip.basin(grid=(90, 90), alpha=(-1.5, 1.5), alpha_dot=(-1.5, 1.5), tau=100.0, **ground)
        ax.pcolormesh(b.alphas, b.alpha_dots, b.fates, cmap=fates, vmin=0, vmax=2, shading="nearest")
        s = wip.separatrix(**ground)  # of the k2 = 0 flow: the region k2 > 0 enlarges
        if s.kind != "none":
            ax.plot(s.curve[:, 0], s.curve[:, 1], "k-", lw=1.2, label=f"separatrix ({s.kind})")
        eq = wip.equilibria(**ground)
        drawn.append((b, s, eq))
        ax.plot([e.alpha for e in eq.equilibria], [0.0] * len(eq.equilibria), "k.", ms=6)
        title = "flat" if not ground else f"incline, eps = {ground['eps']}"
        ax.set_title(f"{title}: caught {b.caught_fraction:.0%}", fontsize=10)
        ax.set_xlabel("alpha")
        ax.legend(loc="lower left", fontsize=8)
    axes[0].set_ylabel("alpha'")
    fig.suptitle("Basin of attraction, PD k1 = 1.5, k2 = 0.05 (blue: caught)", fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "basin.png"), dpi=80)
    plt.close(fig)
    return drawn


def map_figure(out):
    """Draws stability_map.png; returns the map and the closed forms drawn over it."""
    m = wip.stability_map(x="k2:0:1:60", y="k3:0:1:60")
    r = wip.rh(k2=1.0)  # the closed forms at k2 = 1: k3_max = k1 S - zeta/2 - 1 and S are slopes
    fig, ax = plt.subplots(figsize=(5.2, 4.2))
    mesh = ax.pcolormesh(m.xs, m.ys, m.spectral_abscissa, cmap="RdBu_r", shading="nearest",
                         vmin=-0.5, vmax=0.5)
    fig.colorbar(mesh, ax=ax, label="spectral abscissa")
    ax.plot(m.boundary[:, 0], m.boundary[:, 1], "k.", ms=2, label="boundary (traced)")
    k2 = np.linspace(0, 1, 50)
    ax.plot(k2, k2 * r.k3_max, "g--", lw=1, label="exact k3 = k2 (k1 S - zeta/2 - 1)")
    ax.plot(k2, k2 * r.s, "m:", lw=1.5, label="paper's k3 = k2 S")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel("k2")
    ax.set_ylabel("k3")
    ax.set_title(f"PID stability map, k1 = 1.5: {m.stable_fraction:.0%} stable", fontsize=10)
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_map.png"), dpi=80)
    plt.close(fig)
    return m, r


def tuning_figure(out):
    t = wip.tune(objective="decay", bound=["k1:0.5:5", "k2:0.01:2", "k3:0:1"],
                 global_evaluations=300, local_evaluations=100)
    g = t.gains
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    history = [h for h in t.history if h.feasible]
    a.plot([h.index for h in history], np.minimum.accumulate([h.objective for h in history]), "b-")
    a.set_xlabel("evaluation")
    a.set_ylabel("best spectral abscissa")
    a.set_title(f"tuning ({t.evaluations} evaluations)", fontsize=10)
    for label, gains in [("paper (1.5, 0.2, 0.05)", dict(k1=1.5, k2=0.2, k3=0.05)),
                         (f"tuned ({g.k1:.2f}, {g.k2:.2f}, {g.k3:.2f})",
                          dict(k1=g.k1, k2=g.k2, k3=g.k3))]:
        s = wip.simulate(alpha0=0.3, tau=40.0, dt_out=0.05, **gains)
        b.plot(s.tau, s.states[:, 0], label=label)
    b.set_xlabel("tau")
    b.set_ylabel("alpha")
    b.set_title("step from alpha = 0.3", fontsize=10)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "tuning.png"), dpi=80)
    plt.close(fig)
    return t


def main(out):
    """Writes the three figures into out; returns what each shows (python/tests/test_example.py
    checks it against the reference values)."""
    os.makedirs(out, exist_ok=True)
    basins = basin_figure(out)
    stability_map, closed_forms = map_figure(out)
    t = tuning_figure(out)
    print(f"tuned gains {t.gains.to_dict()}, decay {t.objective:.4f} (paper {t.paper_objective:.4f})")
    print(f"figures in {out}")
    return dict(basins=basins, stability_map=stability_map, closed_forms=closed_forms, tuning=t)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..",
                                                           "docs", "python"))
