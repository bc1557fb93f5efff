"""Numba's cache is deleted when a compiled source, or a package module such a source imports, changes
(contourwalk.config.jitcache): a cached entry point must not keep running the code of an edited inlined function."""

from __future__ import annotations

from pathlib import Path

from contourwalk.config import jitcache as _jitcache


def _package(root: Path) -> Path:
    pkg = root / "contourwalk"
    (pkg / "control" / "__pycache__").mkdir(parents=True)
    (pkg / "config").mkdir()
    (pkg / "app").mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "control" / "__init__.py").write_text("")
    (pkg / "config" / "__init__.py").write_text("")
    (pkg / "control" / "kernel.py").write_text(
        "from numba import njit\nfrom contourwalk.control.outputs import outputs\n"
        "from contourwalk.config import names\nfrom contourwalk.config.scenario_schema import File\n@njit(cache=True)\ndef f(x):\n    return outputs(x)\n")
    (pkg / "control" / "outputs.py").write_text("def outputs(x):\n    return x\n")  # inlined, no njit of its own
    (pkg / "config" / "names.py").write_text("ROWS = 9\n")
    (pkg / "config" / "scenario_schema.py").write_text("from pydantic import BaseModel\nclass File(BaseModel):\n    pass\n")
    (pkg / "app" / "cli.py").write_text("print('not compiled')\n")
    return pkg


def _caches(pkg: Path) -> list[Path]:
    cache = pkg / "control" / "__pycache__"
    files = [cache / "kernel.f-4.py311.nbi", cache / "kernel.f-4.py311.1.nbc"]
    for f in files:
        f.write_bytes(b"cached")
    return files


def test_the_compiled_set_follows_imports(tmp_path):
    pkg = _package(tmp_path)
    names = {f.relative_to(pkg).as_posix() for f in _jitcache.compiled_sources(pkg)}
    assert names == {"control/kernel.py", "control/outputs.py", "config/names.py", "config/__init__.py"}  # no schema


def test_an_edit_of_an_imported_module_deletes_the_cache_and_other_edits_do_not(tmp_path):
    pkg = _package(tmp_path)
    _jitcache.invalidate_stale(pkg)  # the first call writes the stamp
    files = _caches(pkg)
    assert _jitcache.invalidate_stale(pkg) == 0 and all(f.exists() for f in files)

    (pkg / "app" / "cli.py").write_text("print('changed, still not compiled')\n")
    assert _jitcache.invalidate_stale(pkg) == 0 and all(f.exists() for f in files)
    (pkg / "config" / "scenario_schema.py").write_text("from pydantic import BaseModel\nclass File(BaseModel):\n    x: int\n")
    assert _jitcache.invalidate_stale(pkg) == 0 and all(f.exists() for f in files)

    (pkg / "control" / "outputs.py").write_text("def outputs(x):\n    return 2 * x\n")
    assert _jitcache.invalidate_stale(pkg) == 2 and not any(f.exists() for f in files)

    files = _caches(pkg)  # compiled again from the new sources: kept until the next edit
    assert _jitcache.invalidate_stale(pkg) == 0 and all(f.exists() for f in files)
    (pkg / "config" / "names.py").write_text("ROWS = 10\n")
    assert _jitcache.invalidate_stale(pkg) == 2


def test_caches_of_unknown_sources_are_deleted(tmp_path):
    pkg = _package(tmp_path)
    files = _caches(pkg)  # no stamp: written by an unknown version of the sources
    assert _jitcache.invalidate_stale(pkg) == 2 and not any(f.exists() for f in files)


def test_the_installed_package_is_stamped_with_its_sources():
    stamp = _jitcache.PACKAGE / "__pycache__" / _jitcache.STAMP
    import contourwalk.hybrid  # noqa: F401  (runs the check)
    assert stamp.read_text().strip() == _jitcache.sources_hash()
