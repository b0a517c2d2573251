#!/usr/bin/python3
"""Draws the pictures in docs/images/ from the data in docs/data/ and from renders of
apps/synthetic_spheres.

    /usr/bin/python3 scripts/make_figures.py [--app PATH] [--only NAME ...]

Needs Debian's python3-matplotlib (apt-get install python3-matplotlib). --app names the
synthetic_spheres binary for the gallery and ghost_layers (default: build/rel, then build/release, then
build/ci-release of this checkout); the other figures need no build. NAME is one of
pipeline, ray_batch, table1, pareto, gallery, ghost_layers.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch, Rectangle  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "docs", "data")
IMAGES = os.path.join(ROOT, "docs", "images")
DPI = 100  # modest files: every figure is at most about 1300 pixels wide


def read_csv(name):
    with open(os.path.join(DATA, name), newline="") as f:
        return list(csv.DictReader(f))


def save(fig, name):
    path = os.path.join(IMAGES, name)
    fig.savefig(path, dpi=DPI, bbox_inches="tight", pad_inches=0.08)
    plt.close(fig)
    print(f"wrote {os.path.relpath(path, ROOT)}")


def box(ax, x, y, w, h, title, lines, colour):
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.02,rounding_size=0.08",
                                facecolor=colour, edgecolor="#333333", linewidth=1.2))
    ax.text(x + w / 2, y + h - 0.16, title, ha="center", va="top", fontsize=10.5, weight="bold")
    ax.text(x + w / 2, y + h - 0.50, "\n".join(lines), ha="center", va="top", fontsize=8,
            family="monospace", linespacing=1.35)


def arrow(ax, start, end, text=None, rad=0.0):
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=14, linewidth=1.3,
                                 color="#333333", connectionstyle=f"arc3,rad={rad}"))
    if text:
        ax.text((start[0] + end[0]) / 2, (start[1] + end[1]) / 2 + 0.12, text, ha="center",
                va="bottom", fontsize=7.5, style="italic")


def draw_pipeline():
    """One frame, stage by stage, with the paper's step and the code that does it."""
    fig, ax = plt.subplots(figsize=(13, 5.4))
    ax.set_xlim(0, 13)
    ax.set_ylim(0, 5.6)
    ax.axis("off")
    w, h = 2.35, 2.1
    top = 3.1
    stages = [
        ("scene + fields", ["Scene, Camera", "FieldView / FieldSet", "render_blocks()", "validate, levels,", "ranges, backend"],
         "#e8eef7"),
        ("block survey", ["survey_active_cells", "skip_distances", "column_runs", "(block_table.hpp)", "per field, per step"],
         "#e6f2e6"),
        ("ray queue", ["bin_active_footprints", "build_ray_queue", "setup_row_rays", "find_active_runs", "per 64x16 tile"],
         "#fdf3e1"),
        ("ray casting", ["march_block", "IsoSteps / SceneSteps", "step, events, hits", "O::remove_finished", "+ batch refill"],
         "#fbe7e7"),
        ("compositing", ["blocks front to back", "flatten_onto_background", "across ranks:", "render_distributed", "(radix-k, sparse)"],
         "#efe6f5"),
    ]
    xs = [0.1 + i * 2.6 for i in range(len(stages))]
    for x, (title, lines, colour) in zip(xs, stages):
        box(ax, x, top - h / 2 + 0.3, w, h, title, lines, colour)
    paper = ["", "survey of ray-\nskipping blocks", "step 1: ray\nqueue construction",
             "steps 2-3: vector loop,\ndynamic loop reconstruction", "image composition"]
    for x, note in zip(xs, paper):
        ax.text(x + w / 2, top + h / 2 + 0.45, note, ha="center", va="bottom", fontsize=8, color="#555555")
    for i in range(len(stages) - 1):
        arrow(ax, (xs[i] + w, top + 0.3), (xs[i + 1], top + 0.3))
    # Output below compositing; opaque slices below the queue.
    box(ax, xs[4], 0.15, w, 1.5, "output", ["write_image", "(OpenImageIO module,", "loaded on first write)"], "#eeeeee")
    arrow(ax, (xs[4] + w / 2, top - h / 2 + 0.3), (xs[4] + w / 2, 1.65))
    sx, sw = xs[1] + 0.5, 3.5
    box(ax, sx, 0.15, sw, 1.5, "opaque slices (no marching)",
        ["slice_pass.cpp: ray-plane t,", "owner block, sample_points;", "clip_depth ends the rays"], "#e1f3f7")
    arrow(ax, (xs[0] + w / 2, top - h / 2 + 0.3), (sx, 0.9), rad=0.25)
    arrow(ax, (xs[2] + w / 2, 1.7), (xs[2] + w / 2, top - h / 2 + 0.3))
    ax.text(xs[2] + w / 2 + 0.08, 1.95, "clip depth", ha="left", va="center", fontsize=7.5, style="italic")
    arrow(ax, (sx + sw, 1.2), (xs[4] + 0.35, top - h / 2 + 0.3), rad=0.15)
    ax.text(xs[3] + 0.35, 1.85, "slice colours,\nblended under", ha="center", va="center", fontsize=7.5,
            style="italic")
    ax.text(6.5, 5.55, "One frame of vismo, stage by stage (each timed in RenderStats::stages)", ha="center",
            va="top", fontsize=12, weight="bold")
    save(fig, "pipeline.png")


def draw_ray_batch():
    """A RayBatch's lanes through one step, compaction and refill (16 lanes drawn of N)."""
    lanes = 16
    finished = {2, 3, 7, 11, 12}
    fig, ax = plt.subplots(figsize=(12, 5.2))
    ax.set_xlim(-3.2, lanes + 0.5)
    ax.set_ylim(-0.6, 7.4)
    ax.axis("off")

    def row(y, labels, colours, caption):
        for i, (label, colour) in enumerate(zip(labels, colours)):
            ax.add_patch(Rectangle((i, y), 0.92, 0.9, facecolor=colour, edgecolor="#333333"))
            ax.text(i + 0.46, y + 0.45, label, ha="center", va="center", fontsize=8)
        ax.text(-0.3, y + 0.45, caption, ha="right", va="center", fontsize=9)

    live, done, fresh, pad = "#9fd3a0", "#f2a3a3", "#9cc2ec", "#dddddd"
    pixels = [f"p{i}" for i in range(lanes)]
    row(6.0, pixels, [live] * lanes, "after refill:\nall lanes live")
    row(4.2, pixels, [done if i in finished else live for i in range(lanes)],
        "after steps:\n5 finished")
    kept = [p for i, p in enumerate(pixels) if i not in finished]
    queue = [f"q{i}" for i in range(len(finished))]
    row(2.4, kept + ["" for _ in finished], [live] * len(kept) + [pad] * len(finished),
        "remove_finished:\norder kept")
    row(0.6, kept + queue, [live] * len(kept) + [fresh] * len(finished), "refill from\nthe RayQueue")
    for j, i in enumerate(i for i in range(lanes) if i not in finished):
        if i != j:
            ax.add_patch(FancyArrowPatch((i + 0.46, 4.2), (j + 0.46, 3.3), arrowstyle="-|>",
                                         mutation_scale=8, linewidth=0.8, color="#555555"))
    ax.text(lanes / 2, 7.35, "RayBatch<N>: one ray per lane, structure of arrays (N = 256 by default; 16 drawn)",
            ha="center", va="top", fontsize=11.5, weight="bold")
    ax.text(lanes / 2, -0.35,
            "fields (for_each_field): pixel, ox oy oz, dx dy dz, t_end, t_exit, dt, t_base, t, f, state, "
            "r g b a, depth, nx ny nz\n"
            "compaction runs once N/16 lanes have finished, per field with one mask "
            "(Highway: CompressBlendedStore); the batch is padded to whole vectors",
            ha="center", va="top", fontsize=8.5)
    save(fig, "ray_batch.png")


def draw_table1():
    """Table 1: seconds per image, vismo against the paper and the peers measured here."""
    rows = read_csv("table1.csv")
    labels = [f"{r['spheres']}\n{r['radius']}" for r in rows]
    series = [("paper (SX-Aurora, 2 VEs)", "paper_s", "#999999"),
              ("ParaView 5.11 (2 ranks)", "paraview_s", "#c9a66b"),
              ("VTK flying edges + Embree", "vtk_embree_s", "#6b8fc9"),
              ("vismo", "vismo_s", "#d9534f")]
    fig, ax = plt.subplots(figsize=(12, 4.6))
    width = 0.2
    for k, (name, key, colour) in enumerate(series):
        xs = [i + (k - 1.5) * width for i in range(len(rows))]
        ax.bar(xs, [float(r[key]) for r in rows], width, label=name, color=colour)
    ax.set_yscale("log")
    ax.set_ylabel("seconds per image (log scale)")
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels(labels, fontsize=8.5)
    ax.set_xlabel("spheres, radius (P = 2, n = 240, 2048x1024, front view, PNG written)")
    ax.grid(axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=9, ncol=4, loc="upper center", bbox_to_anchor=(0.5, 1.13), frameon=False)
    save(fig, "table1.png")


def pareto_front(rows):
    """Settings no other setting beats: faster with coverage and depth p99 as good."""
    def beaten(r):
        return any(o is not r and o["t"] < r["t"] and o["cov"] <= r["cov"] and o["depth"] <= r["depth"]
                   for o in rows)
    return [r for r in rows if not beaten(r)]


def draw_pareto():
    """Time against each error per knob setting of the small-sphere sweep, with the Pareto front."""
    rows = [{"name": r["setting"], "t": float(r["s_per_image"]), "cov": float(r["coverage_pct"]),
             "depth": float(r["depth_p99_h"])} for r in read_csv("sweep_128_R4.csv")]
    front = sorted(pareto_front(rows), key=lambda r: r["t"])
    within = [r for r in rows if r["cov"] <= 0.04 and r["depth"] <= 0.08]
    outside = [r for r in rows if r not in within]
    panels = [("depth", "depth error p99 (grid spacings h)", 0.08),
              ("cov", "coverage mismatch (% of hit pixels)", 0.04)]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.0))
    for ax, (key, label, bound) in zip(axes, panels):
        ax.scatter([r["t"] for r in within], [r[key] for r in within], c="#6b8fc9", s=28,
                   label="within both bounds (coverage <= 0.04%, depth p99 <= 0.08 h)")
        ax.scatter([r["t"] for r in outside], [r[key] for r in outside], c="#d9534f", marker="x", s=36,
                   label="outside a bound")
        ax.plot([r["t"] for r in front], [r[key] for r in front], "-", color="#333333", linewidth=1,
                label="Pareto front: no setting faster with coverage and depth p99 as good")
        default = next(r for r in rows if r["name"] == "default")
        ax.scatter([default["t"]], [default[key]], s=140, facecolors="none", edgecolors="#333333",
                   label="the default")
        for r in rows:
            named = r in front or r is default or r not in within
            # On the coverage panel most settings share 0.0099%: name only the ones that stand apart.
            if key == "cov" and r[key] < 0.011 and r["name"] != "arithmetic double":
                named = False
            if named:
                below = r["name"] == "normals none"
                ax.annotate(r["name"], (r["t"], r[key]), textcoords="offset points",
                            xytext=(6, -11 if below else -3), fontsize=7.5)
        ax.axhline(bound, color="#d9534f", linewidth=0.8, linestyle="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("seconds per image (no PNG; log scale)")
        ax.set_ylabel(label + ", log scale")
        ax.grid(which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8.5, loc="lower center", ncol=2, bbox_to_anchor=(0.5, -0.08),
               frameon=False)
    fig.suptitle("128 spheres, R/4: one knob varied at a time around the defaults (dashed: the bound)",
                 fontsize=11)
    save(fig, "pareto.png")


def find_app(explicit):
    if explicit:
        return explicit
    for tree in ("build/rel", "build/release", "build/ci-release"):
        path = os.path.join(ROOT, tree, "apps", "synthetic_spheres", "synthetic_spheres")
        if os.access(path, os.X_OK):
            return path
    sys.exit("make_figures: no synthetic_spheres binary found; build it or pass --app PATH")


GALLERY = [
    ("an isosurface: 16 spheres (K = 2, s = 0.5), oblique view", ["--K", "2", "--s", "0.5", "--view", "oblique"]),
    ("opaque slice z = 0.5, viridis", ["--slice", "z=0.5", "--colormap", "viridis", "--range", "0,2"]),
    ("16 spheres and the slice z = 0.5 (coolwarm), oblique", ["--K", "2", "--slice", "z=0.5", "--level", "1.0",
                                              "--colormap", "coolwarm", "--range", "0,2", "--view", "oblique"]),
    ("volume: extinction bump around 1.0", ["--volume"]),
    ("mixed: translucent isosurface, slice, volume", ["--mixed"]),
    ("128 small spheres (K = 4, s = 0.25), inside view", ["--K", "4", "--s", "0.25", "--view", "inside"]),
]


def draw_gallery(app):
    """What vismo draws, rendered by apps/synthetic_spheres at a modest size."""
    size = ["--P", "2", "--n", "120", "--width", "640", "--height", "320"]
    with tempfile.TemporaryDirectory() as tmp:
        pictures = []
        for i, (title, args) in enumerate(GALLERY):
            out = os.path.join(tmp, f"{i}.png")
            subprocess.run([app, *size, *args, "--out", out], check=True, stdout=subprocess.DEVNULL)
            pictures.append((title, mpimg.imread(out)))
        fig, axes = plt.subplots(3, 2, figsize=(10.5, 8.4))
        for ax, (title, picture) in zip(axes.flat, pictures):
            ax.imshow(picture)
            ax.set_title(title, fontsize=10)
            ax.axis("off")
        fig.suptitle("Rendered by apps/synthetic_spheres (P = 2, n = 120, 640x320)", fontsize=11)
        fig.tight_layout()
        save(fig, "gallery.png")


def draw_ghost_layers(app):
    """Two subdomains owning disjoint nodes with one ghost layer, rendered with the second layer
    fetched from the neighbour and without it, each against the same subdomains with two layers."""
    size = ["--n", "64", "--K", "2", "--s", "1.5", "--width", "640", "--height", "320", "--ownership", "disjoint"]
    runs = {"two": ["--ghost", "2"], "on": ["--ghost", "1", "--fetch-ghosts", "on"],
            "off": ["--ghost", "1", "--fetch-ghosts", "off"]}
    with tempfile.TemporaryDirectory() as tmp:
        pictures = {}
        for name, args in runs.items():
            out = os.path.join(tmp, f"{name}.png")
            subprocess.run([app, *size, *args, "--out", out], check=True, stdout=subprocess.DEVNULL)
            pictures[name] = mpimg.imread(out)[:, :, :3]
    fig, axes = plt.subplots(2, 2, figsize=(10.5, 5.6))
    for column, name, title in ((0, "off", "one ghost layer, fetching off"),
                                (1, "on", "one ghost layer, the second fetched (default)")):
        difference = abs(pictures[name] - pictures["two"]).max(axis=2)
        axes[0, column].imshow(pictures[name])
        axes[0, column].set_title(title, fontsize=10)
        axes[1, column].imshow(difference, cmap="magma", vmin=0, vmax=32 / 255)
        changed = int((difference > 0).sum())
        axes[1, column].set_title(f"difference from two ghost layers (0 to 32/255): {changed} pixels", fontsize=10)
        for row in (0, 1):
            axes[row, column].axis("off")
    fig.suptitle("synthetic_spheres --n 64 --K 2 --s 1.5 --ownership disjoint: the spheres cut by the rank face "
                 "at x = 1", fontsize=11)
    fig.tight_layout()
    save(fig, "ghost_layers.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--app", help="the synthetic_spheres binary for the gallery")
    parser.add_argument("--only", nargs="*", help="figures to draw (default: all)")
    args = parser.parse_args()
    figures = {"pipeline": draw_pipeline, "ray_batch": draw_ray_batch, "table1": draw_table1,
               "pareto": draw_pareto, "gallery": lambda: draw_gallery(find_app(args.app)),
               "ghost_layers": lambda: draw_ghost_layers(find_app(args.app))}
    os.makedirs(IMAGES, exist_ok=True)
    for name in args.only or figures:
        if name not in figures:
            sys.exit(f"make_figures: unknown figure {name}; one of {', '.join(figures)}")
        figures[name]()


if __name__ == "__main__":
    main()
