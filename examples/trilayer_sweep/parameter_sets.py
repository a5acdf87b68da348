"""The parameter sets shipped in the FMU, laid out by the FMI layered standard for related
files (FMI-LS-REF 1.0.0-alpha.1): ``extra/org.fmi-standard.fmi-ls-ref/`` holds
``fmi-ls-manifest.xml``, which names each file, its MIME type and its role, and the .ssv
files; the default experiment's reference result stays where it is
(``extra/reference/default_experiment.csv``) and the manifest points at it by a relative URI.

``cargo fmu package`` runs ``python -m trilayer_sweep.parameter_sets --model-description
modelDescription/modelDescription.xml --out DIR`` and packs what it writes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

from .fmu import FmuInfo
from .ssp import write_ssv

LS_REF_DIR = "extra/org.fmi-standard.fmi-ls-ref"
REFERENCE_RESULT = "../reference/default_experiment.csv"  # relative to LS_REF_DIR

# name → (file, description, changes from the FMU's start values); docs/model.md defines them
SETS = {
    "paper": ("paper.ssv", "The paper's parameters (the FMU's start values)", {}),
    "mass-removed": (
        "mass-removed.ssv",
        "The paper's parameters with the inertia dropped (massless = true, Fig. 14b)",
        {"massless": True},
    ),
}


def set_values(info: FmuInfo, name: str) -> dict:
    """Every parameter of the FMU with its value in the named set."""
    _, _, changes = SETS[name]
    values = {n: info.start(n) for n in info.parameters}
    values.update(changes)
    return values


def manifest_text() -> str:
    rel = [
        (
            "application/x-ssp-parameter-set",
            f,
            "parameter",
            desc,
        )
        for f, desc, _ in SETS.values()
    ]
    rel.append(("text/csv", REFERENCE_RESULT, "result", "Reference result of the default experiment (paper set)"))
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<fmiReferences xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"',
        '    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"',
        '    fmi-ls:fmi-ls-version="1.0.0-alpha.1"',
        '    fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">',
    ]
    for typ, src, role, desc in rel:
        lines.append(
            f"  <Related type={quoteattr(typ)} source={quoteattr(src)} role={quoteattr(role)}"
            f" description={quoteattr(desc)}/>"
        )
    lines.append("</fmiReferences>")
    return "\n".join(lines) + "\n"


def write_all(model_description, out_dir) -> list[Path]:
    """Write the manifest and every set into ``out_dir``; returns the files written."""
    info = FmuInfo(model_description)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, (fname, desc, _) in SETS.items():
        written.append(write_ssv(out / fname, name, set_values(info, name), info, desc))
    m = out / "fmi-ls-manifest.xml"
    m.write_text(manifest_text(), encoding="utf-8")
    written.append(m)
    return written


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m trilayer_sweep.parameter_sets", description=__doc__.split("\n\n")[0])
    p.add_argument("--model-description", required=True, help="modelDescription.xml (or an .fmu)")
    p.add_argument("--out", required=True, help="directory to write the manifest and the .ssv files into")
    a = p.parse_args(argv)
    for f in write_all(a.model_description, a.out):
        print(f"    wrote {f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
