"""The benchmark runs: ``benchmarks/run.py --quick`` works end to end.

This checks that the benchmark works (exit status, every table row, the results
files), not how fast anything is: timing goals are the benchmark's own business.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
RUN = ROOT / "benchmarks" / "run.py"

WORKLOAD_ROWS = ("| (a) wide |", "| (b) deep |", "| (c) fallback |", "| (d) reactive |")
OTHER_ROWS = (
    "| idle cost |",
    "| wake-up latency",
    "| XML load, 1,000 nodes",
    "| script `x := x + 1` |",
    "| 1,000 `await obj.tick()` in one task |",
)


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, Path]:
    """Run the quick benchmark once; its standard output and its JSON file."""
    out = tmp_path_factory.mktemp("bench") / "results.json"
    finished = subprocess.run(
        [sys.executable, str(RUN), "--quick", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert finished.returncode == 0, finished.stderr[-3000:]
    return finished.stdout, out


@pytest.mark.timeout(300)
def test_quick_run_prints_every_row(quick_run: tuple[str, Path]) -> None:
    stdout, _ = quick_run
    for row in WORKLOAD_ROWS + OTHER_ROWS:
        assert row in stdout, row
    assert "Peers found:" in stdout
    assert "Not found:" in stdout
    assert "Python 3." in stdout
    assert "| 200 | anyio.sleep | aiobt trees |" in stdout


@pytest.mark.timeout(300)
def test_quick_run_writes_results(quick_run: tuple[str, Path]) -> None:
    stdout, out = quick_run
    results = json.loads(out.read_text(encoding="utf-8"))
    assert results["quick"] is True
    for key in ("call", "await", "sleep0", "checkpoint"):
        assert results["floors"][key]["per_second"] > 0
    for variant in ("python", "builtin"):
        assert set(results["throughput"]["aiobt"][variant]) == {"a", "b", "c", "d"}
    installed = [name for name, version in results["peers"].items() if version]
    assert set(results["throughput"]) == {"aiobt", *installed}
    rows = {(row["variant"], row["n"], row["sleep"]): row for row in results["concurrency"]}
    for variant in ("asyncio", "anyio", "aiobt"):
        for sleep in ("anyio", "asyncio"):
            assert rows[(variant, 200, sleep)]["completed"] == 200
    assert results["idle"]["root_ticks"] >= 2
    assert results["latency"]["samples"] == 200
    assert results["xml"]["nodes"] == 1_000
    assert {target["key"] for target in results["targets"]} >= {"a", "e_cpu", "xml"}
    assert out.with_suffix(".md").read_text(encoding="utf-8") == stdout.rstrip("\n") + "\n"


def test_the_readmes_take_a_report(tmp_path: Path) -> None:
    """``run.py --readme``: the whole report into benchmarks/README.md, a summary into
    README.md; the rest of both files is kept."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from _readme import update_readmes
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    (tmp_path / "benchmarks").mkdir()
    (tmp_path / "benchmarks" / "README.md").write_text(
        "# Benchmarks\n\nintro\n\n## Latest results\n\nold table\n", encoding="utf-8"
    )
    (tmp_path / "README.md").write_text(
        "# aiobt\n\n## Benchmarks\n\nold\n\n## Development\n\nkept\n", encoding="utf-8"
    )
    report = (ROOT / "benchmarks" / "results.md").read_text(encoding="utf-8")
    command = "uv run --group bench python benchmarks/run.py"
    written = update_readmes(report, command, tmp_path)
    assert written == [tmp_path / "benchmarks" / "README.md", tmp_path / "README.md"]
    bench = written[0].read_text(encoding="utf-8")
    assert bench.startswith("# Benchmarks\n\nintro\n\n## Latest results\n")
    assert "old table" not in bench
    assert f"```\n{command}\n```" in bench
    assert "### Targets" in bench
    readme = written[1].read_text(encoding="utf-8")
    assert readme.startswith("# aiobt\n\n## Benchmarks\n")
    assert readme.endswith("## Development\n\nkept\n")
    assert "\nold\n" not in readme
    assert "| aiobt vs |" in readme
    assert "| target | measured | met |" in readme
    assert "Python 3." in readme


def test_readme_is_refused_for_a_quick_run() -> None:
    finished = subprocess.run(
        [sys.executable, str(RUN), "--quick", "--readme"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert finished.returncode == 2
    assert "--readme is for full runs" in finished.stderr
