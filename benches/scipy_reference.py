"""Wall time of scipy's BDF on the independent reference model of the tests
(tests/reference/, written from docs/model.md alone) for the default experiment: n = 5,
±1.1 V square wave at 0.1 Hz from +1.1 V, 20 s, rtol 1e-6, one integration per half period
(as the FMU's 4 do_steps). Prints `scipy_bdf_ms <median> steps <nfev>` for `cargo fmu bench`.

Usage: python benches/scipy_reference.py [repeats]
"""

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from reference.params import RefParams  # noqa: E402
from reference.simulate import simulate  # noqa: E402


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    segments = [(5.0 * k, 5.0 * (k + 1), 1.1 if k % 2 == 0 else -1.1) for k in range(4)]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        simulate(RefParams(), segments, [5.0, 10.0, 15.0, 20.0], rtol=1e-6, method="BDF")
        times.append(time.perf_counter() - t0)
    times.sort()
    print(f"scipy_bdf_ms {1e3 * times[len(times) // 2]:.1f}")


if __name__ == "__main__":
    main()
