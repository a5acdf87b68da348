"""FMU state through FMPy's FMU2Slave: getFMUstate/setFMUstate and serializeFMUstate/
deSerializeFMUstate continue bit for bit — in the same instance, in another instance and
in another process; bytes that are not a state of this FMU are refused."""

import json
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract
from fmpy.fmi1 import FMICallException
from support import AMPLITUDE, ROOT, new_slave, outputs, square_wave

H = 0.01


def start(fmu, vrs):
    fmu.setupExperiment(tolerance=1e-6, startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vrs["U"]], [AMPLITUDE])
    fmu.exitInitializationMode()


def run(fmu, vrs, out_vrs, t0, n):
    """n steps of H from t0 with the square wave (switch at 5 s); every output after each."""
    rows = []
    t = t0
    for k in range(n):
        fmu.setReal([vrs["U"]], [float(square_wave(t))])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        t = t0 + (k + 1) * H
        rows.append(fmu.getReal(out_vrs))
    return np.array(rows)


@pytest.fixture
def saved(md, vrs, unzipdir):
    """An instance stepped to 3 s, its state there (handle and bytes), and the run 3 s -> 8 s."""
    out_vrs = [vrs[n] for n in outputs(md)]
    fmu = new_slave(md, unzipdir)
    start(fmu, vrs)
    run(fmu, vrs, out_vrs, 0.0, 300)
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    first = run(fmu, vrs, out_vrs, 3.0, 500)
    yield fmu, state, blob, first, out_vrs
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()


def test_set_state_continues_bit_for_bit(saved, vrs):
    fmu, state, _, first, out_vrs = saved
    fmu.setFMUstate(state)
    again = run(fmu, vrs, out_vrs, 3.0, 500)
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))


def test_deserialized_state_continues_bit_for_bit(saved, vrs):
    fmu, _, blob, first, out_vrs = saved
    restored = fmu.deSerializeFMUstate(blob)
    fmu.setFMUstate(restored)
    again = run(fmu, vrs, out_vrs, 3.0, 500)
    fmu.freeFMUstate(restored)
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))


def test_state_moves_to_another_instance(saved, md, vrs, fmu_path, tmp_path):
    _, _, blob, first, out_vrs = saved
    other_dir = extract(fmu_path, unzipdir=str(tmp_path / "other"))
    other = new_slave(md, other_dir, name="other")
    start(other, vrs)  # a different history: it is at t = 0, the state says 3 s
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    again = run(other, vrs, out_vrs, 3.0, 500)
    other.freeFMUstate(restored)
    other.terminate()
    other.freeInstance()
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))


CHILD = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from fmpy import extract, read_model_description
from support import new_slave, outputs
import test_fmu_state as t
md = read_model_description(sys.argv[2])
vrs = {v.name: v.valueReference for v in md.modelVariables}
fmu = new_slave(md, extract(sys.argv[2], unzipdir=sys.argv[3]))
t.start(fmu, vrs)
state = fmu.deSerializeFMUstate(open(sys.argv[4], "rb").read())
fmu.setFMUstate(state)
rows = t.run(fmu, vrs, [vrs[n] for n in outputs(md)], 3.0, 500)
print(json.dumps(rows.view(np.uint64).tolist()))
"""


def test_state_moves_to_another_process(saved, fmu_path, tmp_path):
    _, _, blob, first, _ = saved
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(blob)
    p = subprocess.run(
        [sys.executable, "-c", CHILD, str(ROOT / "tests" / "fmpy"), fmu_path, str(tmp_path / "child"), str(state_file)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr
    again = np.array(json.loads(p.stdout.strip().splitlines()[-1]), dtype=np.uint64)
    assert np.array_equal(first.view(np.uint64), again)


@pytest.mark.parametrize("damage", ["flip", "truncate", "empty", "foreign"])
def test_damaged_bytes_are_refused(md, vrs, unzipdir, saved, damage):
    _, _, blob, _, _ = saved
    if damage == "flip":
        bad = bytearray(blob)
        bad[len(bad) // 2] ^= 0x40
        bad = bytes(bad)
    elif damage == "truncate":
        bad = blob[: len(blob) - 7]
    elif damage == "empty":
        bad = b"\0"
    else:
        bad = b"not an FMU state of TrilayerActuator".ljust(len(blob), b"\0")
    fmu = new_slave(md, unzipdir, name="victim")
    start(fmu, vrs)
    with pytest.raises(FMICallException):
        fmu.deSerializeFMUstate(bad)
    fmu.freeInstance()
