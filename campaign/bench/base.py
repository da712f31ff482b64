"""What every recording reader shares: the recording read, its checks and the text decoding.

A reader (:mod:`~campaign.bench.csv`, :mod:`~campaign.bench.comtrade`,
:mod:`~campaign.bench.mat`) returns a :class:`RawRecording`: one time base, the file's
channels by their names and the units the file declares. The checks every format shares
(the file, its kind, the time base, duplicated names) and the decoding of a text file whose
encoding it does not say live here; each raises :class:`~campaign.errors.RecordingError` with
one line naming the file. The readers import this module (and their own helpers, such as
:mod:`~campaign.bench.comtrade_cfg`), never the dispatcher :mod:`~campaign.bench.recording`
that chooses among them.
"""

from __future__ import annotations

import codecs
from collections.abc import Callable, Collection
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import RecordingError

GAP_FACTOR = 1.5
"""A time step longer than this many times the median step is a gap."""
TEXT_ENCODINGS = (
    "utf-8", "cp1251", "cp1252", "cp1250", "gbk", "gb18030", "big5", "shift_jis", "euc-kr",
    "koi8-r", "cp866", "latin-1",
)
"""The encodings tried, in this order, for a text file (COMTRADE ``.cfg``, CSV) that does not
say which it is in (no byte order mark, no ``encoding`` in the plan)."""


@dataclass(frozen=True)
class RawRecording:
    """A recording on one time base, by the file's channel names.

    Attributes
    ----------
    path : Path
        The file read (the ``.cfg`` of a COMTRADE pair).
    format : str
        ``'csv'``, ``'comtrade'`` or ``'mat'``.
    time_s : ndarray
        Time of the file [s], strictly increasing, without gaps.
    channels : dict of ndarray
        Every channel but the time, by its name in the file, in the file's units (COMTRADE:
        primary values).
    units : dict
        The unit each channel declares in the file (CSV unit row or ``[unit]`` in the
        header, COMTRADE ``uu``), or None.
    trigger_time_s : float or None
        The recorder's trigger on ``time_s`` [s] (COMTRADE), or None.
    notes : list of str
        What the reader did that a reader of the results should know (resampling, the text
        encoding chosen, channels left out...).
    encoding : str or None
        The text encoding the names were read in (COMTRADE, CSV), or None (MAT).
    """

    path: Path
    format: str
    time_s: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str | None]
    trigger_time_s: float | None
    notes: list[str] = field(default_factory=list)
    encoding: str | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]


# ----------------------------------------------------------------- shared checks


def check_file(path: Path, what: str = "recording") -> None:
    """Raise unless ``path`` is an existing, non-empty file."""
    if not path.exists():
        raise RecordingError(f"{path}: {what} file not found")
    if path.is_dir():
        raise RecordingError(f"{path}: is a folder, not a {what} file")
    if path.stat().st_size == 0:
        raise RecordingError(f"{path}: the file is empty (0 bytes)")


_MAGIC = (
    (b"\x89PNG", "a PNG image"),
    (b"%PDF", "a PDF document"),
    (b"PK\x03\x04", "a ZIP archive (an .xlsx workbook?)"),
    (b"\xd0\xcf\x11\xe0", "an OLE document (an .xls workbook?)"),
    (b"\xff\xd8\xff", "a JPEG image"),
    (b"GIF8", "a GIF image"),
    (b"\x1f\x8b", "a gzip archive"),
    (b"MATLAB", "a MATLAB MAT-file"),
    (b"\x89HDF", "an HDF5 file"),
)


def describe_content(head: bytes) -> str:
    """What the first bytes of a file look like: ``'text'``, a known kind, or ``'binary data'``."""
    for magic, kind in _MAGIC:
        if head.startswith(magic):
            return kind
    if len(head) >= 516 and head[512:516] == b"\x89HDF":
        return "an HDF5 file"
    if b"\x00" in head:
        return "binary data"
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as err:
        if err.start < len(head) - 4:  # not just a character cut at the end of the block
            controls = sum(c < 9 or 13 < c < 32 for c in head)
            if controls > len(head) // 100:
                return "binary data"
    return "text"


def check_time(path: Path, time_s: np.ndarray, what: str = "time") -> None:
    """Raise unless ``time_s`` is finite, strictly increasing and without gaps.

    Samples are named 1-based (the first sample is sample 1).
    """
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise RecordingError(f"{path}: {what} has {t.size} sample(s); a recording needs at least 2")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise RecordingError(
            f"{path}: {what} is not a number at sample {bad[0] + 1}"
            + (f" (after t = {t[bad[0] - 1]:.6g} s)" if bad[0] > 0 else "")
            + (f" and {bad.size - 1} more sample(s)" if bad.size > 1 else "")
        )
    dt = np.diff(t)
    back = np.flatnonzero(dt < 0)
    if back.size:
        i = back[0] + 1
        raise RecordingError(
            f"{path}: {what} is not monotonic: it goes back at sample {i + 1} "
            f"(t = {t[i]:.6g} s after {t[i - 1]:.6g} s)"
            + (f", and {back.size - 1} more time(s)" if back.size > 1 else "")
        )
    same = np.flatnonzero(dt == 0)
    if same.size:
        i = same[0] + 1
        raise RecordingError(
            f"{path}: {what} is duplicated: sample {i + 1} repeats t = {t[i]:.6g} s"
            + (f", and {same.size - 1} more duplicate(s)" if same.size > 1 else "")
        )
    step = float(np.median(dt))
    gaps = np.flatnonzero(dt > GAP_FACTOR * step)
    if gaps.size:
        i = gaps[0]
        raise RecordingError(
            f"{path}: {what} has a gap of {dt[i]:.6g} s after t = {t[i]:.6g} s "
            f"(sample {i + 1}; the median step is {step:.6g} s)"
            + (f", and {gaps.size - 1} more gap(s)" if gaps.size > 1 else "")
        )


def duplicated(
    path: Path, names: list[str], wanted: Collection[str] | None, what: str
) -> dict[str, list[int]]:
    """The names that appear more than once, with their 1-based places.

    Raises
    ------
    RecordingError
        If one of them is a mapped channel: which of them is meant is ambiguous.
    """
    places: dict[str, list[int]] = {}
    for k, name in enumerate(names, start=1):
        places.setdefault(name, []).append(k)
    dups = {name: ks for name, ks in places.items() if len(ks) > 1}
    for name, ks in dups.items():
        if wanted and name in wanted:
            raise RecordingError(
                f"{path}: channel {name!r} is ambiguous: {what}s "
                f"{', '.join(map(str, ks[:-1]))} and {ks[-1]} are {'both' if len(ks) == 2 else 'all'} "
                f"named {name!r}; expected "
                f"one channel of that name (rename the others in the file)"
            )
    return dups


# ----------------------------------------------------------------- text encodings

_BOMS = (
    (codecs.BOM_UTF32_LE, "utf-32"), (codecs.BOM_UTF32_BE, "utf-32"),
    (codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF16_LE, "utf-16"), (codecs.BOM_UTF16_BE, "utf-16"),
)


@dataclass(frozen=True)
class Decoded:
    """A text file decoded: its text, the encoding used and what to note about the choice."""

    text: str
    encoding: str
    note: str | None = None


def codec_name(encoding: str) -> str:
    """The canonical name of a text encoding (``'CP1251'`` -> ``'cp1251'``).

    Raises
    ------
    ValueError
        If Python knows no such codec.
    """
    try:
        return codecs.lookup(encoding).name
    except LookupError:
        raise ValueError(
            f"unknown text encoding {encoding!r}; expected a codec name such as utf-8, cp1251, "
            f"gbk, latin-1"
        ) from None


def bom_encoding(data: bytes) -> str | None:
    """The encoding a byte order mark at the start of ``data`` declares, or None."""
    for bom, name in _BOMS:
        if data.startswith(bom):
            return name
    return None


def _strict(path: Path, data: bytes, encoding: str, why: str) -> str:
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        name = encoding.removesuffix("-sig")
        raise RecordingError(
            f"{path}: line {line}: byte 0x{data[err.start]:02x} is not valid {name} ({why}); "
            f"expected text in {name}, or give the recording's encoding"
        ) from None


def decode_text(
    path: Path,
    data: bytes,
    wanted: Collection[str] | None,
    reading: Callable[[str], dict[str, str]],
    encoding: str | None = None,
    head: int | None = None,
) -> Decoded:
    """Decode a text file whose encoding may not be UTF-8, by the channel names it must hold.

    The encoding is, in this order: the plan's ``encoding``; the one a byte order mark
    declares; ASCII or UTF-8 when the bytes are valid UTF-8 and (if the plan maps channels)
    the mapped names are found in it; else the one of :data:`TEXT_ENCODINGS` under which
    every mapped name is found. When several fit (Cyrillic, Western and Chinese code pages
    all decode most bytes) and they read the mapped channels alike, the first is taken and
    a note says which others fit; when they read them differently (a unit, a place), the
    file is refused as ambiguous. When none fits, the names are read as UTF-8 if valid, else
    in the encoding that finds most of them (Latin-1 if none), with a note.

    Parameters
    ----------
    path : Path
        The file (for the messages).
    data : bytes
        Its content.
    wanted : collection of str or None
        The channel names the plan maps.
    reading : callable
        ``reading(text)`` -> how the import reads each channel name of the text (its place
        and unit, in words), a dict by name; raises ValueError when the text does not parse.
    encoding : str, optional
        The plan's encoding for the file.
    head : int, optional
        Detect the encoding on the first lines within this many bytes (the names are
        there), then decode the whole file in it.

    Raises
    ------
    RecordingError
        The chosen encoding does not decode the file; ambiguous encodings.
    """
    sample = data
    if head is not None and len(data) > head:
        sample = data[: data.rfind(b"\n", 0, head) + 1 or head]
        if sample.isascii() and not data.isascii():
            sample = data  # the names are ASCII: what is not must be looked at too
    decoded = _detect(path, sample, wanted, reading, encoding)
    if sample is data:
        return decoded
    codec = decoded.encoding
    if codec == "utf-8" and bom_encoding(data) == "utf-8-sig":
        codec = "utf-8-sig"
    why = ("the recording's encoding" if encoding is not None else
           f"the encoding of the file's first {len(sample)} bytes")
    return Decoded(_strict(path, data, codec, why), decoded.encoding, decoded.note)


def _detect(path, data, wanted, reading, encoding) -> Decoded:
    if encoding is not None:
        try:
            name = codec_name(encoding)
        except ValueError as err:
            raise RecordingError(f"{path}: {err}") from None
        text = _strict(path, data, "utf-8-sig" if name == "utf-8" else name,
                       "the recording's encoding")
        return Decoded(text, name, f"text read as {name} (the recording's encoding)")
    bom = bom_encoding(data)
    if bom is not None:
        text = _strict(path, data, bom, "the byte order mark says so")
        return Decoded(text, "utf-8" if bom == "utf-8-sig" else bom,
                       None if bom == "utf-8-sig" else f"text read as {bom} (byte order mark)")
    if data.isascii():
        return Decoded(data.decode("ascii"), "utf-8")
    want = list(wanted or [])

    def names(text: str) -> dict[str, str]:
        try:
            return reading(text)
        except ValueError:
            return {}

    decoded: dict[str, str] = {}
    read: dict[str, dict[str, str]] = {}
    for enc in TEXT_ENCODINGS:
        try:
            decoded[enc] = data.decode(enc)
        except UnicodeDecodeError:
            continue
        read[enc] = names(decoded[enc]) if want else {}
        if enc == "utf-8" and all(w in read[enc] for w in want):
            return Decoded(decoded[enc], enc)  # UTF-8 first: by chance it rarely decodes
    fits = [enc for enc in read if all(w in read[enc] for w in want)] if want else []
    mapped = (f"the mapped channel {want[0]!r} is" if len(want) == 1 else
              f"the mapped channels {', '.join(map(repr, want))} are")
    if fits:
        results = {enc: tuple(read[enc][w] for w in want) for enc in fits}
        distinct = list(dict.fromkeys(results.values()))
        if len(distinct) > 1:
            first, other = fits[0], next(e for e in fits if results[e] != results[fits[0]])
            k = next(i for i, (a, b) in enumerate(zip(results[first], results[other], strict=True))
                     if a != b)
            raise RecordingError(
                f"{path}: cannot tell the text encoding: {mapped} found under "
                f"{', '.join(fits)}, but read differently (channel {want[k]!r}: "
                f"{results[first][k]} under {first}, {results[other][k]} under {other}); give "
                f"the recording's encoding (one of {', '.join(fits)})"
            )
        enc = fits[0]
        also = fits[1:]
        listed = ", ".join(also[:3]) + (f" and {len(also) - 3} more" if len(also) > 3 else "")
        return Decoded(
            decoded[enc], enc,
            f"text is not UTF-8: read as {enc}, under which {mapped} found"
            + (f" (and alike under {listed}; other names may read differently there: give "
               f"the recording's encoding to choose)" if also else ""),
        )
    if "utf-8" in decoded:
        return Decoded(decoded["utf-8"], "utf-8")
    count = {enc: sum(w in read.get(enc, {}) for w in want) for enc in decoded}
    best = max(decoded, key=lambda e: count[e])  # the first of the best, in the order tried
    enc = best if count[best] > 0 else "latin-1"
    tried = ", ".join(e for e in TEXT_ENCODINGS if e != "utf-8")
    return Decoded(
        decoded[enc], enc,
        "text is not UTF-8 and "
        + (f"no encoding tried ({tried}) gives all the mapped channel names"
           if want else "the plan maps no channel to tell its encoding by")
        + f": read as {enc}; give the recording's encoding if names look garbled",
    )
