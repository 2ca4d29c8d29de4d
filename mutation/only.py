"""Narrow a mutmut setup.cfg: ``only.py setup.cfg "<modules>" "<tests>"`` (either may be empty: keep the default).

Used by ``make mutation MUTATE="seadesign/thermal.py" MUTATION_TESTS="tests/test_r2_reference.py"``.
"""

import configparser
import sys

path, modules, tests = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
cfg = configparser.ConfigParser()
cfg.read(path)
if modules:
    cfg["mutmut"]["only_mutate"] = "\n" + "\n".join(modules)
if tests:
    cfg["mutmut"]["pytest_add_cli_args_test_selection"] = "\n" + "\n".join(tests)
with open(path, "w") as fh:
    cfg.write(fh)
