"""Validate an FMU with FMPy (XSD, variable names, model structure, start values,
causality/variability combinations, units, zip entry names). Exit code = number of
problems, like `fmpy validate`.

usage: python build/py/validate.py path/to/Model.fmu
"""

import sys

from fmpy.validation import validate_fmu


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    problems = validate_fmu(sys.argv[1])
    if problems:
        print(f"FMPy found {len(problems)} problem(s) in {sys.argv[1]}:", file=sys.stderr)
        for p in problems:
            print(f"  - {p}", file=sys.stderr)
        return len(problems)
    print(f"    FMPy validate_fmu: no problems found in {sys.argv[1]}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
