"""Corrupted copies of good recordings: each reads, or is one RecordingError line naming it.

A seeded mutation of bytes and lines (flips, truncations, deleted, repeated and swapped
lines, numbers replaced by huge, negative, empty or non-numeric ones, garbage, commas) of a
COMTRADE pair in each data format, of public COMTRADE files, a .cff, a CSV and MAT-files
v5 and v7.3; never another exception, never a hang (10 s each at most).
"""

import random
import signal
from pathlib import Path

import numpy as np
import pytest

from campaign.bench import read_recording, write_comtrade, write_csv, write_mat
from campaign.errors import RecordingError

FILES = Path(__file__).resolve().parents[3] / "shared" / "recordings" / "public"
"""Other devices' COMTRADE files, kept in ../shared (never in this repository); without them
the mutations run on the project's own writers' files only."""
T = np.arange(0, 2, 0.01)
CH = {"F": np.sin(T), "P": 75 + T, "G": 300 + 0 * T}
CASES = 300


def _sources(tmp_path) -> list[tuple[str, dict[str, bytes]]]:
    out = []
    for rev, fmt in [(1999, "ASCII"), (1999, "BINARY"), (2013, "BINARY32"), (2013, "FLOAT32")]:
        cfg, dat = write_comtrade(tmp_path / f"{fmt}.cfg", T, CH, {"F": "Hz", "P": "MW"},
                                  rev_year=rev, data_format=fmt, trigger_time_s=0.5)
        out.append(("r.cfg", {"r.cfg": cfg.read_bytes(), "r.dat": dat.read_bytes()}))
    if FILES.is_dir():
        for cfg, dat in [("sample_bin.cfg", "sample_bin.dat"), ("gbk_1991.cfg", "gbk_1991.dat")]:
            out.append(("r.cfg", {"r.cfg": (FILES / cfg).read_bytes(),
                                  "r.dat": (FILES / dat).read_bytes()}))
        out.append(("r.cff", {"r.cff": (FILES / "sample_float32.cff").read_bytes()}))
    out.append(("r.csv", {"r.csv": write_csv(tmp_path / "c.csv", T, CH, {"F": "Hz"}).read_bytes()}))
    for name, kw in [("v5.mat", {}), ("v73.mat", {"v73": True}), ("m.mat", {"layout": "matrix"})]:
        out.append(("r.mat", {"r.mat": write_mat(tmp_path / name, T, CH, **kw).read_bytes()}))
    return out


def _mutate(rng: random.Random, data: bytes) -> bytes:
    if not data:
        return data
    b = bytearray(data)
    lines = data.split(b"\n")
    k = rng.randrange(8)
    if k == 0:
        for _ in range(rng.randint(1, 5)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b)
    if k == 1:
        return data[: rng.randrange(len(data))]
    if k == 5:
        i = rng.randrange(len(b))
        return bytes(b[:i] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 20))) + b[i:])
    if k == 7:
        i = rng.randrange(len(b))
        return bytes(b[:i] + b"," + b[i:])
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    if k == 2 and len(lines) > 1:
        del lines[i]
    elif k == 3:
        lines.insert(i, lines[i])
    elif k == 4:
        new = rng.choice([b"9999999999", b"-1", b"", b"x", b"0", b"1e309", b"nan"])
        lines[i] = lines[i].replace(b"1", new, 1)
    else:
        lines[i], lines[j] = lines[j], lines[i]
    return b"\n".join(lines)


class _Hang(Exception):
    pass


def _alarm(signum, frame):
    raise _Hang


def test_corrupted_recordings_read_or_fail_in_one_line(tmp_path):
    rng = random.Random(20240611)
    sources = _sources(tmp_path)
    wanted = [None, ["F"], ["P", "F"], ["IA"], ["Ua对侧"]]
    previous = signal.signal(signal.SIGALRM, _alarm)
    outcomes = {"read": 0, "refused": 0}
    try:
        for case in range(CASES):
            target, parts = rng.choice(sources)
            folder = tmp_path / f"case{case}"
            folder.mkdir()
            victim = rng.choice(list(parts))
            for name, data in parts.items():
                if name == victim:
                    data = _mutate(rng, data)
                    if rng.random() < 0.2:
                        data = _mutate(rng, data)
                (folder / name).write_bytes(data)
            signal.alarm(10)
            try:
                raw = read_recording(folder / target, channels=rng.choice(wanted))
            except RecordingError as err:
                message = str(err)
                assert message.startswith(f"{folder}/") and "\n" not in message, message
                outcomes["refused"] += 1
            except _Hang:
                pytest.fail(f"case {case}: {target} with a mutated {victim} hangs")
            else:
                assert raw.time_s.ndim == 1 and raw.time_s.size >= 2
                outcomes["read"] += 1
            finally:
                signal.alarm(0)
    finally:
        signal.signal(signal.SIGALRM, previous)
    assert outcomes["refused"] > CASES // 2 and outcomes["read"] > 10, outcomes
