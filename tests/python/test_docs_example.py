"""The worked example of docs/python.md runs, on the smoke cell: the block as written, with
the scene path replaced by a tanh-law smoke scene and the strain by 1.5."""
import os
import pathlib
import re

import granrheo

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_fig2_branch_example(smoke_path, tmp_path, monkeypatch):
    doc = (ROOT / "docs" / "python.md").read_text()
    block = re.search(r"## A Fig\. 2 branch.*?```python\n(.*?)```", doc, re.S).group(1)
    assert "apps/scenes/quick_tanh.toml" in block
    coulomb = '[friction]\nlaw = "coulomb"\nmu = 0.5\n'
    tanh = '[friction]\nlaw = "tanh"\nmu1 = 0.2\nmu2 = 0.7\ncritical_force_pd2 = 0.5\ntransition_width_ratio = 0.1\n'
    text = smoke_path.read_text()
    assert coulomb in text
    scene = tmp_path / "smoke_tanh.toml"
    scene.write_text(text.replace(coulomb, tanh))
    code = block.replace("apps/scenes/quick_tanh.toml", str(scene))
    assert "20.0, 0.0" in code
    code = code.replace("20.0, 0.0", "1.5, 0.0")  # the smoke cell's strain
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(code, "docs/python.md", "exec"), namespace)
    runs = namespace["runs"]
    assert len(runs) == 5 and all(r.status == "complete" for r in runs)
    assert (tmp_path / "fig2_branch.png").stat().st_size > 10000
    assert all(os.path.exists(tmp_path / f"fig2_branch_I{rate}.h5") for rate in namespace["rates"])
