"""SSP 1.0 parameter values files (.ssv): write, read and check them.

An .ssv is one ``ssv:ParameterSet`` (SSP 1.0, chapter 6 "System Structure Parameter
Values"): a required ``version`` ("1.0") and ``name``, a required ``ssv:Parameters`` list of
``ssv:Parameter`` elements, each with a unique ``name`` and exactly one typed child (Real,
Integer, Boolean, String, Enumeration, Binary) carrying a required ``value``, then optional
``ssv:Enumerations`` and ``ssv:Units``. A Real's ``unit`` must name a unit defined in
``ssv:Units``; each ``ssc:Unit`` (SSP 1.0 §4.4.2) has a unique name and one ``ssc:BaseUnit``
whose attributes are SI exponents (kg m s A K mol cd rad, integers) and factor, offset
(doubles).

:func:`check_ssv` checks exactly these rules (the standard's schema is not shipped here); the
FMU's parameter names apply as they are (FMI-LS-REF: a parameter set applies as if bound
without prefix), so ``c_C_V[2]`` is a parameter name like ``zeta``.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from xml.sax.saxutils import quoteattr

SSV_NS = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
SSC_NS = "http://ssp-standard.org/SSP1/SystemStructureCommon"
TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration", "Binary")
BASE_UNIT_EXPONENTS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
# version and name (§6.1), id and description (§4.1), the top-level meta data (§4.2)
SET_ATTRIBUTES = (
    "version",
    "name",
    "id",
    "description",
    "author",
    "fileversion",
    "copyright",
    "license",
    "generationTool",
    "generationDateAndTime",
)
_INT = re.compile(r"^[+-]?[0-9]+$")
_DOUBLE = re.compile(r"^([+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?|[+-]?INF|NaN)$")


class SsvError(ValueError):
    """An .ssv that breaks SSP 1.0; the message lists every problem found."""


def _fmt_real(x: float) -> str:
    # xs:double lexical form; repr round-trips exactly
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "INF" if x > 0 else "-INF"
    return repr(float(x))


def ssv_text(name: str, values: dict, info=None, description: str | None = None) -> str:
    """The .ssv text of ``values`` (FMU name → value). With ``info`` (an :class:`FmuInfo`),
    each value is typed as the FMU declares it and Reals carry the FMU's unit, defined in
    ``ssv:Units`` from the modelDescription's unit definitions."""
    units: dict[str, dict] = {}
    lines = []
    for n, v in values.items():
        var = info.vars.get(n) if info is not None else None
        typ = var.type if var is not None else _type_of(v)
        attrs = ""
        if typ == "Real":
            text = _fmt_real(float(v))
            unit = _unit_of(info, n) if info is not None else None
            if unit:
                units[unit] = _base_unit(info, unit)
                attrs = f" unit={quoteattr(unit)}"
        elif typ == "Integer":
            if float(v) != int(v):
                raise ValueError(f"{n} is an Integer, got {v!r}")
            text = str(int(v))
        elif typ == "Boolean":
            text = "true" if (v if isinstance(v, bool) else str(v).lower() in ("1", "true")) else "false"
        else:
            typ, text = "String", str(v)
        lines.append(
            f"    <ssv:Parameter name={quoteattr(n)}><ssv:{typ} value={quoteattr(text)}{attrs}/></ssv:Parameter>"
        )
    desc = f" description={quoteattr(description)}" if description else ""
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ssv:ParameterSet xmlns:ssv="{SSV_NS}" xmlns:ssc="{SSC_NS}" version="1.0" name={quoteattr(name)}{desc}>',
        "  <ssv:Parameters>",
        *lines,
        "  </ssv:Parameters>",
    ]
    if units:
        out.append("  <ssv:Units>")
        for u, base in units.items():
            battrs = "".join(f" {k}={quoteattr(str(val))}" for k, val in base.items())
            out.append(f"    <ssc:Unit name={quoteattr(u)}><ssc:BaseUnit{battrs}/></ssc:Unit>")
        out.append("  </ssv:Units>")
    out.append("</ssv:ParameterSet>")
    return "\n".join(out) + "\n"


def write_ssv(path, name: str, values: dict, info=None, description: str | None = None) -> Path:
    """Write ``values`` as an .ssv and check what was written (:func:`check_ssv`)."""
    text = ssv_text(name, values, info, description)
    check_ssv(text.encode("utf-8"))
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text, encoding="utf-8")
    return p


def _type_of(v) -> str:
    if isinstance(v, bool):
        return "Boolean"
    if isinstance(v, int):
        return "Integer"
    if isinstance(v, float):
        return "Real"
    return "String"


def _unit_of(info, name: str) -> str | None:
    for v in info.md.modelVariables:
        if v.name == name:
            u = getattr(v, "unit", None) or (getattr(v.declaredType, "unit", None) if v.declaredType else None)
            return u or None
    return None


def _base_unit(info, unit: str) -> dict:
    for u in info.md.unitDefinitions:
        if u.name == unit and u.baseUnit is not None:
            b = u.baseUnit
            d = {k: int(getattr(b, k)) for k in BASE_UNIT_EXPONENTS if getattr(b, k, 0)}
            if getattr(b, "factor", 1.0) != 1.0:
                d["factor"] = _fmt_real(b.factor)
            if getattr(b, "offset", 0.0) != 0.0:
                d["offset"] = _fmt_real(b.offset)
            return d
    return {}


def check_ssv(data: bytes | str | Path) -> None:
    """Raise :class:`SsvError` listing every way ``data`` (bytes, or a path) breaks SSP 1.0."""
    from lxml import etree

    if isinstance(data, (str, Path)) and not str(data).lstrip().startswith("<"):
        data = Path(data).read_bytes()
    if isinstance(data, str):
        data = data.encode("utf-8")
    try:
        root = etree.fromstring(data, etree.XMLParser(resolve_entities=False, no_network=True))
    except etree.XMLSyntaxError as e:
        raise SsvError(f"not well-formed XML: {e}") from None
    problems = []
    enc = root.getroottree().docinfo.encoding
    if enc and enc.upper() not in ("UTF-8", "UTF8"):
        problems.append(f"encoding is {enc}, SSP requires UTF-8")
    q = lambda ns, tag: f"{{{ns}}}{tag}"  # noqa: E731
    if root.tag != q(SSV_NS, "ParameterSet"):
        raise SsvError(f"root element is {root.tag}, expected ssv:ParameterSet in {SSV_NS}")
    if root.get("version") != "1.0":
        problems.append(f"ParameterSet version is {root.get('version')!r}, must be '1.0'")
    if not root.get("name"):
        problems.append("ParameterSet has no name")
    for k in root.attrib:
        if k not in SET_ATTRIBUTES:
            problems.append(f"unknown ParameterSet attribute {k!r}")
    kids = [c for c in root if isinstance(c.tag, str)]
    order = [q(SSV_NS, "Parameters"), q(SSV_NS, "Enumerations"), q(SSV_NS, "Units"), q(SSV_NS, "Annotations")]
    pos = -1
    for c in kids:
        if c.tag not in order:
            problems.append(f"unexpected element {c.tag} in ParameterSet")
            continue
        k = order.index(c.tag)
        if k <= pos:
            problems.append(f"{etree.QName(c).localname} out of order or repeated")
        pos = k
    params = root.find(q(SSV_NS, "Parameters"))
    if params is None:
        problems.append("ParameterSet has no Parameters element")
        params = []
    units_el = root.find(q(SSV_NS, "Units"))
    units = set()
    if units_el is not None:
        for u in units_el:
            if not isinstance(u.tag, str):
                continue
            if u.tag != q(SSC_NS, "Unit"):
                problems.append(f"unexpected element {u.tag} in Units")
                continue
            un = u.get("name")
            if not un:
                problems.append("a Unit has no name")
            elif un in units:
                problems.append(f"unit {un!r} defined twice")
            units.add(un)
            bases = [b for b in u if isinstance(b.tag, str)]
            if len(bases) != 1 or bases[0].tag != q(SSC_NS, "BaseUnit"):
                problems.append(f"unit {un!r} needs exactly one ssc:BaseUnit")
                continue
            for k, val in bases[0].attrib.items():
                if k in BASE_UNIT_EXPONENTS:
                    if not _INT.match(val):
                        problems.append(f"unit {un!r}: exponent {k}={val!r} is not an integer")
                elif k in ("factor", "offset"):
                    if not _DOUBLE.match(val):
                        problems.append(f"unit {un!r}: {k}={val!r} is not a double")
                else:
                    problems.append(f"unit {un!r}: unknown BaseUnit attribute {k!r}")
    seen = set()
    for p in params:
        if not isinstance(p.tag, str):
            continue
        if p.tag != q(SSV_NS, "Parameter"):
            problems.append(f"unexpected element {p.tag} in Parameters")
            continue
        n = p.get("name")
        if not n:
            problems.append("a Parameter has no name")
        elif n in seen:
            problems.append(f"parameter {n!r} given twice (names must be unique)")
        seen.add(n)
        typed = [c for c in p if isinstance(c.tag, str) and c.tag != q(SSV_NS, "Annotations")]
        if len(typed) != 1 or typed[0].tag not in [q(SSV_NS, t) for t in TYPES]:
            problems.append(f"parameter {n!r} needs exactly one of {', '.join(TYPES)}")
            continue
        t = etree.QName(typed[0]).localname
        val = typed[0].get("value")
        if val is None and t != "Binary":
            problems.append(f"parameter {n!r}: {t} has no value")
            continue
        if t == "Real":
            if not _DOUBLE.match(val.strip()):
                problems.append(f"parameter {n!r}: {val!r} is not a double")
            unit = typed[0].get("unit")
            if unit is not None and unit not in units:
                problems.append(f"parameter {n!r}: unit {unit!r} is not defined in Units")
        elif t == "Integer":
            if not _INT.match(val.strip()) or not (-(2**31) <= int(val) < 2**31):
                problems.append(f"parameter {n!r}: {val!r} is not a 32-bit integer")
        elif t == "Boolean":
            if val.strip() not in ("true", "false", "1", "0"):
                problems.append(f"parameter {n!r}: {val!r} is not a boolean")
    if problems:
        raise SsvError("not a valid SSP 1.0 parameter set: " + "; ".join(problems))


def read_ssv(path) -> dict:
    """The values of an .ssv (checked first): name → float, int, bool or str."""
    from lxml import etree

    data = Path(path).read_bytes()
    try:
        check_ssv(data)
    except SsvError as e:
        raise SsvError(f"{path}: {e}") from None
    root = etree.fromstring(data)
    out = {}
    for p in root.find(f"{{{SSV_NS}}}Parameters"):
        if not isinstance(p.tag, str):
            continue
        typed = [c for c in p if isinstance(c.tag, str)][0]
        t, val = etree.QName(typed).localname, typed.get("value")
        if t == "Real":
            out[p.get("name")] = float(val)
        elif t == "Integer":
            out[p.get("name")] = int(val)
        elif t == "Boolean":
            out[p.get("name")] = val.strip() in ("true", "1")
        else:
            out[p.get("name")] = val
    return out


def parameter_set(path, info) -> dict:
    """An .ssv's values for the FMU described by ``info``: every name must be one of its
    parameters (a typo would otherwise be silently ignored)."""
    values = read_ssv(path)
    bad = [n for n in values if n not in info.vars or info.vars[n].causality != "parameter"]
    if bad:
        raise KeyError(f"{path}: not parameters of the FMU: {', '.join(bad)}")
    return values
