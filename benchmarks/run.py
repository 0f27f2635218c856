"""Benchmark aiobt against its peers and the CPython floors, in one process run.

Usage (from the repository root)::

    uv run --group bench python benchmarks/run.py          # full run, with the peers
    uv run python benchmarks/run.py --quick                # smoke run, a few seconds
    uv run python benchmarks/run.py --out results.json     # also writes results.md
    uv run --group bench python benchmarks/run.py --readme # and puts it into the READMEs

Without the ``bench`` dependency group the peers (py_trees, async_btree, BT.CPP through
behaviortreepy) are not installed: the run says which it did not find and measures
aiobt and the floors alone.  The table is printed and written, with the JSON of every
figure, to ``--out`` (default ``benchmarks/results.json`` and ``benchmarks/results.md``;
a ``--quick`` run writes ``results-quick.*`` unless told otherwise).

What is measured is described in the modules: ``_spec`` (workloads and targets),
``_floors``, ``_workloads_aiobt``, ``_peers``, ``_concurrency`` (workload (e), a
subprocess per run), ``_latency`` (idle cost, wake-up latency), ``_loading`` (XML load
time, script cost) and ``_report`` (tables and target checks).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any

import anyio
from _concurrency import VARIANTS as CONCURRENCY_VARIANTS
from _concurrency import measure_concurrency
from _floors import FLOORS, measure_floors
from _latency import measure_idle, measure_wake_latency
from _loading import measure_script, measure_xml_load
from _peers import PEERS, find_peers, measure_peer
from _readme import update_readmes
from _report import check_targets, render
from _timing import Budget, Rate, machine_info, pool
from _workloads_aiobt import VARIANTS as AIOBT_VARIANTS
from _workloads_aiobt import measure_aiobt

import aiobt

HERE = Path(__file__).resolve().parent


def _plain(value: Any) -> Any:
    """Nested dicts of Rate -> nested dicts of plain values (for JSON)."""
    if isinstance(value, Rate):
        return value.as_dict()
    if isinstance(value, dict):
        return {key: _plain(item) for key, item in value.items()}
    return value


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


async def _in_event_loop(
    budget: Budget, rounds: int, peers: dict[str, str | None], quick: bool
) -> dict[str, Any]:
    floors, throughput = [], []
    for round_ in range(1, rounds + 1):
        # Round robin, so that a burst of load on the machine hits every library.
        _say(f"round {round_}/{rounds}: floors, aiobt (a)-(d) ...")
        floors.append(await measure_floors(budget))
        measured: dict[str, Any] = {"aiobt": await measure_aiobt(budget)}
        for key, version in peers.items():
            if version:
                _say(f"round {round_}/{rounds}: {key} (a)-(d) ...")
                measured[key] = await measure_peer(key, budget)
        throughput.append(measured)
    _say("idle cost, wake-up latency, script ...")
    idle = await measure_idle(0.05 if quick else 1.0)
    latency = await measure_wake_latency(200 if quick else 5_000)
    script = await measure_script(budget)
    return {
        "floors": _plain(pool(floors)),
        "throughput": _plain(pool(throughput)),
        "idle": idle,
        "latency": latency,
        "script": _plain(script),
    }


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark; print the report; write the JSON and markdown files."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a smoke run of a few seconds")
    parser.add_argument("--out", type=Path, help="the JSON results file (markdown next to it)")
    parser.add_argument(
        "--readme",
        action="store_true",
        help="also put the report into benchmarks/README.md and README.md (full runs only)",
    )
    args = parser.parse_args(argv)
    quick: bool = args.quick
    if quick and args.readme:
        parser.error("--readme is for full runs: a --quick run's figures mean nothing")
    out: Path = args.out or HERE / ("results-quick.json" if quick else "results.json")
    budget = (
        Budget(batches=3, batch_seconds=0.01) if quick else Budget(batches=3, batch_seconds=0.1)
    )
    rounds = 1 if quick else 3

    peers = find_peers()
    found = [key for key, version in peers.items() if version]
    missing = [key for key, version in peers.items() if not version]
    _say(f"peers found: {', '.join(found) or 'none'}; not found: {', '.join(missing) or 'none'}")

    results: dict[str, Any] = {
        "command": " ".join(
            ["uv run --group bench" if found else "uv run", "python benchmarks/run.py"]
            + (argv if argv is not None else sys.argv[1:])
        ),
        "quick": quick,
        "machine": machine_info(),
        "aiobt": aiobt.__version__,
        "peers": peers,
        "budget": asdict(budget),
        "rounds": rounds,
        "floor_labels": FLOORS,
    }
    results.update(anyio.run(_in_event_loop, budget, rounds, peers, quick, backend="asyncio"))
    columns = [["aiobt", variant, label] for variant, label in AIOBT_VARIANTS.items()]
    for peer in PEERS:
        if peers[peer.key]:
            columns += [[peer.key, variant, label] for variant, label in peer.variants.items()]
    results["columns"] = columns

    _say("XML load ...")
    results["xml"] = _plain(measure_xml_load(budget, with_btcpp=bool(peers["btcpp"])))

    variants = ["asyncio", "anyio", "aiobt"] + (["async_btree"] if peers["async_btree"] else [])
    ns = (200,) if quick else (1_000, 10_000, 100_000)
    _say(f"(e) concurrency, N = {', '.join(f'{n:,}' for n in ns)} ...")
    results["concurrency_labels"] = CONCURRENCY_VARIANTS
    repeats = 1 if quick else 3
    rows = measure_concurrency(ns, variants, repeats, sleep="anyio")
    _say("(e) again at one N with asyncio.sleep in every leaf ...")
    rows += measure_concurrency(ns[1:2] or ns, variants, repeats, sleep="asyncio")
    results["concurrency"] = rows

    results["targets"] = check_targets(results)
    report = render(results)
    print(report)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    out.with_suffix(".md").write_text(report, encoding="utf-8")
    _say(f"written: {out} and {out.with_suffix('.md')}")
    if args.readme:
        command = " ".join(part for part in results["command"].split() if part != "--readme")
        for written in update_readmes(report, command, HERE.parent):
            _say(f"written: {written}")
    failed = [row for row in results["concurrency"] if "error" in row]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
