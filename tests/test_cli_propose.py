"""`studio propose`: JSON and text for real takes, and a bad file among good ones."""
import json

from studio.cli import main


def test_json_lists_every_file_with_its_examples(data_dir, capsys):
    files = [data_dir / "bandai" / "kick" / "dataset-1_kick_normal_001.bvh",
             data_dir / "bandai" / "raise" / "dataset-2_raise-up-both-hands_normal_005.bvh"]
    assert main(["propose", *map(str, files), "--json"]) == 0
    kick, raised = json.loads(capsys.readouterr().out)
    assert kick["file"] == str(files[0]) and kick["kind"]["value"] == "kick" and kick["frames"] == 358
    assert [e["key_frame"]["value"] for e in kick["examples"]] == [60, 194, 326]
    first = kick["examples"][0]
    assert first["base_foot"]["value"] == "left" and first["trim"]["value"][0] < 60 < first["trim"]["value"][1]
    assert isinstance(first["orientation"]["value"], float) and first["orientation"]["reason"]
    assert 0 <= kick["no_return"]["value"] <= 1 and kick["moves_body"] is True
    assert raised["kind"]["value"] == "raise" and raised["effector"] == "both hands" and len(raised["examples"]) == 1


def test_text_and_a_bad_file(data_dir, tmp_path, capsys):
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n")
    good = data_dir / "bandai" / "punch" / "dataset-1_punch_normal_002.bvh"
    assert main(["propose", str(bad), str(good)]) == 2
    out, err = capsys.readouterr()
    assert "bad.bvh" in err and "line" in err
    assert "kind         reach" in out and out.count("\n  ") > 10 and "no return" in out
    rows = [line.split()[0] for line in out.splitlines() if line.startswith("  ") and line.split()[0].isdigit()]
    assert rows == ["1", "2", "3", "4", "5"]  # the five straights
