"""The README's Python example runs and prints what its comments say."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example(tmp_path, monkeypatch, capsys):
    text = README.read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {})  # our own README, not user input
    out = capsys.readouterr().out
    assert "Steady state: muscle length 32.3 mm, tendon force 1434 N." in out
    assert "A 31.8 mm stable True" in out and "B 48.2 mm unstable True" in out
    assert "C 63.0 mm stable False" in out
    assert (tmp_path / "isometric.csv").exists()
