"""The diagnosis as a statistical test: false discoveries, power and coverage over a fleet.

``python benchmarks/diagnosis_power.py --plants N`` draws ``N`` control plants (random
conventions, no hidden effect), ``N`` effect plants (one library effect each, the
hypotheses in turn, each magnitude drawn across its range) and ``--pairs M`` two-effect
plants from the independent plant (:mod:`tests.plant.fleet`). Each plant's plan is written
from its nameplate; each records the fleet's campaign (Tests #1-#4, #21-#26), runs it and
validates it. Then it prints

* the false-discovery rate: control plants where a cause is named (with its 95 %
  Clopper-Pearson interval), and how many control verdicts are right (``adequate`` where
  the plan's model is within the tolerance, ``unexplained`` otherwise);
* per hypothesis: plants, the hidden cause alone named (power), a wrong cause named, the
  parameter within its tolerance, the 95 % interval holding the hidden value (coverage);
* the confusion matrix (hidden -> named), the time.

The plants run on every core of this machine (``--workers``), or on a Dask cluster
(``--scheduler tcp://host:port``; its workers must import this repository's ``tests``
package, e.g. started from the repository's root). ``--folder`` keeps every plant's run
folder there; ``--reuse`` validates the run folders found there again instead of
recording the plants anew (the same draws: the same ``--seed``). ``--json FILE`` writes
every plant's outcome and the scores; ``--log FILE`` appends each outcome as it comes;
``--rescore FILE`` prints a ``--json`` file's scores again without running anything.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path

from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # the independent plant: tests/plant

from campaign.validation.fleet import map_jobs  # noqa: E402
from tests.plant.fleet import EFFECTS, fleet_job, score  # noqa: E402

THRESHOLDS = {"false_discovery_rate": 0.02, "power": 0.85, "wrong_rate": 0.02,
              "coverage": 0.90}
"""What the issue asks of the diagnosis over the fleet."""


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """The exact binomial confidence interval of a rate ``k / n``."""
    from scipy.stats import beta

    if n == 0:
        return math.nan, math.nan
    a = (1 - level) / 2
    lo = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return lo, hi


def rates(s: dict) -> dict:
    """The scores' rates: false discoveries, power, wrong causes, accuracy, coverage."""
    def ratio(a, b):
        return a / b if b else math.nan

    return {"false_discovery_rate": ratio(s["false_discoveries"], s["control"]),
            "power": ratio(s["alone"], s["effect"]),
            "wrong_rate": ratio(s["wrong"], s["effect"]),
            "accuracy": ratio(s["within"], s["checked"]),
            "coverage": ratio(s["covered"], s["checked"])}


def report(s: dict, outcomes: list, wall_s: float, out=sys.stdout) -> dict:
    """Print the fleet's table; returns the rates."""
    r = rates(s)
    lo, hi = clopper_pearson(s["false_discoveries"], s["control"])
    w = out.write
    w(f"control plants: {s['control']}; a cause named in {s['false_discoveries']} "
      f"(false-discovery rate {100 * r['false_discovery_rate']:.1f} %, 95 % interval "
      f"{100 * lo:.1f}-{100 * hi:.1f} %); verdict right in {s['verdict_right']}\n")
    lo, hi = clopper_pearson(s["alone"], s["effect"])
    w(f"effect plants: {s['effect']}; the hidden cause alone named in {s['alone']} (power "
      f"{100 * r['power']:.1f} %, 95 % interval {100 * lo:.1f}-{100 * hi:.1f} %); a wrong "
      f"cause named in {s['wrong']} ({100 * r['wrong_rate']:.1f} %); parameter within its "
      f"tolerance {s['within']} of {s['checked']}, 95 % interval holding it "
      f"{s['covered']} of {s['checked']} ({100 * r['coverage']:.1f} %)\n")
    if s.get("pair"):
        w(f"two-effect plants: {s['pair']}; both hidden causes and only they named in "
          f"{s['pair_alone']}; a wrong cause named in {s['pair_wrong']}; parameters within "
          f"their tolerance {s['pair_within']} of {s['pair_checked']}, 95 % interval holding "
          f"them {s['pair_covered']} of {s['pair_checked']}\n")
    w("\n")
    w(f"{'hidden':44s} {'plants':>6s} {'alone':>6s} {'wrong':>6s} {'within':>7s} "
      f"{'covered':>8s}  smallest drawn\n")
    for key, row in sorted(s["per_hypothesis"].items()):
        smallest = EFFECTS[key].smallest if key in EFFECTS else ""
        w(f"{key:44s} {row['plants']:6d} {row['alone']:6d} {row['wrong']:6d} "
          f"{row['within']:3d}/{row['checked']:<3d} {row['covered']:4d}/{row['checked']:<3d}"
          f"  {smallest}\n")
    w("\nconfusion (hidden -> named: plants)\n")
    for key, cells in sorted(s["confusion"].items()):
        w(f"  {key}: " + ", ".join(f"{n} {c}" for n, c in sorted(cells.items())) + "\n")
    fd = [o for o in outcomes if o["family"] == "control" and o.get("named")]
    if fd:
        w("\nfalse discoveries: " + "; ".join(f"{o['label']}: {', '.join(o['named'])}"
                                            for o in fd) + "\n")
    errors = [o for o in outcomes if o.get("error")]
    if errors:
        w(f"\n{len(errors)} plant(s) failed: " + "; ".join(o["label"] for o in errors) + "\n")
    timings = [o["timings"] for o in outcomes if o.get("timings")]
    cpu = sum(sum(t.values()) for t in timings)
    w(f"\ntime: {wall_s:.0f} s wall for {len(outcomes)} plants ({cpu:.0f} s in the jobs: "
      f"record {sum(t['record_s'] for t in timings):.0f}, run "
      f"{sum(t['run_s'] for t in timings):.0f}, validate "
      f"{sum(t['validate_s'] for t in timings):.0f})\n")
    met = {k: (r[k] <= v if k in ("false_discovery_rate", "wrong_rate") else r[k] >= v)
           for k, v in THRESHOLDS.items()}
    w("thresholds: " + ", ".join(f"{k} {'met' if ok else 'NOT met'}" for k, ok in met.items())
      + "\n")
    return r


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plants", type=int, default=10,
                        help="control plants, and effect plants (default 10 each)")
    parser.add_argument("--pairs", type=int, default=None,
                        help="two-effect plants (default: a fifth of --plants)")
    parser.add_argument("--seed", type=int, default=1, help="the fleet's seed")
    parser.add_argument("--workers", type=int, default=None,
                        help="local processes (every core if absent)")
    parser.add_argument("--scheduler", default=None, help="a Dask scheduler's address")
    parser.add_argument("--folder", type=Path, default=None,
                        help="keep the plants' run folders here")
    parser.add_argument("--reuse", action="store_true",
                        help="validate the run folders in --folder again")
    parser.add_argument("--json", type=Path, default=None, help="write the outcomes here")
    parser.add_argument("--log", type=Path, default=None,
                        help="append each plant's outcome here as it comes (JSON lines)")
    parser.add_argument("--rescore", type=Path, default=None,
                        help="print the scores of a --json file's outcomes again, run nothing")
    args = parser.parse_args(argv)
    if args.rescore:
        saved = json.loads(args.rescore.read_text())
        outcomes = saved["outcomes"]
        report(score([o for o in outcomes if not o.get("error")]), outcomes, saved["wall_s"])
        return 0
    pairs = args.pairs if args.pairs is not None else args.plants // 5
    with tempfile.TemporaryDirectory() as tmp:
        root = (args.folder or Path(tmp)).absolute()
        root.mkdir(parents=True, exist_ok=True)
        specs = ([(args.seed, "control", i, str(root / f"control-{i:03d}"), args.reuse)
                  for i in range(args.plants)]
                 + [(args.seed, "effect", i, str(root / f"effect-{i:03d}"), args.reuse)
                    for i in range(args.plants)]
                 + [(args.seed, "pair", i, str(root / f"pair-{i:03d}"), args.reuse)
                    for i in range(pairs)])
        where = (f"the Dask scheduler {args.scheduler}" if args.scheduler
                 else f"{args.workers or os.cpu_count()} local processes")
        print(f"fleet: seed {args.seed}, {args.plants} control, {args.plants} effect and "
              f"{pairs} two-effect plants on {where}; load average "
              f"{', '.join(f'{x:.2f}' for x in os.getloadavg())}")
        outcomes = []
        t0 = time.perf_counter()
        with Progress(TextColumn("{task.description}"), BarColumn(),
                      TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn(),
                      disable=not sys.stderr.isatty(), transient=True) as bar:
            task = bar.add_task("plants", total=len(specs))
            log = open(args.log, "a") if args.log else None  # noqa: SIM115
            for _, outcome in map_jobs(fleet_job, specs, scheduler=args.scheduler,
                                       workers=args.workers):
                outcomes.append(outcome)
                bar.update(task, advance=1, description=f"plants: {outcome['label']}")
                if log:
                    log.write(json.dumps(outcome) + "\n")
                    log.flush()
            if log:
                log.close()
        wall = time.perf_counter() - t0
        s = score([o for o in outcomes if not o.get("error")])
        r = report(s, outcomes, wall)
        if args.json:
            args.json.write_text(json.dumps({"seed": args.seed, "scores": s, "rates": r,
                                             "wall_s": wall, "outcomes": outcomes}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
