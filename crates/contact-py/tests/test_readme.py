"""The README's "From Python" example runs as written."""

from __future__ import annotations

import os
import re

from conftest import ROOT


def test_the_readme_python_example_runs(capsys):
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## From Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert blocks, "the From Python section has a python block"
    cwd = os.getcwd()
    os.chdir(ROOT)  # its paths are relative to the repository
    try:
        for code in blocks:
            exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert out.startswith("9 ['A-floor', 'A-floor+B-floor']")
    assert "hybrid error:" in out and "3-fold accuracy:" in out
    assert "filter error:" in out
