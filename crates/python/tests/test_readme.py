"""The README's Python example, run as written (in a fresh directory, by this interpreter)."""

import re
import subprocess
import sys


def test_the_readmes_python_example_runs_as_written(repo, tmp_path):
    text = (repo / "README.md").read_text()
    section = text.split("## From Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1, "the section has one python block"
    r = subprocess.run(
        [sys.executable, "-c", blocks[0]], cwd=tmp_path, capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    assert "reached" in r.stdout
    assert (tmp_path / "approach.geojson").exists()
