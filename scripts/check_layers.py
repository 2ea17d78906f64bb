#!/usr/bin/python3
"""Fails (exit 1) when a source or header includes a header of a higher layer.

Layers, lowest first: core, io, contact, driveline, models, solver, analysis, apps. The map from files
to layers is LAYERS below (first matching prefix wins); docs/architecture.md shows the same table.
Run by the build (target `check_layers`, part of ALL), so a wrong-way include fails the build.
Usage: check_layers.py SOURCE_DIR [STAMP_FILE]
"""
import os
import re
import sys

ORDER = ["core", "io", "contact", "driveline", "models", "solver", "analysis", "apps"]
# (path prefix relative to the repository, layer); headers under include/trackdyn/, sources under src/.
LAYERS = [
    ("trackdyn/sim/model.hpp", "core"), ("src/sim/model.cpp", "core"),
    ("trackdyn/sim/", "solver"), ("src/sim/", "solver"),
    ("trackdyn/core/", "core"), ("src/core/", "core"),
    ("trackdyn/io/", "io"), ("src/io/", "io"),
    ("trackdyn/contact/", "contact"), ("src/contact/", "contact"),
    ("trackdyn/driveline/", "driveline"), ("src/driveline/", "driveline"),
    ("trackdyn/dynamics/planar_vehicle", "models"), ("src/dynamics/planar_vehicle", "models"),
    ("trackdyn/dynamics/planar_model", "models"), ("src/dynamics/planar_model", "models"),
    ("trackdyn/steady/", "models"), ("src/steady/", "models"),
    ("src/soft/ride_scenario", "analysis"), ("trackdyn/soft/ride_scenario", "analysis"),
    ("trackdyn/soft/", "models"), ("src/soft/", "models"),
    ("trackdyn/dynamics/", "analysis"), ("src/dynamics/", "analysis"),
    ("trackdyn/analysis/", "analysis"), ("src/analysis/", "analysis"),
    ("apps/", "apps"), ("python/", "apps"),
]


def layer_of(path):
    for prefix, layer in LAYERS:
        if path.startswith(prefix) or ("/" + prefix) in ("/" + path):
            return layer
    return None


def main():
    root = sys.argv[1]
    bad = []
    inc = re.compile(r'^\s*#\s*include\s+"(trackdyn/[^"]+)"')
    for top in ("include", "src", "apps", "python"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in files:
                if not name.endswith((".hpp", ".cpp")):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, root)
                key = rel[len("include/"):] if rel.startswith("include/") else rel
                own = layer_of(key)
                if own is None:
                    bad.append(f"{rel}: not in any layer (add it to scripts/check_layers.py)")
                    continue
                with open(full, encoding="utf-8") as f:
                    for lineno, line in enumerate(f, 1):
                        m = inc.match(line)
                        if not m:
                            continue
                        dep = layer_of(m.group(1))
                        if dep is None:
                            bad.append(f"{rel}:{lineno}: {m.group(1)} is not in any layer")
                        elif ORDER.index(dep) > ORDER.index(own):
                            bad.append(f"{rel}:{lineno}: {own} layer includes {m.group(1)} of the higher {dep} layer")
    if bad:
        print("layer check failed:\n  " + "\n  ".join(bad), file=sys.stderr)
        return 1
    if len(sys.argv) > 2:
        with open(sys.argv[2], "w") as f:
            f.write("ok\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
