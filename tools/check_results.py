#!/usr/bin/env python3
"""Fails when results/ holds a file that no script in scripts/ names as an output (issue 39):
results/ is only what the scripts regenerate; the record of what was tried is docs/experiments/.

A script names its outputs in comment lines of the form

    # writes: results/baselines.{md,csv,json} results/all_windows.md

(whitespace-separated paths under results/, with shell-style braces and *, ?, [...] globs; a
path ending in / names a folder and everything in it). Each name's literal start, up to the
first brace, glob, dot or slash, must also appear in the script's commands, so that a declaration
cannot outlive the command that writes the file.

Usage: check_results.py [REPO_ROOT]"""
import fnmatch
import pathlib
import re
import sys

DECLARATION = re.compile(r"^\s*#\s*writes:\s*(.+)$")


def expand(pattern: str) -> list[str]:
    """Shell brace expansion: a{b,c}d -> abd acd, nested and with empty alternatives."""
    start = pattern.find("{")
    if start < 0:
        return [pattern]
    depth = 0
    for end in range(start, len(pattern)):
        if pattern[end] == "{":
            depth += 1
        elif pattern[end] == "}":
            depth -= 1
            if depth == 0:
                break
    else:
        raise ValueError(f"unbalanced braces in {pattern!r}")
    alternatives, depth, last = [], 0, start + 1
    for i in range(start + 1, end):
        if pattern[i] == "{":
            depth += 1
        elif pattern[i] == "}":
            depth -= 1
        elif pattern[i] == "," and depth == 0:
            alternatives.append(pattern[last:i])
            last = i + 1
    alternatives.append(pattern[last:end])
    head, tail = pattern[:start], pattern[end + 1:]
    return [x for a in alternatives for x in expand(head + a + tail)]


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    results = root / "results"
    errors = []
    patterns = []  # (pattern relative to results/, the script naming it)
    for script in sorted((root / "scripts").glob("*.sh")):
        lines = script.read_text().splitlines()
        code = "\n".join(line for line in lines if not line.lstrip().startswith("#"))
        for number, line in enumerate(lines, 1):
            m = DECLARATION.match(line)
            if not m:
                continue
            where = f"{script.relative_to(root)}:{number}"
            for name in m.group(1).split():
                if not name.startswith("results/"):
                    errors.append(f"{where}: '{name}' is not under results/")
                    continue
                stem = re.split(r"[{*?\[./]", name[len("results/"):], maxsplit=1)[0]
                if not stem:
                    errors.append(f"{where}: '{name}' needs a literal name before its first "
                                  "brace or glob")
                elif stem not in code:
                    errors.append(f"{where}: '{name}' is declared, but '{stem}' appears in none of "
                                  f"{script.name}'s commands")
                try:
                    patterns += [(p[len("results/"):], where) for p in expand(name)]
                except ValueError as e:
                    errors.append(f"{where}: {e}")
    if not patterns:
        errors.append("no script in scripts/ declares an output (# writes: results/...)")

    def named(rel: str, is_dir: bool) -> bool:
        for p, _ in patterns:
            if p.endswith("/"):
                if rel == p.rstrip("/") or rel.startswith(p):
                    return True
            elif fnmatch.fnmatchcase(rel, p):
                return True
            elif is_dir and p.startswith(rel + "/"):
                return True  # a folder that holds declared files
        return False

    if results.is_dir():
        for path in sorted(results.rglob("*")):
            rel = path.relative_to(results).as_posix()
            if not named(rel, path.is_dir()):
                errors.append(
                    f"results/{rel}: no script in scripts/ names it as an output (a '# writes: "
                    "results/...' line); make it from a script, or move the record to "
                    "docs/experiments/ with git mv")
    for e in errors:
        print(f"check_results: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
