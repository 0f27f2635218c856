"""Put a full run's report into the READMEs (``run.py --readme``).

``benchmarks/README.md`` gets the whole report under its ``## Latest results`` heading
(everything after it is replaced). The project's ``README.md`` gets a summary: the
machine, the aiobt-versus-peers table and the targets table, between its
``## Benchmarks`` and ``## Development`` headings.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["update_readmes"]

_LATEST = "## Latest results"
_SECTION, _NEXT = "## Benchmarks", "## Development"


def _table(lines: list[str], heading: str) -> str:
    """The first markdown table at or after the line starting with *heading*."""
    start = next(number for number, line in enumerate(lines) if line.startswith(heading))
    rows: list[str] = []
    for line in lines[start:]:
        if line.startswith("|"):
            rows.append(line)
        elif rows:
            break
    return "\n".join(rows)


def update_readmes(report: str, command: str, repository: Path) -> list[Path]:
    """Write *report* (what ``run.py`` wrote to ``results.md``) into both READMEs.

    Returns the files written.
    """
    body = report.split("\n", 1)[1].lstrip("\n")  # without its "Command:" line
    lines = body.splitlines()
    bench = repository / "benchmarks" / "README.md"
    text = bench.read_text(encoding="utf-8")
    head = text[: text.index(_LATEST)]
    bench.write_text(
        f"{head}{_LATEST}\n\nThis is the full run in `results.md`, on the current `src/`. "
        f"It was made with:\n\n```\n{command}\n```\n\n{body}",
        encoding="utf-8",
    )
    machine = next(line for line in lines if line.startswith("Python "))
    summary = f"""{_SECTION}

The latest full run (`benchmarks/results.md`), made with:

```
{command}
```

{machine}

aiobt's throughput over each peer's on the workloads of
[benchmarks/README.md](benchmarks/README.md) (above 1: aiobt is faster):

{_table(lines, "| aiobt vs")}

The speed targets:

{_table(lines, "### Targets")}

[benchmarks/README.md](benchmarks/README.md) has the whole table (floors, every
figure, (e) at each N); [benchmarks/PROFILE.md](benchmarks/PROFILE.md) says where the
time goes, what was changed for it, and why the missed targets are missed.

"""
    readme = repository / "README.md"
    text = readme.read_text(encoding="utf-8")
    start, end = text.index(_SECTION), text.index(_NEXT)
    readme.write_text(text[:start] + summary + text[end:], encoding="utf-8")
    return [bench, readme]
