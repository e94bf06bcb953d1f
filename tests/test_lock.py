"""The lock (requirements/*.txt) is what is installed, and pyproject.toml's ranges admit it.

Every install path (scripts/install.sh, used by scripts/run_paper.sh, scripts/test.sh and .ci/run)
installs the exact, hash-checked versions of requirements/; these tests fail when the environment
running them has drifted from the lock (a package upgraded by hand, a lock edited without
reinstalling, a pin missing), so a drift is caught in CI rather than by a user.  The lock is
refreshed with ``bash scripts/lock.sh`` (docs/contributing.md).
"""

from __future__ import annotations

import json
import re
import subprocess
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.markers import Marker
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
LOCKS = ROOT / "requirements"
#: A pinned line of a lock file: ``name==version`` and an optional ``; marker``.
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)\s*(?:;\s*([^\\]+?))?\s*\\?$")


def read_lock(path: Path) -> dict[str, tuple[str, str | None]]:
    """``{canonical name: (version, marker or None)}`` of the pins in one lock file."""
    pins: dict[str, tuple[str, str | None]] = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        match = _PIN.match(line)
        if match:
            name, version, marker = match.groups()
            pins[canonicalize_name(name)] = (version, marker)
    return pins


def applicable(pins: dict[str, tuple[str, str | None]],
               environment: dict[str, str] | None = None) -> dict[str, str]:
    """The pins whose environment marker holds here (or in ``environment``)."""
    return {name: version for name, (version, marker) in pins.items()
            if marker is None or Marker(marker).evaluate(environment)}


def drift(expected: dict[str, str], installed: dict[str, str | None]) -> list[str]:
    """One line per package whose installed version is not the locked one."""
    return [f"{name}: locked {want}, installed {installed.get(name) or 'nothing'}"
            for name, want in sorted(expected.items()) if installed.get(name) != want]


def installed_here(names) -> dict[str, str | None]:
    found: dict[str, str | None] = {}
    for name in names:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = None
    return found


def _fix_hint(env: str, lock: str) -> str:
    return (f"the {env} environment differs from requirements/{lock}.txt: reinstall it with "
            f"scripts/install.sh, or refresh the lock with scripts/lock.sh and commit it")


def test_this_environment_is_the_dev_lock():
    expected = applicable(read_lock(LOCKS / "dev.txt") | read_lock(LOCKS / "bootstrap.txt"))
    problems = drift(expected, installed_here(expected))
    assert not problems, _fix_hint("test", "dev") + ":\n" + "\n".join(problems)


#: Run by the reference interpreter (which may lack ``packaging``): its PEP 508 marker
#: environment and the installed version of each name in argv[1].
_REF_PROBE = """
import json, os, platform, sys
from importlib import metadata
versions = {}
for name in json.loads(sys.argv[1]):
    try:
        versions[name] = metadata.version(name)
    except metadata.PackageNotFoundError:
        versions[name] = None
info = sys.implementation.version
env = {"implementation_name": sys.implementation.name,
       "implementation_version": f"{info.major}.{info.minor}.{info.micro}",
       "os_name": os.name, "platform_machine": platform.machine(),
       "platform_release": platform.release(), "platform_system": platform.system(),
       "platform_version": platform.version(),
       "python_full_version": platform.python_version(),
       "platform_python_implementation": platform.python_implementation(),
       "python_version": ".".join(platform.python_version_tuple()[:2]),
       "sys_platform": sys.platform}
print(json.dumps({"env": env, "versions": versions}))
"""


def _reference_helper():
    """tests/reference/fuzzylite_ref.py, imported by path (tests are not a package)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "uucv_fuzzylite_ref", ROOT / "tests" / "reference" / "fuzzylite_ref.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.reference
def test_reference_environment_is_the_reference_lock():
    python = _reference_helper().reference_python()
    if not python.exists():
        pytest.fail(f"reference interpreter {python} missing (bash scripts/test.sh makes it)")
    pins = read_lock(LOCKS / "reference.txt") | read_lock(LOCKS / "bootstrap.txt")
    done = subprocess.run([str(python), "-c", _REF_PROBE, json.dumps(sorted(pins))],
                          capture_output=True, text=True, timeout=60, check=True)
    probe = json.loads(done.stdout)
    expected = applicable(pins, probe["env"])
    problems = drift(expected, probe["versions"])
    assert not problems, _fix_hint("reference", "reference") + ":\n" + "\n".join(problems)


def test_a_changed_pin_is_reported(tmp_path):
    """The check itself: move one pin of the real lock and it must name that package."""
    lock = (LOCKS / "dev.txt").read_text(encoding="utf-8")
    numpy_version = read_lock(LOCKS / "dev.txt")["numpy"][0]
    changed = tmp_path / "dev.txt"
    changed.write_text(lock.replace(f"numpy=={numpy_version}", "numpy==1.0.0"), encoding="utf-8")
    expected = applicable(read_lock(changed))
    problems = drift(expected, installed_here(expected))
    assert problems == [f"numpy: locked 1.0.0, installed {metadata.version('numpy')}"]


def _project() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def _declared_requirements() -> list[Requirement]:
    project = _project()
    reqs = [Requirement(r) for r in project["dependencies"]]
    for extra in project["optional-dependencies"].values():
        reqs += [Requirement(r) for r in extra]
    return reqs


def test_every_declared_dependency_is_locked_within_its_range():
    pins = applicable(read_lock(LOCKS / "dev.txt"))
    for req in _declared_requirements():
        name = canonicalize_name(req.name)
        assert name in pins, f"{req.name} is in pyproject.toml but not in requirements/dev.txt"
        assert req.specifier.contains(pins[name], prereleases=True), (
            f"pyproject.toml allows {req} but the lock has {pins[name]}: refresh the lock")


def test_runtime_lock_agrees_with_the_dev_lock():
    """The README's main command and the tests install the same versions of what they share."""
    main, dev = read_lock(LOCKS / "main.txt"), read_lock(LOCKS / "dev.txt")
    assert main, "requirements/main.txt has no pins"
    different = {n: (v, dev.get(n)) for n, v in main.items() if dev.get(n) != v}
    assert not different, f"main.txt and dev.txt disagree: {different}"
    runtime = {canonicalize_name(Requirement(r).name) for r in _project()["dependencies"]}
    assert runtime <= set(main), f"missing from main.txt: {runtime - set(main)}"


def test_rerun_is_bounded_to_one_minor_version():
    """rerun's API and .rrd format change with every minor release (its docs: viewer == SDK)."""
    (rerun,) = [r for r in _declared_requirements() if canonicalize_name(r.name) == "rerun-sdk"]
    uppers = [Version(s.version) for s in rerun.specifier if s.operator in ("<", "<=")]
    lowers = [Version(s.version) for s in rerun.specifier if s.operator in (">=", "==", "~=")]
    assert uppers and lowers, f"rerun-sdk needs a lower and an upper bound, has {rerun}"
    low, high = max(lowers), min(uppers)
    assert (high.major, high.minor) <= (low.major, low.minor + 1), rerun


def test_every_install_path_uses_the_lock():
    """No script installs from a range: each goes through scripts/install.sh or a lock file."""
    for script in [ROOT / ".ci/run", *sorted((ROOT / "scripts").glob("*.sh"))]:
        text = script.read_text(encoding="utf-8")
        for line in text.splitlines():
            if "pip" in line and " install" in line and not line.lstrip().startswith("#"):
                assert "--require-hashes" in line or "-e ." in line or "lock-tool" in line, (
                    f"{script.relative_to(ROOT)}: installs outside the lock: {line.strip()}")
