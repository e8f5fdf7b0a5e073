"""include splices text, use imports only modules and functions; the search path and files that are not UTF-8."""

from __future__ import annotations

from pathlib import Path

from solidgen.scad import utf8
from solidgen.scad.evaluator import evaluate_file


def write(folder: Path, name: str, text: str | bytes) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def test_include_splices_statements(tmp_path: Path) -> None:
    write(tmp_path, "lib.scad", 'k = 3;\nmodule box() cube(k);\necho("lib");\ncube(1);\n')
    main = write(tmp_path, "main.scad", "include <lib.scad>\nbox();\necho(k);\n")
    result = evaluate_file(main)
    assert result.echo == ['ECHO: "lib"', "ECHO: 3"]
    assert len(result.nodes) == 2


def test_use_imports_only_definitions(tmp_path: Path) -> None:
    write(tmp_path, "lib.scad", 'k = 3;\nmodule box() cube(k);\nfunction twice(x) = 2 * x;\necho("lib");\ncube(1);\n')
    main = write(tmp_path, "main.scad", "use <lib.scad>\nbox();\necho(twice(4));\n")
    result = evaluate_file(main)
    assert result.echo == ["ECHO: 8"]
    assert result.csg().strip() == "group() {\n\tcube(size = [3, 3, 3], center = false);\n}"


def test_search_path_after_own_folder(tmp_path: Path) -> None:
    write(tmp_path / "libs", "shapes/ball.scad", "module ball() sphere(2);\n")
    main = write(tmp_path / "proj", "main.scad", "use <shapes/ball.scad>\nball();\n")
    result = evaluate_file(main, search_path=[tmp_path / "libs"])
    assert "sphere($fn = 0, $fa = 12, $fs = 2, r = 2);" in result.csg()


def test_missing_include_warns(tmp_path: Path) -> None:
    main = write(tmp_path, "main.scad", "include <nothere.scad>\ncube();\n")
    result = evaluate_file(main, search_path=[])
    assert any("Can't open include file 'nothere.scad'" in w for w in result.warnings)
    assert len(result.nodes) == 1


def test_latin1_file(tmp_path: Path) -> None:
    """openscad 2021.01 keeps the byte: its .echo file holds b'ECHO: "caf\\xe9"' (see scad.utf8)."""
    main = write(tmp_path, "main.scad", b'echo("caf\xe9");\n')
    assert [utf8.encode(line) for line in evaluate_file(main).echo] == [b'ECHO: "caf\xe9"']


def test_defines_override_top_level(tmp_path: Path) -> None:
    main = write(tmp_path, "main.scad", "size = 2;\necho(size);\ncube(size);\n")
    result = evaluate_file(main, defines={"size": 5.0})
    assert result.echo == ["ECHO: 5"]
    assert "size = [5, 5, 5]" in result.csg()
