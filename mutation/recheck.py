"""Run chosen mutants of a finished ``make mutation`` against chosen tests: ``recheck.py DIR "TESTS" [STATUS ...]``.

``STATUS`` may also be ``@FILE``: the mutants named in FILE (one ``name: status`` line each, e.g. an earlier
recheck's survivors).

After a kill test is written, this checks it against the mutants that survived (or had no test)
without a second full mutmut run: the test files are copied into ``DIR/mutants/tests``, the
modules are imported once, and each mutant runs in a forked child (one at a time, one CPU) that
sets mutmut's active mutant and runs pytest on the tests. Exit code 0 of the child: the mutant
survived. Prints one line per mutant and the counts; the mutants come from ``DIR/results.txt``
(``STATUS`` defaults to ``survived`` and ``no tests``).

Example::

    python mutation/recheck.py /tmp/mut-affine "tests/test_mutation_kills.py"
"""

import os
import shutil
import sys

folder, tests = sys.argv[1], sys.argv[2].split()
wanted = set(sys.argv[3:]) or {"survived", "no tests"}
names = []
source = next((w[1:] for w in wanted if w.startswith("@")), os.path.join(folder, "results.txt"))
if source != os.path.join(folder, "results.txt"):
    wanted = {"survived"}
for line in open(source, encoding="utf-8"):
    if "__mutmut_" in line and ":" in line:
        name, status = (x.strip() for x in line.rsplit(":", 1))
        if status in wanted:
            names.append(name)
here = os.path.dirname(os.path.abspath(__file__))
mutants = os.path.join(folder, "mutants")
for t in tests:
    shutil.copy(os.path.join(here, "..", t), os.path.join(mutants, t))
for helper in ("tests/conftest.py", "tests/test_r2_reference.py"):
    shutil.copy(os.path.join(here, "..", helper), os.path.join(mutants, helper))
os.chdir(mutants)
sys.path[:0] = [mutants, os.path.join(mutants, "tests")]

import pytest  # noqa: E402
from mutmut.mutation.trampoline import set_mutant_under_test  # noqa: E402

args = ["-q", "-x", "-p", "no:randomly", "-p", "no:nbval", "-p", "no:cacheprovider", "-o", "addopts=", *tests]
set_mutant_under_test("")
pytest.main(["--collect-only", "-qq", *args])  # import everything once, run nothing
counts = {"killed": 0, "survived": 0}
for name in names:
    pid = os.fork()
    if pid == 0:
        set_mutant_under_test(name)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        os._exit(int(pytest.main(args)))
    _, status = os.waitpid(pid, 0)
    outcome = "survived" if os.waitstatus_to_exitcode(status) == 0 else "killed"
    counts[outcome] += 1
    print(f"{name}: {outcome}", flush=True)
print(f"rechecked {len(names)}: killed {counts['killed']}, survived {counts['survived']}")
