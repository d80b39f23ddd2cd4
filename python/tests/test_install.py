"""`cmake --install` puts an importable package under a prefix: a fresh interpreter that sees
only the installed copy (not the build folder) imports it and steps an episode."""
import os
import shutil
import subprocess
import sys

import pytest

from conftest import BINARY, FRONTAL


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not on PATH")
def test_cmake_install_gives_an_importable_package(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BINARY), "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "socnav" / "__init__.py").is_file()
    code = ("import socnav, sys; "
            f"assert {str(BINARY / 'python')!r} not in sys.path; "
            f"env = socnav.Env({str(FRONTAL)!r}, render=False); env.reset(); "
            "print(socnav.__file__, env.step((0.5, 0.0))[4]['t'])")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True,
                         env=env, cwd=tmp_path)
    path, t = out.stdout.split()
    assert path.startswith(str(site)) and float(t) == pytest.approx(0.5)


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not on PATH")
def test_cmake_install_gives_socnav_and_its_model_helper(tmp_path):
    """bin/socnav finds bin/socnav-model next to itself for model commands (docs/startup.md)."""
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BINARY), "--prefix", str(prefix)], check=True,
                   capture_output=True)
    socnav = prefix / "bin" / "socnav"
    assert socnav.is_file() and (prefix / "bin" / "socnav-model").is_file()
    out = subprocess.run([str(socnav), "--version"], check=True, capture_output=True, text=True)
    assert out.stdout.startswith("socnav")
    out = subprocess.run([str(socnav), "eval-model", "--help"], check=True, capture_output=True,
                         text=True, cwd=tmp_path)
    assert "--model" in out.stdout
