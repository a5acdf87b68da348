"""The packaged FMU as a file: FMPy's validation, the zip layout FMI 2.0 §2.3 asks for, and
what the archive carries. None of this loads the binary."""

import csv
import io
import struct
import zipfile

from fmpy.validation import validate_fmu
from support import ROOT
from test_platforms import binary_entries

ENTRIES = {
    "modelDescription.xml",
    "model.png",
    "documentation/index.html",
    "documentation/default_experiment.png",
    "extra/reference/default_experiment.csv",
    # FMI-LS-REF: the shipped parameter sets and their manifest (tests/fmpy/test_parameter_sets.py)
    "extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml",
    "extra/org.fmi-standard.fmi-ls-ref/paper.ssv",
    "extra/org.fmi-standard.fmi-ls-ref/mass-removed.ssv",
} | binary_entries()


def test_fmpy_finds_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_zip_entries_are_as_the_standard_wants(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        infos = z.infolist()
    assert {i.filename for i in infos} == ENTRIES
    for i in infos:
        assert "\\" not in i.filename and not i.filename.startswith(("/", "."))
        assert i.compress_type in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED), i.filename
        # version needed to extract <= 2.0: no zip64, no other compression
        assert i.extract_version <= 20, (i.filename, i.extract_version)
        assert not i.is_dir()


def test_no_zip64_records(fmu_path):
    data = open(fmu_path, "rb").read()
    # zip64 end of central directory record / locator signatures
    assert struct.pack("<I", 0x06064B50) not in data
    assert struct.pack("<I", 0x07064B50) not in data


def test_model_description_is_the_committed_one(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        packed = z.read("modelDescription.xml").decode("utf-8")
    committed = (ROOT / "modelDescription" / "modelDescription.xml").read_text("utf-8")
    assert packed == committed


def test_icon_is_a_png_and_docs_show_the_plot(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        assert z.read("model.png")[:8] == b"\x89PNG\r\n\x1a\n"
        assert z.read("documentation/default_experiment.png")[:8] == b"\x89PNG\r\n\x1a\n"
        html = z.read("documentation/index.html").decode("utf-8")
    assert 'src="default_experiment.png"' in html
    assert "<code>theta_tip</code>" in html


def test_reference_result_has_every_output(fmu_path, md):
    with zipfile.ZipFile(fmu_path) as z:
        text = z.read("extra/reference/default_experiment.csv").decode("utf-8")
    rows = list(csv.reader(io.StringIO(text)))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert rows[0] == ["time", "U"] + outputs
    assert len(rows) == 1 + 2001
    assert float(rows[1][0]) == 0.0 and float(rows[-1][0]) == 20.0
