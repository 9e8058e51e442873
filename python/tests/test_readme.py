"""The README's Python section runs as written: each ```python block, in order, in one
namespace (as cells of a notebook)."""

from __future__ import annotations

import re

from conftest import ROOT


def python_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text()
    start = text.index("\n## Python\n")
    end = text.find("\n## ", start + 1)
    section = text[start:end if end >= 0 else len(text)]
    return re.findall(r"^```python\n(.*?)^```", section, flags=re.S | re.M)


def test_the_readme_has_the_two_examples():
    blocks = python_blocks()
    assert len(blocks) == 2
    assert "evaluate" in blocks[0] and "shard=" in blocks[1]


def test_the_readme_examples_run(capsys):
    namespace: dict = {"__name__": "readme"}
    for block in python_blocks():
        exec(compile(block, "README.md", "exec"), namespace)
    printed = capsys.readouterr().out
    assert "cables[0].base[0] ->" in printed
    assert "966 candidates" in printed
