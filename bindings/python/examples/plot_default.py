"""Plot the built-in default case (the paper's Table 1 pair, T0 = 40 N·m) with matplotlib.

    pip install ./bindings/python matplotlib
    python bindings/python/examples/plot_default.py            # opens a window
    python bindings/python/examples/plot_default.py mesh.png   # writes a PNG instead

Three panels over one mesh cycle: the mesh stiffness K_mesh, the loaded static transmission
error LSTE, and the load-sharing ratio of each tooth pair in the zone.
"""

import sys

import gearmesh


def main(out=None):
    import matplotlib

    if out is not None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    res = gearmesh.run()  # = gearmesh.run(gearmesh.default_config())
    s = res.summary
    print(
        f"{len(res)} positions, contact ratio {s['contact_ratio']:.4f}, "
        f"K_mesh mean {s['k_mesh_mean_n_per_m']:.4e} N/m, LSTE p-p {s['lste_pp_um']:.4f} µm"
    )

    fig, (ax_k, ax_te, ax_lsr) = plt.subplots(3, 1, sharex=True, figsize=(7, 8))
    ax_k.plot(res.angle_deg, res.k_mesh / 1e8)
    ax_k.set_ylabel("K_mesh (10⁸ N/m)")
    ax_te.plot(res.angle_deg, res.lste * 1e6, label="LSTE")
    ax_te.plot(res.angle_deg, res.nste * 1e6, label="NSTE")
    ax_te.set_ylabel("transmission error (µm)")
    ax_te.legend()
    for k in range(res.lsr.shape[1]):
        in_zone = res.pairs_in_zone > k
        ax_lsr.plot(res.angle_deg[in_zone], res.lsr[in_zone, k], ".", ms=2, label=f"pair {k + 1}")
    ax_lsr.set_ylabel("load-sharing ratio")
    ax_lsr.set_xlabel("pinion angle (°)")
    ax_lsr.set_ylim(-0.05, 1.05)
    ax_lsr.legend()
    fig.suptitle(
        f"Table 1 pair, T0 = {s['torque_nm']:g} N·m, {s['settings']['contact']} contact"
    )
    fig.tight_layout()
    if out is None:
        plt.show()
    else:
        fig.savefig(out, dpi=120)
        print(f"wrote {out}")
    return res


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
