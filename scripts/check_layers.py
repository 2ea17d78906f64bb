#!/usr/bin/python3
"""Fails (exit 1) when a source or header includes a header of a higher layer.

Layers, lowest first: ORDER below; a file's folder is its layer (docs/architecture.md shows the same table).
Run by the build (target `check_layers`, part of ALL), so a wrong-way include fails the build.
Usage: check_layers.py SOURCE_DIR [STAMP_FILE]
"""
import os
import re
import sys

ORDER = ["core", "io", "solver", "terrain", "contact", "driveline", "models", "scenarios", "analysis", "apps"]
# A file's layer is its folder: include/trackdyn/<layer>/... and src/<layer>/... (models/planar, models/ride
# and models/steady are all the models layer); apps/, capi/ (the C interface) and python/ are the apps layer.
# No per-file exceptions.
LIBRARY_LAYERS = ORDER[:-1]
# A model reads no file itself: terrain, contact and model code get plain values from scenarios/.
NO_FILE_READING = {"terrain", "contact", "models"}
FILE_READERS = re.compile(r'^\s*#\s*include\s+[<"](fstream|cstdio|trackdyn/io/yaml\.hpp|trackdyn/io/files\.hpp)[>"]')


def layer_of(path):
    """path: 'trackdyn/<layer>/...' (a header as included), 'src/<layer>/...', 'apps/...', 'capi/...' or 'python/...'."""
    parts = path.split("/")
    if parts[0] in ("apps", "capi", "python"):
        return "apps"
    if parts[0] == "trackdyn" and len(parts) == 2 and parts[1].endswith(".h"):
        return "apps"  # include/trackdyn/trackdyn.h: the C interface, on top of everything
    if parts[0] in ("trackdyn", "src") and len(parts) > 2 and parts[1] in LIBRARY_LAYERS:
        return parts[1]
    return None


def main():
    root = sys.argv[1]
    bad = []
    inc = re.compile(r'^\s*#\s*include\s+"(trackdyn/[^"]+)"')
    for top in ("include", "src", "apps", "capi", "python"):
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
                        if own in NO_FILE_READING and FILE_READERS.match(line):
                            bad.append(f"{rel}:{lineno}: the {own} layer reads no file (do it in scenarios/)")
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
