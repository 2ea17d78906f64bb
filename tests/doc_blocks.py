#!/usr/bin/env python3
"""Runs the code blocks of the user documentation, so that a doc cannot go stale (ctest: docs.code_blocks).

Usage: doc_blocks.py SOURCE_DIR BUILD_DIR [--list] [PAGE...]   (PAGE: e.g. docs/tutorial.md; default all)

Every fenced block of README.md, docs/tutorial.md, docs/python.md, docs/sweep.md and the model pages
whose language is sh, python or yaml is either run or carries an explicit marker on the line just
before its opening fence:

    <!-- doc-test: skip: why -->          not run (a synopsis, an install step, a slow benchmark)
    <!-- doc-test: exit=3 -->             sh: the block's last command is expected to end with this code
    <!-- doc-test: into=PATH -->          yaml: a fragment of the file PATH (under examples/), merged into
                                          a copy of it, which `trackdyn run` must then accept and run
    <!-- doc-test: study -->              yaml: a complete study file; `trackdyn sweep` must accept it

A yaml block without a marker is parsed only (it must be valid YAML). Blocks of other languages (C++,
CMake) are not counted.

An unlabelled block that follows an sh block (only blank lines between them) is that block's console
output as the reader sees it, and is checked against what the commands print on stdout: line by line,
from the first line of the output to its last, except that a line "..." stands for any number of lines
and "..." inside a line for any text (a time, a CPU figure). Lines are compared without their trailing
blanks. A listing that cannot be checked says so with `<!-- doc-test: listing: skip: why -->` before it.

The blocks of one page run in order in one scratch folder that holds a copy of examples/ and bench/,
with `trackdyn` and `build/trackdyn` the CLI under test: sh blocks with bash -e, python blocks in one
namespace per page (a later block may use what an earlier one defined), with the built package first
on the path. At the end a line "docs.code_blocks: N run, K skipped (...)" and "N passed, F failed".
"""
import contextlib
import io
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time
import traceback

import yaml

PAGES = ["README.md", "docs/tutorial.md", "docs/python.md", "docs/sweep.md", "docs/steady_state.md",
         "docs/track_module.md", "docs/transient.md", "docs/shear_cells.md", "docs/soft_soil.md", "docs/ride.md",
         "docs/driveline.md", "docs/cosimulation.md"]
LANGS = {"sh", "python", "yaml"}
FENCE = re.compile(r"^( *)```(\w*)\s*$")
MARK = re.compile(r"^\s*<!--\s*doc-test:\s*(.*?)\s*-->\s*$")


class Block:
    def __init__(self, page, line, lang, text, marker):
        self.page, self.line, self.lang, self.text, self.marker = page, line, lang, text, marker
        self.listing = None  # (line, text) of the console output shown after an sh block
        self.listing_skip = None

    @property
    def where(self):
        return f"{self.page}:{self.line}"

    def skip_reason(self):
        m = re.match(r"skip:\s*(.+)", self.marker or "")
        return m.group(1) if m else None


def blocks_of(page, text):
    lines = text.splitlines()
    out, i = [], 0
    after_sh = None  # the sh block just closed, while only blank lines follow it
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m or not m.group(2):
            if m:  # an unlabelled block: an output listing if it follows an sh block, else skipped
                start = i
                i += 1
                while i < len(lines) and not FENCE.match(lines[i]):
                    i += 1
                if after_sh is not None:
                    after_sh.listing = (start + 1, "\n".join(lines[start + 1:i]))
                    mm = MARK.match(lines[start - 1])
                    sm = re.match(r"listing:\s*skip:\s*(.+)", mm.group(1)) if mm else None
                    after_sh.listing_skip = sm.group(1) if sm else None
            elif lines[i].strip():
                after_sh = None
            i += 1
            if m:
                after_sh = None
            continue
        indent, lang = len(m.group(1)), m.group(2)
        start = i
        body = []
        i += 1
        while i < len(lines) and not FENCE.match(lines[i]):
            body.append(lines[i][indent:] if lines[i][:indent].strip() == "" else lines[i])
            i += 1
        i += 1
        if lang not in LANGS:
            continue
        marker = None
        if start > 0:
            mm = MARK.match(lines[start - 1])
            if mm:
                marker = mm.group(1)
        out.append(Block(page, start + 1, lang, "\n".join(body) + "\n", marker))
        after_sh = out[-1] if lang == "sh" else None
    return out


def listing_mismatch(listing, output):
    """None if `output` (stdout) is what `listing` shows ("..." lines: any lines; "..." in a line: any
    text), else a description of the first difference."""
    want = [x.rstrip() for x in listing.splitlines()]
    got = [x.rstrip() for x in output.splitlines()]

    def line_ok(pattern, line):
        if "..." not in pattern:
            return pattern == line
        return re.fullmatch(".*?".join(re.escape(part) for part in pattern.split("...")), line) is not None

    def match(w, g):  # does want[w:] match got[g:]? (memoised)
        key = (w, g)
        if key in memo:
            return memo[key]
        if w == len(want):
            r = g == len(got)
        elif want[w].strip() == "...":
            r = any(match(w + 1, k) for k in range(g, len(got) + 1))
        else:
            r = g < len(got) and line_ok(want[w], got[g]) and match(w + 1, g + 1)
        memo[key] = r
        return r

    memo = {}
    if match(0, 0):
        return None
    # The first listing line (other than "...") that has no match at or after the last matched line.
    g = 0
    for w, pattern in enumerate(want):
        if pattern.strip() == "...":
            continue
        k = next((k for k in range(g, len(got)) if line_ok(pattern, got[k])), None)
        if k is None:
            return f"listing line {w + 1} {pattern!r} is not in the output (in this order)"
        g = k + 1
    return "the listing's lines are in the output, but not as it shows them (lines left out without a '...' line)"


def deep_merge(base, frag):
    for k, v in frag.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            deep_merge(base[k], v)
        else:
            base[k] = v
    return base


class Runner:
    def __init__(self, source, build):
        self.source, self.build = pathlib.Path(source).resolve(), pathlib.Path(build).resolve()
        self.cli = self.build / "trackdyn"
        self.env = dict(os.environ)
        self.env["PYTHONPATH"] = str(self.build / "python") + os.pathsep + self.env.get("PYTHONPATH", "")
        self.env["TRACKDYN_PYTHONPATH"] = str(self.build / "python")
        self.env["MPLBACKEND"] = "Agg"
        sys.path.insert(0, str(self.build / "python"))

    def scratch(self):
        d = pathlib.Path(tempfile.mkdtemp(prefix="trackdyn_docs_"))
        shutil.copytree(self.source / "examples", d / "examples")
        shutil.copytree(self.source / "bench", d / "bench", ignore=shutil.ignore_patterns("*.cpp", "CMakeLists.txt"))
        (d / "build").mkdir()
        (d / "build" / "trackdyn").symlink_to(self.cli)
        (d / "build" / "python").symlink_to(self.build / "python")
        (d / "bin").mkdir()
        (d / "bin" / "trackdyn").symlink_to(self.cli)
        return d

    def run_sh(self, b, cwd):
        env = dict(self.env)
        env["PATH"] = str(cwd / "bin") + os.pathsep + env["PATH"]
        expected = 0
        m = re.match(r"exit=(\d+)", b.marker or "")
        if m:
            expected = int(m.group(1))
        # Every command but the last must succeed; the last ends with the expected code.
        script = "set -e -o pipefail\n" + b.text if expected == 0 else b.text
        p = subprocess.run(["bash", "-c", script], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
        if p.returncode != expected:
            raise AssertionError(f"exit {p.returncode}, expected {expected}\n--- stdout\n{p.stdout[-3000:]}"
                                 f"\n--- stderr\n{p.stderr[-3000:]}")
        if b.listing and not b.listing_skip:
            why = listing_mismatch(b.listing[1], p.stdout)
            if why:
                raise AssertionError(f"the output listing at {b.page}:{b.listing[0]} is not what the block prints: "
                                     f"{why}\n--- listing\n{b.listing[1]}\n--- stdout\n{p.stdout[-3000:]}")

    def run_python(self, b, cwd, namespace):
        code = compile(b.text, f"{b.where} (python block)", "exec")
        old = os.getcwd()
        os.chdir(cwd)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                exec(code, namespace)  # noqa: S102: the docs' own code
        finally:
            os.chdir(old)

    def run_yaml(self, b, cwd):
        doc = yaml.safe_load(b.text)
        m = re.match(r"into=(\S+)", b.marker or "")
        if m:
            target = cwd / m.group(1)
            base = yaml.safe_load(target.read_text())
            merged = deep_merge(base, doc)
            out = target.with_name("doc_test_" + target.name)
            out.write_text(yaml.safe_dump(merged, sort_keys=False))
            p = subprocess.run([str(self.cli), "run", str(out), "-q", "--set", "duration_s=0.5"], cwd=cwd,
                               env=self.env, capture_output=True, text=True, timeout=120)
            if p.returncode != 0:
                raise AssertionError(f"trackdyn run of {m.group(1)} with the block merged: exit {p.returncode}\n{p.stderr}")
        elif (b.marker or "") == "study":
            out = cwd / "examples" / "studies" / "doc_test_study.yaml"
            out.write_text(b.text)
            p = subprocess.run([str(self.cli), "sweep", str(out), "-q", "--set", "duration_s=0.5"], cwd=cwd, env=self.env,
                               capture_output=True, text=True, timeout=120)
            if p.returncode != 0:
                raise AssertionError(f"trackdyn sweep of the block: exit {p.returncode}\n{p.stderr}")
        elif not isinstance(doc, (dict, list)):
            raise AssertionError("not a YAML mapping or list")


def main(argv):
    source, build = argv[1], argv[2]
    listing = "--list" in argv
    only = [a for a in argv[3:] if not a.startswith("--")]
    runner = Runner(source, build)
    passed, failed, skipped, failures = 0, 0, [], []
    listings_checked, listings_skipped = [], []
    counts = {}
    t0 = time.time()
    for page in only or PAGES:
        path = pathlib.Path(source) / page
        blocks = blocks_of(page, path.read_text())
        if not blocks:
            continue
        cwd = runner.scratch()
        namespace = {"__name__": "__doc__"}
        try:
            for b in blocks:
                if b.skip_reason():
                    skipped.append(b)
                    if listing:
                        print(f"skip {b.where} {b.lang}: {b.skip_reason()}")
                    continue
                if listing:
                    print(f"run  {b.where} {b.lang} {b.marker or ''}")
                    continue
                t = time.time()
                try:
                    getattr(runner, "run_" + b.lang)(b, cwd, namespace) if b.lang == "python" else \
                        getattr(runner, "run_" + b.lang)(b, cwd)
                    passed += 1
                    counts[b.lang] = counts.get(b.lang, 0) + 1
                    if b.listing:
                        (listings_skipped if b.listing_skip else listings_checked).append(b)
                    print(f"ok   {b.where} {b.lang} ({time.time() - t:.1f} s)")
                except Exception as e:  # noqa: BLE001: every failure is reported with its block
                    failed += 1
                    detail = traceback.format_exc() if not isinstance(e, AssertionError) else str(e)
                    failures.append((b, detail))
                    print(f"FAIL {b.where} {b.lang}:\n{detail}")
        finally:
            shutil.rmtree(cwd, ignore_errors=True)
    if listing:
        return 0
    by_lang = ", ".join(f"{n} {lang}" for lang, n in sorted(counts.items()))
    print(f"docs.code_blocks: {passed + failed} run ({by_lang}), {len(skipped)} skipped with a marker, "
          f"{time.time() - t0:.1f} s")
    for b in skipped:
        print(f"  skipped {b.where} ({b.lang}): {b.skip_reason()}")
    print(f"output listings: {len(listings_checked)} checked against the real output, {len(listings_skipped)} skipped"
          " with a marker")
    for b in listings_skipped:
        print(f"  skipped listing {b.page}:{b.listing[0]}: {b.listing_skip}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
