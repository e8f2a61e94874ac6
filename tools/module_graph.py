#!/usr/bin/python3
"""The module dependency picture of millsim, generated from the code's #include lines.

Usage (from the repository root):
  /usr/bin/python3 tools/module_graph.py [--out docs/architecture/modules.png] [--no-plot]

Reads every #include of src/millsim/<module>/ and app/ and counts, for each pair of modules, the
files of the first that include a header of the second ("millsim/<module>/...", a relative path
into another module, or "app/..."). Prints the edge list, one "from -> to (files)" per line, and
draws the modules in layers with matplotlib (no graphviz): a module sits one layer above the
highest module it includes, so the arrows point down, from user to used; modules that include
each other share a layer and their arrows are red. An include that breaks the module rule of
docs/architecture.md sec. 1 (checked by tests/architecture/module_rule.sh) is drawn red as well.
Regenerate the committed picture after a change of the module structure.
"""

import argparse
import os
import re
import sys
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIB = os.path.join(ROOT, "src", "millsim")
APP = os.path.join(ROOT, "app")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
SOURCE_SUFFIXES = (".hpp", ".cpp", ".h")

# docs/architecture.md sec. 1: what each module must not include.
FORBIDDEN = {
    "dem": {"sph", "fem", "sim", "coupling", "app"},
    "sph": {"dem", "fem", "sim", "coupling", "app"},
    "fem": {"dem", "sph", "sim", "coupling", "app"},
    "analysis": {"sim", "coupling", "app"},
    "io": {"sim", "coupling", "app"},
}

# Box colours by role.
ROLE_COLOURS = {
    "app": "#f4cccc",
    "study": "#f4cccc",
    "sim": "#fce5cd",
    "coupling": "#fff2cc",
    "dem": "#d9ead3",
    "sph": "#d9ead3",
    "fem": "#d9ead3",
    "analysis": "#cfe2f3",
    "io": "#cfe2f3",
}
BASE_COLOUR = "#eeeeee"  # core, config, geometry, spatial, parallel


def module_of_path(path):
    """The module (folder under src/millsim, or "app") that a resolved file path belongs to."""
    path = os.path.normpath(path)
    if path.startswith(LIB + os.sep):
        parts = os.path.relpath(path, LIB).split(os.sep)
        return parts[0] if len(parts) > 1 else None
    if path.startswith(APP + os.sep):
        return "app"
    return None


def included_module(source, include):
    """The module an #include of `source` names, or None (a library, a file beside it)."""
    if include.startswith("./") or include.startswith("../") or "/../" in include:
        return module_of_path(os.path.join(os.path.dirname(source), include))
    parts = include.split("/")
    if parts[0] == "millsim" and len(parts) > 2:
        return parts[1]
    if parts[0] == "app" and len(parts) > 1:
        return "app"
    return None


def source_files():
    """(module, path) for every source file of src/millsim/<module>/ and app/."""
    for module in sorted(os.listdir(LIB)):
        top = os.path.join(LIB, module)
        if not os.path.isdir(top):
            continue
        for folder, _, names in os.walk(top):
            for name in sorted(names):
                if name.endswith(SOURCE_SUFFIXES):
                    yield module, os.path.join(folder, name)
    for folder, _, names in os.walk(APP):
        for name in sorted(names):
            if name.endswith(SOURCE_SUFFIXES):
                yield "app", os.path.join(folder, name)


def module_edges():
    """The modules, and {(from, to): number of files of `from` that include a header of `to`}."""
    modules = set()
    files_per_edge = defaultdict(set)
    for module, path in source_files():
        modules.add(module)
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = included_module(path, m.group(1))
                if target and target != module:
                    files_per_edge[(module, target)].add(path)
                    modules.add(target)
    return modules, {edge: len(files) for edge, files in files_per_edge.items()}


def strongly_connected(modules, edges):
    """Tarjan's algorithm: {module: component id}, modules that include each other share one."""
    succ = defaultdict(list)
    for a, b in edges:
        succ[a].append(b)
    index, low, on_stack, stack, comp = {}, {}, set(), [], {}
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(succ[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp[w] = v
                if w == v:
                    break

    for v in sorted(modules):
        if v not in index:
            visit(v)
    return comp


def layers(modules, edges, comp):
    """{module: layer}: 0 for a module that includes no other, else one above what it includes."""
    deps = defaultdict(set)
    for a, b in edges:
        if comp[a] != comp[b]:
            deps[comp[a]].add(comp[b])
    memo = {}

    def layer(c):
        if c not in memo:
            memo[c] = 1 + max((layer(d) for d in deps[c]), default=-1)
        return memo[c]

    return {m: layer(comp[m]) for m in modules}


def breaks_rule(a, b):
    return b in FORBIDDEN.get(a, set())


def draw(modules, edges, comp, out_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch
    import numpy as np

    level = layers(modules, edges, comp)
    rows = defaultdict(list)
    for m in sorted(modules):
        rows[level[m]].append(m)
    # Order each layer by the mean position of what its modules include (fewer crossings),
    # from the bottom layer up.
    x = {}
    for lv in sorted(rows):
        def key(m):
            below = [x[b] for (a, b) in edges if a == m and b in x]
            return (np.mean(below) if below else 0.0, m)

        row = sorted(rows[lv], key=key)
        for i, m in enumerate(row):
            x[m] = i - 0.5 * (len(row) - 1)
    box_w, box_h, dy = 0.8, 0.32, 1.0
    width = max(len(r) for r in rows.values())
    fig, ax = plt.subplots(figsize=(max(8.0, 1.6 * width), 1.3 * (max(rows) + 1) + 1.0))
    pos = {m: (x[m] * 1.4, level[m] * dy) for m in modules}
    for (a, b), n in sorted(edges.items()):
        red = comp[a] == comp[b] or breaks_rule(a, b)
        (xa, ya), (xb, yb) = pos[a], pos[b]
        arrow = FancyArrowPatch(
            (xa, ya - box_h / 2), (xb, yb + box_h / 2),
            arrowstyle="-|>", mutation_scale=10,
            linewidth=0.6 + 0.5 * np.log2(n),
            color="#c00000" if red else "#555555", alpha=0.9 if red else 0.55,
            connectionstyle="arc3,rad=0.08", shrinkA=2, shrinkB=2, zorder=1)
        ax.add_patch(arrow)
    for m, (px, py) in pos.items():
        ax.add_patch(FancyBboxPatch(
            (px - box_w / 2, py - box_h / 2), box_w, box_h,
            boxstyle="round,pad=0.02", facecolor=ROLE_COLOURS.get(m, BASE_COLOUR),
            edgecolor="#333333", linewidth=0.8, zorder=2))
        ax.text(px, py, m + ("/" if m != "app" else "/ (CLI)"), ha="center", va="center",
                fontsize=9, zorder=3)
    xs = [p[0] for p in pos.values()]
    ax.set_xlim(min(xs) - 1.0, max(xs) + 1.0)
    ax.set_ylim(-0.6, max(rows) * dy + 0.6)
    ax.axis("off")
    ax.set_title("millsim modules: an arrow from the module that includes to the one included\n"
                 "(line width ~ log2 of the files; red: a cycle or a break of the module rule)",
                 fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out_path)), exist_ok=True)
    # No date in the file, so that the same code gives the same picture.
    fig.savefig(out_path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "architecture", "modules.png"))
    parser.add_argument("--no-plot", action="store_true", help="print the edge list only")
    args = parser.parse_args()
    modules, edges = module_edges()
    comp = strongly_connected(modules, edges)
    for (a, b), n in sorted(edges.items()):
        notes = []
        if comp[a] == comp[b]:
            notes.append("cycle")
        if breaks_rule(a, b):
            notes.append("breaks the module rule")
        print(f"{a} -> {b} ({n} file{'s' if n != 1 else ''})"
              + (f"  [{', '.join(notes)}]" if notes else ""))
    if not args.no_plot:
        draw(modules, edges, comp, args.out)
        print(f"wrote {os.path.relpath(args.out, os.getcwd())}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
