"""Runs docs/guide.md: every fenced block, in order, so that the guide cannot rot.

```bash blocks run with bash (-e -u -o pipefail), ```python blocks with this interpreter,
```toml file=NAME blocks are written to NAME; ```text blocks are not run. The working folder is
a temporary one holding links to the repository's examples/ and to the build folder as
build/release (EHMSPH_BUILD), with PYTHONPATH on the build's module.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "guide.md"
BUILD = Path(os.environ.get("EHMSPH_BUILD", ROOT / "build" / "release"))
FENCE = re.compile(r"^```(\w*)([^\n]*)\n(.*?)^```$", re.M | re.S)


def blocks():
    """(language, info, body, line) of every fenced block of the guide."""
    text = GUIDE.read_text()
    for m in FENCE.finditer(text):
        yield m.group(1), m.group(2).strip(), m.group(3), text.count("\n", 0, m.start()) + 1


def workspace(tmp):
    (tmp / "build").mkdir()
    (tmp / "build" / "release").symlink_to(BUILD.resolve())
    (tmp / "examples").symlink_to(ROOT / "examples")
    env = dict(os.environ, PYTHONPATH=str(BUILD / "python"), OMP_WAIT_POLICY="passive")
    return env


def test_the_guide_runs_end_to_end(tmp_path):
    if not (BUILD / "ehmsph").is_file():
        pytest.fail(f"no build at {BUILD} (set EHMSPH_BUILD)")
    env = workspace(tmp_path)
    ran = {"bash": 0, "python": 0, "toml": 0}
    for lang, info, body, line in blocks():
        where = f"docs/guide.md:{line} ({lang})"
        if lang == "toml":
            name = re.fullmatch(r"file=(\S+)", info)
            assert name, f"{where}: a toml block names its file (file=NAME)"
            (tmp_path / name.group(1)).write_text(body)
        elif lang == "bash":
            r = subprocess.run(["bash", "-euo", "pipefail", "-c", body], cwd=tmp_path, env=env,
                               capture_output=True, text=True, timeout=600)
            assert r.returncode == 0, f"{where} failed:\n{r.stdout}\n{r.stderr}"
        elif lang == "python":  # as a script file, as a reader would save it
            script = tmp_path / f"guide_block_{line}.py"
            script.write_text(body)
            r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                               capture_output=True, text=True, timeout=600)
            assert r.returncode == 0, f"{where} failed:\n{r.stdout}\n{r.stderr}"
        else:
            assert lang == "text", f"{where}: a block names its language (bash, python, toml, text)"
            continue
        ran[lang] += 1
    # The guide's walkthrough: its scenario, its run, its study, its restart.
    assert ran["toml"] >= 1 and ran["bash"] >= 4 and ran["python"] >= 4, ran
    rows = (tmp_path / "out" / "slot-strength" / "sweep.csv").read_text().splitlines()
    assert len(rows) == 4
    summary = (tmp_path / "out" / "slot-restart" / "summary.json").read_text()
    assert '"resumed_from_step"' in summary and '"completed"' in summary
