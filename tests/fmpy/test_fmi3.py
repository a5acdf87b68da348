"""The FMI 3.0 FMU (target/fmu/TrilayerActuator-fmi3.fmu, or $TRILAYER_FMU3) as FMPy sees
it: validate_fmu (FMI 3.0 schema and rules) finds no problem, the model description says
what the FMU does (Co-Simulation, FMU state, no input interpolation, `time` independent),
the variables are the FMI 2.0 FMU's, each platform's library is in its FMI 3.0 folder, and
simulate_fmu of the default experiment gives exactly the FMI 2.0 FMU's result."""

import os
import pathlib
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu, supported_platforms
from fmpy.validation import validate_fmu
from support import FMU, INTERVAL, STOP, outputs, signals

FMU3 = pathlib.Path(os.environ.get("TRILAYER_FMU3", FMU.with_name(FMU.stem + "-fmi3.fmu")))

# FMI 3.0 folder -> (platform built by `cargo fmu package`, extension, first bytes)
FOLDERS = {
    "x86_64-linux": ("linux64", "so", b"\x7fELF"),
    "aarch64-linux": ("aarch64-linux", "so", b"\x7fELF"),
    "x86_64-windows": ("win64", "dll", b"MZ"),
    "x86_64-darwin": ("darwin64", "dylib", b"\xcf\xfa\xed\xfe"),
    "aarch64-darwin": ("darwin64", "dylib", b"\xcf\xfa\xed\xfe"),
}


@pytest.fixture(scope="module")
def fmu3():
    if not FMU3.is_file():
        pytest.fail(f"{FMU3} does not exist: run `cargo fmu package` first")
    return str(FMU3)


@pytest.fixture(scope="module")
def md3(fmu3):
    return read_model_description(fmu3)


def expected_folders():
    listed = os.environ.get("TRILAYER_FMU3_PLATFORMS")
    built = listed.split(",") if listed else ["linux64", "win64", "darwin64", "aarch64-linux"]
    return sorted(f for f, (p, _, _) in FOLDERS.items() if p in built)


def test_fmpy_validates_the_fmi3_fmu(fmu3):
    assert validate_fmu(fmu3) == []


def test_the_model_description_is_fmi3_co_simulation(md3, md):
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md.guid  # the same interface
    cs = md3.coSimulation  # FMPy keeps its FMI 2.0 attribute names for both versions
    assert cs.modelIdentifier == "TrilayerActuator"
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canHandleVariableCommunicationStepSize
    assert not cs.hasEventMode
    assert md3.modelExchange.modelIdentifier == cs.modelIdentifier  # ME beside CS
    assert md3.scheduledExecution is None
    with zipfile.ZipFile(FMU3) as z:
        xml = z.read("modelDescription.xml").decode()
    assert "canInterpolateInputs" not in xml


def test_the_variables_are_the_fmi2_fmus_plus_time(md3, md):
    v2 = [(v.name, v.valueReference, v.causality, v.start) for v in md.modelVariables]
    v3 = [(v.name, v.valueReference, v.causality, v.start) for v in md3.modelVariables if v.name != "time"]
    assert v3 == v2
    (time,) = [v for v in md3.modelVariables if v.name == "time"]
    assert time.causality == "independent" and time.type == "Float64"
    types = {v.type for v in md3.modelVariables}
    assert types == {"Float64", "Int32", "Boolean"}
    assert [u.variable.name for u in md3.outputs] == outputs(md)


def test_each_library_is_in_its_fmi3_folder_in_its_format(fmu3):
    want = expected_folders()
    with zipfile.ZipFile(fmu3) as z:
        binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
        assert binaries == [f"binaries/{f}/TrilayerActuator.{FOLDERS[f][1]}" for f in want]
        for f in want:
            data = z.read(f"binaries/{f}/TrilayerActuator.{FOLDERS[f][1]}")
            assert data.startswith(FOLDERS[f][2]), f
        # the darwin slices are thin: x86-64 (CPU type 0x01000007) and arm64 (0x0100000c)
        for f, cpu in [("x86_64-darwin", 0x01000007), ("aarch64-darwin", 0x0100000C)]:
            if f in want:
                data = z.read(f"binaries/{f}/TrilayerActuator.dylib")
                assert int.from_bytes(data[4:8], "little") == cpu, f
    # FMPy names the FMI 3.0 folders by their FMI 2.0 names where there is one
    if "x86_64-linux" in want:
        assert "linux64" in supported_platforms(fmu3)


@pytest.fixture(scope="module")
def results(fmu_path, md, fmu3):
    t = np.array([0.0, 5.0, 5.0, 10.0, 10.0, 15.0, 15.0, 20.0])
    u = np.array([1.1, 1.1, -1.1, -1.1, 1.1, 1.1, -1.1, -1.1])

    def run(f):
        return simulate_fmu(f, stop_time=STOP, output_interval=INTERVAL, input=signals(t, u), output=outputs(md))

    return run(fmu_path), run(fmu3)


def test_fmpy_simulation_equals_the_fmi2_fmus_exactly(results, md):
    r2, r3 = results
    assert len(r3) == len(r2) == 2001
    np.testing.assert_array_equal(r3["time"], r2["time"])
    for name in outputs(md):
        assert np.array_equal(r3[name], r2[name]), name
