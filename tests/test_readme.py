"""The README's Python example runs and prints what its comments say."""

import re
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example(tmp_path):
    (block,) = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    script = tmp_path / "example.py"
    script.write_text(block)
    out = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout
    assert "Steady state: muscle length 32.3 mm, tendon force 1434 N." in out
    assert "A 31.8 mm stable True" in out and "B 48.2 mm unstable True" in out
    assert "C 63.0 mm stable False" in out
    assert (tmp_path / "isometric.csv").exists()
    assert "0.007249 m: the step in total length at the release" in out
    assert "['A', 'A', 'A', 'A', 'A', 'A']" in out
    assert (tmp_path / "sweep.csv").exists()
    assert "0.433 rad" in out and "[(0.445, 'stable')]" in out
    assert "activation pairs hold the ankle at 11.5 deg" in out
