"""Benchmark reports on disk: a Markdown table and a CSV of every run, each written atomically."""

from __future__ import annotations

import csv
import io
import os
import sys
import tempfile
from pathlib import Path


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_report(out: str | Path, stem: str, table: str, rows: list[dict]) -> tuple[Path, Path]:
    """Write ``<out>/<stem>.md`` and ``<out>/<stem>_runs.csv``; an interrupted run leaves the old files whole."""
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
    md, runs = outdir / f"{stem}.md", outdir / f"{stem}_runs.csv"
    _write_atomic(md, table + "\n")
    _write_atomic(runs, buf.getvalue())
    print(f"wrote {md} and {runs}", file=sys.stderr)
    return md, runs
