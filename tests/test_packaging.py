"""An installed tamp works outside the checkout: the wheel carries drake_models/ as package
data, and tamp finds its models there (through importlib.resources) and renders the scene."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tamp.sim.models import offline_environment


def _run(cmd: list[str], **kw: object) -> subprocess.CompletedProcess[str]:
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300, **kw)  # type: ignore[call-overload]
    assert r.returncode == 0, f"{cmd}\n{r.stdout}\n{r.stderr}"
    return r


@pytest.mark.slow
def test_the_wheel_installed_outside_the_checkout_renders_the_scene(
    tmp_path: Path, repo: Path
) -> None:
    wheels, site, work = tmp_path / "wheels", tmp_path / "site", tmp_path / "work"
    work.mkdir()
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    _run([*pip, "wheel", "--no-deps", "--no-build-isolation", "-w", str(wheels), str(repo)])
    (wheel,) = wheels.glob("tamp-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "tamp/drake_models/package.xml" in names
    assert "tamp/drake_models/scenarios/default.yaml" in names
    _run([*pip, "install", "--no-deps", "--target", str(site), str(wheel)])

    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env |= offline_environment(tmp_path / "cache") | {"PYTHONPATH": str(site)}
    where = _run(
        [
            sys.executable,
            "-c",
            "import tamp.sim.models as m; print(m.__file__); print(m.MODELS_DIR)",
        ],
        cwd=work,
        env=env,
    ).stdout.split()
    assert Path(where[0]).is_relative_to(site) and Path(where[1]) == site / "tamp" / "drake_models"
    out = work / "scene.png"
    r = _run([sys.executable, "-m", "tamp", "render", "-o", str(out)], cwd=work, env=env)
    assert "640x480" in r.stdout and out.stat().st_size > 10_000
