#!/usr/bin/env python3
"""mypy with a baseline that only shrinks.

mypy runs strict on the whole package (``[tool.mypy]`` in pyproject.toml). The packages
listed under ``strict`` in ``.ci/mypy-baseline.toml`` must have no error at all; every other
module may have at most the number of errors recorded for it under ``[errors]``. A module
that has fewer errors than its entry fails too, so the record never keeps slack that would
let errors back in: lower it with ``--update``.

Usage (from the repository root)::

    python .ci/mypy_baseline.py            # check (what CI runs)
    python .ci/mypy_baseline.py --update   # lower the record to today's counts
    python .ci/mypy_baseline.py --update --allow-growth   # after a merge that moves modules

``--update`` refuses to raise any count unless ``--allow-growth`` is given (meant for
modules split or renamed, where errors move between entries; say so in the commit).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tomllib
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BASELINE = ROOT / ".ci" / "mypy-baseline.toml"

# "path/to/module.py:12: error: message  [code]" (column numbers optional)
_ERROR = re.compile(r"^(?P<path>[^:\s][^:]*\.pyi?):(?:\d+:){0,2} error: ")
_SUMMARY = re.compile(r"^Found (?P<n>\d+) errors? in \d+ files?")


@dataclass(frozen=True)
class Baseline:
    """The policy (strict packages) and the record (errors per module)."""

    strict: tuple[str, ...]
    errors: Mapping[str, int]
    strict_modules: tuple[str, ...] = ()

    def is_strict(self, module: str) -> bool:
        """Whether ``module`` is a strict module or inside a strict package."""
        return module in self.strict_modules or in_strict(module, self.strict)


def module_name(path: str) -> str:
    """``eomgen/linear/mck.py`` -> ``eomgen.linear.mck`` (a package is its ``__init__``)."""
    parts = list(Path(path.replace("\\", "/")).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def count_errors(output: str) -> Counter[str]:
    """Errors per module in mypy's output; raise if the total disagrees with its summary."""
    counts: Counter[str] = Counter()
    summary = None
    for line in output.splitlines():
        if m := _ERROR.match(line):
            counts[module_name(m["path"])] += 1
        elif m := _SUMMARY.match(line):
            summary = int(m["n"])
    total = sum(counts.values())
    if summary is not None and summary != total:
        msg = f"read {total} errors in mypy's output but its summary says {summary}"
        raise RuntimeError(msg)
    return counts


def in_strict(module: str, strict: Iterable[str]) -> bool:
    """Whether ``module`` is one of the strict packages or inside one."""
    return any(module == p or module.startswith(p + ".") for p in strict)


def problems(counts: Mapping[str, int], baseline: Baseline) -> list[str]:
    """What fails the check: errors in strict packages, counts above or below the record."""
    out = []
    for module in sorted(set(counts) | set(baseline.errors)):
        n, allowed = counts.get(module, 0), baseline.errors.get(module, 0)
        if baseline.is_strict(module):
            if n:
                out.append(f"{module}: {n} type error(s) in a strict package (none allowed)")
            if module in baseline.errors:
                out.append(f"{module}: is strict but has a baseline entry; delete the entry")
        elif n > allowed:
            out.append(f"{module}: {n} type error(s), the baseline allows {allowed}")
        elif n < allowed:
            out.append(
                f"{module}: {n} type error(s), fewer than the baseline's {allowed}: "
                "lower it with `python .ci/mypy_baseline.py --update`"
            )
    return out


def read_baseline(path: Path = BASELINE) -> Baseline:
    """Read ``.ci/mypy-baseline.toml``."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    return Baseline(
        tuple(data["strict"]), dict(data.get("errors", {})), tuple(data.get("strict_modules", ()))
    )


def write_baseline(baseline: Baseline, path: Path = BASELINE) -> None:
    """Write the record back, keeping the header comment and the strict list."""
    text = path.read_text(encoding="utf-8")
    head = text.split("[errors]", 1)[0].rstrip() + "\n\n[errors]\n"
    rows = "".join(f'"{m}" = {n}\n' for m, n in sorted(baseline.errors.items()) if n)
    path.write_text(head + rows, encoding="utf-8")


def run_mypy(targets: Sequence[str] = (), cwd: Path = ROOT) -> str:
    """Run mypy with the project's configuration; its report (stdout)."""
    cmd = [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml")]
    done = subprocess.run([*cmd, *targets], cwd=cwd, capture_output=True, text=True, check=False)
    # exit 0: clean, 1: type errors, 2: mypy could not run (bad config, crash)
    if done.returncode not in (0, 1) or (done.returncode == 1 and not count_errors(done.stdout)):
        msg = f"mypy failed to run (exit {done.returncode}):\n{done.stdout}{done.stderr}"
        raise RuntimeError(msg)
    return done.stdout


def main(argv: Sequence[str] | None = None) -> int:
    """Check (or ``--update``) the baseline; 0 when it holds."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--update", action="store_true", help="lower the record to today")
    parser.add_argument(
        "--allow-growth", action="store_true", help="with --update: also raise counts"
    )
    args = parser.parse_args(argv)

    baseline = read_baseline()
    report = run_mypy()
    counts = count_errors(report)
    found = problems(counts, baseline)
    if args.update:
        strict_errors = [p for p in found if "strict package" in p]
        grown = [p for p in found if "the baseline allows" in p]
        if strict_errors or (grown and not args.allow_growth):
            print("not updated:", *strict_errors, *grown, sep="\n  ")
            return 1
        kept = {m: n for m, n in counts.items() if not baseline.is_strict(m)}
        write_baseline(Baseline(baseline.strict, kept, baseline.strict_modules))
        print(f"baseline: {sum(kept.values())} errors in {len(kept)} modules")
        return 0
    if found:
        failing = {p.split(":", 1)[0] for p in found if "lower it with" not in p}
        for line in report.splitlines():  # mypy's own words for the modules that fail
            m = _ERROR.match(line) or re.match(r"^(?P<path>[^:\s][^:]*\.pyi?):\d+: note: ", line)
            if m and module_name(m["path"]) in failing:
                print(line)
        print("mypy baseline check failed:", *found, sep="\n  ")
        return 1
    total = sum(counts.values())
    print(f"mypy: strict packages clean; {total} baselined errors in {len(counts)} modules")
    return 0


if __name__ == "__main__":
    sys.exit(main())
