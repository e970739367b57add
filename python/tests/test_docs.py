"""docs/python.md's worked example runs, and does what it says."""
import os
import re

from conftest import SOURCE


def test_worked_example_runs(tmp_path, monkeypatch):
    text = (SOURCE / "docs" / "python.md").read_text()
    example = text[text.index("## Worked example"):]
    code = re.search(r"```python\n(.*?)```", example, re.S).group(1)
    (tmp_path / "examples").symlink_to(SOURCE / "examples")  # the example runs from the repository root
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(code, "docs/python.md", "exec"), namespace)
    assert namespace["result"].status == "ok"
    departures = namespace["sweep"].to_dict()["departure_sweep"]
    assert len(departures) == 3
    assert (tmp_path / "python-example" / "route.png").stat().st_size > 1000
    kml = (tmp_path / "python-example" / "route.kml").read_text()
    assert "<kml" in kml and kml == namespace["result"].to_kml()
    assert not os.path.exists(SOURCE / "python-example")
