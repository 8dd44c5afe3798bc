"""The README's Python example runs as written: each ```python block of README.md is
executed from the repository root (where its gait paths point) and must finish without an
exception. (crates/py-bindings/README.md's blocks are fragments of one session, with
placeholders for sensor readings.)"""

import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
READMES = [ROOT / "README.md"]


def _blocks() -> list[tuple[str, str]]:
    out = []
    for readme in READMES:
        text = readme.read_text(encoding="utf-8")
        for k, block in enumerate(re.findall(r"^```python\n(.*?)^```", text, re.M | re.S)):
            out.append((f"{readme.relative_to(ROOT)}#{k + 1}", block))
    return out


BLOCKS = _blocks()


def test_the_readmes_have_python_examples() -> None:
    assert any(name.startswith("README.md") for name, _ in BLOCKS), BLOCKS


@pytest.mark.parametrize("name,code", BLOCKS, ids=[name for name, _ in BLOCKS])
def test_a_readme_example_runs(name: str, code: str, tmp_path: pathlib.Path) -> None:
    script = tmp_path / "example.py"
    script.write_text(code, encoding="utf-8")
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, f"{name}:\n{code}\n{proc.stderr[-3000:]}"
