"""The FMU's platforms as an importer sees them: FMPy finds linux64, win64 and darwin64
(what `cargo fmu package` builds by default), each library in its FMI 2.0 folder with the
right file format, no folder FMI 2.0 does not define, and validate_fmu finds no problem.

`cargo fmu test` says which platforms it packaged in TRILAYER_FMU_PLATFORMS (fewer only
when it could not install a toolchain, which it reports, and never with CI=true)."""

import os
import zipfile

import pytest
from fmpy import supported_platforms
from fmpy.validation import validate_fmu

ALL = ["darwin64", "linux64", "win64"]
EXTENSION = {"darwin64": "dylib", "linux64": "so", "win64": "dll"}
# The first bytes of each platform's library: ELF, PE (MZ), universal Mach-O.
MAGIC = {"linux64": b"\x7fELF", "win64": b"MZ", "darwin64": b"\xca\xfe\xba\xbe"}


def expected_platforms():
    listed = os.environ.get("TRILAYER_FMU_PLATFORMS")
    return sorted(listed.split(",")) if listed else ALL


def binary_entries():
    return {f"binaries/{p}/TrilayerActuator.{EXTENSION[p]}" for p in expected_platforms()}


def test_fmpy_supports_every_packaged_platform(fmu_path):
    assert supported_platforms(fmu_path) == expected_platforms()


def test_in_ci_every_platform_is_packaged():
    if os.environ.get("CI") != "true":
        pytest.skip(
            "not in CI (CI is not 'true'): a local `cargo fmu test` may package fewer "
            f"platforms; it packaged {', '.join(expected_platforms())}"
        )
    assert expected_platforms() == ALL


def test_fmpy_validates_the_multi_platform_fmu(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_each_library_is_in_its_folder_in_its_format(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        binaries = {n for n in z.namelist() if n.startswith("binaries/")}
        assert binaries == binary_entries()
        for p in expected_platforms():
            data = z.read(f"binaries/{p}/TrilayerActuator.{EXTENSION[p]}")
            assert data[: len(MAGIC[p])] == MAGIC[p], p


def test_the_documentation_names_every_platform(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        html = z.read("documentation/index.html").decode()
    for p in expected_platforms():
        assert f"binaries/{p}/TrilayerActuator.{EXTENSION[p]}" in html, p
