"""Bit-identity of the simulator's traces across a change of its code.

``python benchmarks/identical.py save FILE`` simulates every test of the example plan (with the
plan's model, the two classical models, every model extension on, and the recorded disturbance
of the bench's Tests #1-#6 replayed, stroke prescribed included) and saves every trace to an
``.npz`` file; ``python benchmarks/identical.py compare FILE`` simulates the same again and
prints, per case, whether every sample is the same float (``identical``) or the largest
difference. Run ``save`` before a refactoring of the simulator, ``compare`` after it.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PLAN = ROOT / "plans" / "example.yaml"

sys.path.insert(0, str(Path(__file__).resolve().parent))
from simulator import EXTENSIONS  # noqa: E402  (the benchmark's "every extension")


def _cases():
    from campaign.plan import load_plan
    from campaign.simulator import simulate

    plan = load_plan(PLAN)
    every = plan.model_copy(update={"extensions": type(plan.extensions)(**EXTENSIONS)})
    rng = np.random.default_rng(1)
    for test in plan.tests:
        short = min(test.duration_s, 120.0)
        yield f"plan/{test.number}", simulate(plan, test)
        yield f"every/{test.number}", simulate(every, test, duration_s=short)
        if test.mode == "open_loop":
            for model in ("ieee", "linear"):
                yield f"{model}/{test.number}", simulate(plan, test, turbine_model=model,
                                                         duration_s=short)
        # a sampled disturbance (a recording replayed), noise on a step
        t = np.arange(-test.start_s, short, 0.01)
        x = np.where(t >= 0, 0.002, 0.0) + 1e-4 * rng.standard_normal(t.size)
        if not test.pss:
            yield f"samples/{test.number}", simulate(plan, test, signal=(t, x), duration_s=short)
        if test.mode == "open_loop" and test.disturbance.kind == "gate_ramp":
            g = np.clip(t, 0, None) * 0.01
            for name, p in (("prescribed", plan), ("prescribed-every", every)):
                yield f"{name}/{test.number}", simulate(p, test, signal=(t, g), duration_s=short,
                                                        gate_prescribed=True)


def run() -> dict[str, np.ndarray]:
    out = {}
    for name, r in _cases():
        for s, v in r.signals.items():
            out[f"{name}/{s}"] = v
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] not in ("save", "compare"):
        print(__doc__)
        return 2
    what, file = argv
    traces = run()
    if what == "save":
        np.savez_compressed(file, **traces)
        print(f"{len(traces)} traces saved to {file}")
        return 0
    before = np.load(file)
    bad = 0
    for key in sorted(set(before.files) | set(traces)):
        if key not in before.files or key not in traces:
            print(f"{key}: only {'after' if key in traces else 'before'}")
            bad += 1
            continue
        a, b = before[key], traces[key]
        if a.shape != b.shape:
            print(f"{key}: shape {a.shape} -> {b.shape}")
            bad += 1
        elif not np.array_equal(a, b, equal_nan=True):
            print(f"{key}: differs by up to {np.nanmax(np.abs(a - b)):.3g}")
            bad += 1
    print(f"{len(traces) - bad} of {len(traces)} traces identical")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
