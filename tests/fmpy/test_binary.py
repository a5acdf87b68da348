"""The packaged binary itself: binaries/linux64/TrilayerActuator.so, loaded with dlopen
(ctypes.CDLL) straight from the unzipped FMU, resolves every function of FMI 2.0
common + Co-Simulation (the list below, transcribed from fmi2FunctionTypes.h), and reports
the version and platform the standard asks."""

import ctypes
import os

FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate
fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def test_the_list_names_each_function_once():
    assert len(set(FMI2_FUNCTIONS)) == len(FMI2_FUNCTIONS)


def test_packaged_so_resolves_every_function(unzipdir):
    so = os.path.join(unzipdir, "binaries", "linux64", "TrilayerActuator.so")
    lib = ctypes.CDLL(so, mode=os.RTLD_NOW | os.RTLD_LOCAL)
    missing = [name for name in FMI2_FUNCTIONS if not hasattr(lib, name)]
    assert missing == []
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    lib.fmi2GetTypesPlatform.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"
    assert lib.fmi2GetTypesPlatform() == b"default"
