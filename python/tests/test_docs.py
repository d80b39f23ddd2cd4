"""docs/python.md's example runs as written (from the source tree, like the README's commands)."""
import os
import re

from conftest import SOURCE


def test_docs_example_runs(capsys):
    text = (SOURCE / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no python example"
    cwd = os.getcwd()
    os.chdir(SOURCE)
    try:
        exec(compile(blocks[0], "docs/python.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert "toward-goal" in capsys.readouterr().out
