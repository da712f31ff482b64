"""Writers and readers of the standard models' records: PSS/E ``.dyr``, PSLF ``.dyd``, CIM
(CGMES-style RDF/XML of the dynamics profile, IEC 61970-302).

Each writer takes the values on its program's bases (:func:`campaign.export.bases.to_program`)
and writes each parameter to :data:`DIGITS` significant digits, with comments that say the
bases and the conversion; each reader gives back the values by PSS/E name, as the file says
them (the round trip: the same values to the printed precision).

* ``.dyr``: ``BUS 'HYGOV' ID CON(J) ... CON(J+11) /`` and ``BUS 'WPIDHY' ID CON(J) ...
  CON(J+20) /``; free format, a record ends at its ``/``, the text after it is a comment
  (the header's lines are ``/`` comments: ANDES reads them as empty records).
* ``.dyd``: ``hygov BUS "NAME" KV "ID" : #9 mwcap=... r=... /``; PSLF's keyword form, ``#``
  comments. Not confirmed against the PSLF manual: the keyword names (see
  :mod:`campaign.export.models`).
* CIM: one ``cim:GovHydro1`` or ``cim:GovHydroWPID`` with ``mwbase`` and its attributes
  (``cim:GovHydro1.rperm`` ...), in an ``rdf:RDF`` with a ``md:FullModel`` header, the CIM16
  namespace of CGMES 2.4.15. The link to its ``SynchronousMachineDynamics`` is left to the
  model's owner (a comment says so). WPIDHY's G0 has no CIM attribute: the curve starts at
  gate 0 (G0 = 0 is what the export fits), and ``gv3`` is 1.
"""

from __future__ import annotations

import re
import uuid
import xml.etree.ElementTree as ET
from pathlib import Path

from .models import HYGOV, MODELS, WPIDHY, StandardModel
from .simulate import ExportError

DIGITS = 6
"""Significant digits of every value written."""

EXTENSIONS = {"psse": ".dyr", "pslf": ".dyd", "cim": ".xml"}

RDF = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"
CIM = "http://iec.ch/TC57/2013/CIM-schema-cim16#"
MD = "http://iec.ch/TC57/61970-552/ModelDescription/1#"


def number(value: float) -> str:
    """A value as written: :data:`DIGITS` significant digits, no float noise, no -0."""
    text = f"{float(value):.{DIGITS}g}"
    return "0" if text in ("-0", "0") else text


def printed(value: float) -> float:
    """The value a file holds for ``value`` (what a reader gets back)."""
    return float(number(value))


# ----------------------------------------------------------------- PSS/E


def write_dyr(model: StandardModel, values: dict, comments: list[str], bus: int = 1,
              machine_id: str = "1") -> str:
    """A PSS/E ``.dyr`` record of ``model`` (values on the machine's MVA base)."""
    lines = [f"/ {c}" for c in comments]
    cons = [number(values[p.name]) for p in model.params]
    head = f"{bus:6d} '{model.psse}' {machine_id}"
    body = []
    for i in range(0, len(cons), 6):
        body.append("   " + "  ".join(cons[i:i + 6]))
    lines.append(head + body[0])
    lines.extend(body[1:])
    lines[-1] += "  /"
    names = ", ".join(p.name for p in model.params)
    lines.append(f"/ CONs in order: {names}")
    return "\n".join(lines) + "\n"


def read_dyr(text: str) -> list[dict]:
    """The records of a ``.dyr`` text: ``{"model", "bus", "id", "values"}`` each, the values
    by PSS/E name for the models of :data:`~campaign.export.models.MODELS` (the CONs as a
    list otherwise)."""
    records, pending = [], []
    for line in text.splitlines():
        if "/" not in line:
            pending.append(line)
            continue
        pending.append(line.split("/", 1)[0])
        record = " ".join(pending).strip()
        pending = []
        if not record:
            continue
        m = re.match(r"^\s*(\S+)\s+'([^']+)'\s+(\S+)\s*(.*)$", record)
        if m is None:
            raise ExportError(f".dyr: cannot read the record {record[:40]!r}; expected "
                              "BUS 'MODEL' ID CONs /")
        name = m[2].strip()
        cons = [float(x) for x in m[4].split()]
        model = MODELS.get(name.upper())
        values: dict | list = cons
        if model is not None:
            if len(cons) != len(model.params):
                raise ExportError(f".dyr: {name} has {len(cons)} CONs; expected "
                                  f"{len(model.params)}")
            values = dict(zip(model.names, cons, strict=True))
        records.append({"model": name, "bus": int(float(m[1])), "id": m[3].strip("'"),
                        "values": values})
    return records


# ----------------------------------------------------------------- PSLF


def write_dyd(model: StandardModel, values: dict, comments: list[str], mwcap: float,
              bus: int = 1, bus_name: str = "UNIT", kv: float = 13.8,
              machine_id: str = "1") -> str:
    """A PSLF ``.dyd`` record (values on ``mwcap``, the rated turbine power)."""
    if model.pslf is None:
        raise ExportError(f"--format pslf: {model.name} has no PSLF writer here; expected "
                          "--model hygov for PSLF")
    lines = [f"# {c}" for c in comments]
    pairs = [f"mwcap={number(mwcap)}"] + [f"{p.pslf}={number(values[p.name])}"
                                          for p in model.params]
    lines.append(f'{model.pslf} {bus} "{bus_name}" {number(kv)} "{machine_id}" : #9')
    for i in range(0, len(pairs), 6):
        lines.append("    " + " ".join(pairs[i:i + 6]))
    lines[-1] += " /"
    return "\n".join(lines) + "\n"


def read_dyd(text: str) -> list[dict]:
    """The records of a ``.dyd`` text: ``{"model", "mwcap", "values"}`` each, the values by
    PSS/E name for the models this module writes."""
    body = "\n".join(line.split("#", 1)[0] if not re.search(r":\s*#", line) else line
                     for line in text.splitlines())
    records = []
    for chunk in body.split("/"):
        m = re.search(r"^\s*(\w+)\s+\d+\s+\"[^\"]*\"\s+\S+\s+\"[^\"]*\"\s*:\s*#\d*(.*)$",
                      chunk.strip(), re.S)
        if m is None:
            continue
        pairs = dict(re.findall(r"(\w+)\s*=\s*(\S+)", m[2]))
        model = next((x for x in MODELS.values() if x.pslf == m[1].lower()), None)
        if model is None:
            records.append({"model": m[1], "values": pairs})
            continue
        missing = [p.pslf for p in model.params if p.pslf not in pairs]
        if missing:
            raise ExportError(f".dyd: {m[1]} lacks {', '.join(missing)}")
        records.append({"model": m[1], "mwcap": float(pairs.get("mwcap", "nan")),
                        "values": {p.name: float(pairs[p.pslf]) for p in model.params}})
    return records


# ----------------------------------------------------------------- CIM


def write_cim(model: StandardModel, values: dict, comments: list[str], mwbase: float,
              name: str, seed: str) -> str:
    """A CGMES-style RDF/XML document holding the model's CIM class (values on ``mwbase``)."""
    ET.register_namespace("rdf", RDF)
    ET.register_namespace("cim", CIM)
    ET.register_namespace("md", MD)
    root = ET.Element(f"{{{RDF}}}RDF")
    header = ET.SubElement(root, f"{{{MD}}}FullModel",
                           {f"{{{RDF}}}about": f"urn:uuid:{uuid.uuid5(uuid.NAMESPACE_URL, seed + ':model')}"})
    ET.SubElement(header, f"{{{MD}}}Model.description").text = " ".join(comments)
    ET.SubElement(header, f"{{{MD}}}Model.profile").text = \
        "http://entsoe.eu/CIM/Dynamics/3/1"
    cls = model.cim
    obj = ET.SubElement(root, f"{{{CIM}}}{cls}",
                        {f"{{{RDF}}}ID": f"_{uuid.uuid5(uuid.NAMESPACE_URL, seed)}"})
    ET.SubElement(obj, f"{{{CIM}}}IdentifiedObject.name").text = name
    ET.SubElement(obj, f"{{{CIM}}}{cls}.mwbase").text = number(mwbase)
    for p in model.params:
        if p.cim:
            ET.SubElement(obj, f"{{{CIM}}}{cls}.{p.cim}").text = number(values[p.name])
    if model is HYGOV:
        ET.SubElement(obj, f"{{{CIM}}}{cls}.hdam").text = "1"
    if model is WPIDHY:
        ET.SubElement(obj, f"{{{CIM}}}{cls}.gv3").text = "1"
    ET.indent(root, space="  ")
    note = ("\n<!-- " + " ".join(comments).replace("--", "-") + " Link this "
            f"{cls} to its SynchronousMachineDynamics "
            "(TurbineGovernorDynamics.SynchronousMachineDynamics) in your model. -->\n")
    return ('<?xml version="1.0" encoding="UTF-8"?>' + note
            + ET.tostring(root, encoding="unicode") + "\n")


def read_cim(text: str) -> list[dict]:
    """The standard models' classes of a CIM RDF/XML text: ``{"model", "mwbase",
    "values"}`` each, the values by PSS/E name (WPIDHY's G0, absent from the CIM, is 0)."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ExportError(f"CIM file: not XML ({exc})") from None
    out = []
    for model in MODELS.values():
        for obj in root.iter(f"{{{CIM}}}{model.cim}"):
            got = {el.tag.rsplit(".", 1)[-1]: el.text for el in obj
                   if el.tag.startswith(f"{{{CIM}}}{model.cim}.")}
            missing = [p.cim for p in model.params if p.cim and p.cim not in got]
            if missing:
                raise ExportError(f"CIM file: {model.cim} lacks {', '.join(missing)}")
            values = {p.name: float(got[p.cim]) if p.cim else 0.0 for p in model.params}
            out.append({"model": model.cim, "mwbase": float(got.get("mwbase", "nan")),
                        "values": values})
    return out


READERS = {"psse": read_dyr, "pslf": read_dyd, "cim": read_cim}


def read_file(path: str | Path, program: str) -> list[dict]:
    """The records of a written file (see the readers)."""
    return READERS[program](Path(path).read_text(encoding="utf-8"))
