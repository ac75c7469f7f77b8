"""The desktop entry and the icon: shipped in resources/, found through studio.bundled (as an
installed package finds them), installed for the user by `studio install-desktop`."""
import configparser

from studio.bundled import resource
from studio.cli import main
from studio.desktop import _quoted


def _entry(path):
    parser = configparser.ConfigParser(interpolation=None)
    parser.optionxform = str  # keys are case-sensitive
    parser.read(path, encoding="utf-8")
    return parser["Desktop Entry"]


def test_the_resources_are_found_and_the_entry_names_the_icon(data_dir):
    entry = _entry(resource("studio.desktop"))
    assert entry["Type"] == "Application" and entry["Name"] == "studio" and entry["Icon"] == "studio"
    assert entry["Exec"].split()[0] == "studio" and "Graphics;" in entry["Categories"]
    svg = resource("studio.svg").read_text()
    assert svg.startswith("<svg") and 'viewBox="0 0 256 256"' in svg


def test_install_desktop_writes_the_entry_with_absolute_paths(tmp_path, capsys):
    assert main(["install-desktop", "--data-home", str(tmp_path)]) == 0
    icon, desktop = (tmp_path / p for p in capsys.readouterr().out.split())
    assert icon == tmp_path / "icons/hicolor/scalable/apps/studio.svg" and icon.read_bytes() == resource("studio.svg").read_bytes()
    entry = _entry(desktop)
    assert entry["Icon"] == str(icon) and entry["Exec"].endswith(" -m studio %f")
    assert entry["Comment"] == _entry(resource("studio.desktop"))["Comment"]


def test_exec_arguments_are_quoted_as_the_spec_says():
    assert _quoted("/usr/bin/python3") == "/usr/bin/python3"
    assert _quoted("/home/a b/python") == '"/home/a b/python"'
    assert _quoted('/x/$y"z') == '"/x/\\\\$y\\\\"z"'
