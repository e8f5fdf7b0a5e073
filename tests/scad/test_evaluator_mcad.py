"""MCAD (OpenSCAD's bundled library) through the evaluator: small programs that use or include it.

PROGRAMS holds what OpenSCAD 2021.01 gave for each (`openscad -o out.csg prog.scad`
in the program's folder): the ECHO lines, and the line count and SHA-256 prefix
of its ECHO/WARNING/DEPRECATED lines (the library's folder written `<lib>/`) and
of its .csg dump. KNOWN_DIFFERENT lists
the programs we do not reproduce yet, with the reason (none now); the slow test runs the
binary again where it is installed and checks that exactly those differ.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.loader import BUILTIN_LIBRARY
from solidgen.scad.runtime_errors import ScadRuntimeError

_PREFIXES = ("ECHO:", "WARNING:", "DEPRECATED:", "ERROR:")

# programs solidgen still evaluates differently from OpenSCAD 2021.01, with the reason
# (gear_default, listed here before, matches the recorded OpenSCAD output since the BOSL2 work)
KNOWN_DIFFERENT: dict[str, str] = {}

PROGRAMS: dict[str, dict] = {'bearing': {'source': 'include <MCAD/bearing.scad>\nbearing(model=608);\n',
             'echo': [],
             'log_lines': 0,
             'log_sha256': 'e3b0c44298fc1c14',
             'csg_lines': 56,
             'csg_sha256': '0daf0abffd7b0527'},
 'boxes_rounded': {'source': 'use <MCAD/boxes.scad>\n'
                             'roundedBox([20, 30, 10], 3, false);\n'
                             'translate([30, 0, 0]) roundedBox([20, 30, 10], 3, true);\n',
                   'echo': [],
                   'log_lines': 0,
                   'log_sha256': 'e3b0c44298fc1c14',
                   'csg_lines': 123,
                   'csg_sha256': '1071603ceba4fd4d'},
 'curves_utils': {'source': 'use <MCAD/utilities.scad>\n'
                            'echo(distance([0,0,0], [3,4,0]), length2([3,4]), normalized([3,4]));\n'
                            'echo(CENTER, ALONG_X);\n',
                  'echo': ['ECHO: 5, 5, undef', 'ECHO: undef, undef'],
                  'log_lines': 11,
                  'log_sha256': 'c652ec315bd00b49',
                  'csg_lines': 1,
                  'csg_sha256': 'e3b0c44298fc1c14'},
 'gear_bevel': {'source': 'use <MCAD/involute_gears.scad>\n'
                          'bevel_gear(number_of_teeth=9, cone_distance=40);\n',
                'echo': ['ECHO: "bevel_gear", "teeth", 9, "cone distance", 40, 20, 1000, 30, 0.2, 5, 0, 0',
                         'ECHO: "Num Teeth:", 9, " Pitch Angle:", 38.6822'],
                'log_lines': 5,
                'log_sha256': 'e141ce38ffda4004',
                'csg_lines': 374,
                'csg_sha256': 'a4a24f31b6f94a29'},
 'gear_default': {'source': 'use <MCAD/involute_gears.scad>\ngear();\n',
                  'echo': ['ECHO: "Teeth:", 15, " Pitch radius:", undef'],
                  'log_lines': 6401,
                  'log_sha256': '1870952254c44dad',
                  'csg_lines': 543,
                  'csg_sha256': 'a433b1b0c435961b'},
 'gear_helix': {'source': 'use <MCAD/involute_gears.scad>\ntest_meshing_double_helix();\n',
                'echo': ['ECHO: "Teeth:", 17, " Pitch radius:", 33.0556',
                         'ECHO: "Teeth:", 17, " Pitch radius:", 33.0556',
                         'ECHO: "Teeth:", 13, " Pitch radius:", 25.2778',
                         'ECHO: "Teeth:", 13, " Pitch radius:", 25.2778'],
                'log_lines': 7,
                'log_sha256': 'c0922ce34ced7833',
                'csg_lines': 2480,
                'csg_sha256': '80eeb68a0c4c7ab6'},
 'gear_simple': {'source': 'use <MCAD/involute_gears.scad>\n'
                           'gear(number_of_teeth=11, circular_pitch=200, gear_thickness=5, rim_thickness=5, '
                           'hub_thickness=5, bore_diameter=3);\n',
                 'echo': ['ECHO: "Teeth:", 11, " Pitch radius:", 6.11111'],
                 'log_lines': 4,
                 'log_sha256': '32aef873de3b7e91',
                 'csg_lines': 395,
                 'csg_sha256': '5f8e5afe53404c4d'},
 'gears_test': {'source': 'use <MCAD/involute_gears.scad>\ntest_gears();\n',
                'echo': ['ECHO: "Teeth:", 17, " Pitch radius:", 23.6111',
                         'ECHO: "Teeth:", 11, " Pitch radius:", 15.2778',
                         'ECHO: "Teeth:", 6, " Pitch radius:", 5',
                         'ECHO: "Teeth:", 21, " Pitch radius:", 17.5',
                         'ECHO: "Teeth:", 27, " Pitch radius:", 37.5',
                         'ECHO: "Teeth:", 14, " Pitch radius:", 7.77778',
                         'ECHO: "Teeth:", 11, " Pitch radius:", 6.11111',
                         'ECHO: "Teeth:", 15, " Pitch radius:", 20.8333',
                         'ECHO: "Teeth:", 5, " Pitch radius:", 6.94444'],
                'log_lines': 12,
                'log_sha256': 'c4a5ff2e19df4e04',
                'csg_lines': 4884,
                'csg_sha256': 'aa7a76e249f45f9d'},
 'hardware': {'source': 'include <MCAD/hardware.scad>\nrod(20); translate([10,0,0]) screw(10);\n',
              'echo': [],
              'log_lines': 18,
              'log_sha256': '6a1e2bce84225e67',
              'csg_lines': 149,
              'csg_sha256': '14d0aafb97995588'},
 'lego': {'source': 'use <MCAD/lego_compatibility.scad>\nblock(2, 2, 1, reinforcement=true);\n',
          'echo': [],
          'log_lines': 0,
          'log_sha256': 'e3b0c44298fc1c14',
          'csg_lines': 70,
          'csg_sha256': 'c15f6599cd75c6cc'},
 'materials': {'source': 'include <MCAD/materials.scad>\n'
                         'color(Aluminum) cube(); color(BlackPaint) sphere(); color(Oak) cylinder();\n'
                         'echo(Steel, Brass);\n',
               'echo': ['ECHO: [0.65, 0.67, 0.72], [0.88, 0.78, 0.5]'],
               'log_lines': 1,
               'log_sha256': '9f2dd968704c3c87',
               'csg_lines': 9,
               'csg_sha256': '76036bbee3c5d999'},
 'math_units': {'source': 'include <MCAD/units.scad>\n'
                          'include <MCAD/constants.scad>\n'
                          'include <MCAD/math.scad>\n'
                          'echo(mm, cm, inch, M3, TAU, PI, e);\n'
                          'echo(deg(PI), rad(90));\n',
                'echo': ['ECHO: 1, 10, 25.4, 3, 6.28319, 3.14159, undef', 'ECHO: 180, undef'],
                'log_lines': 4,
                'log_sha256': 'fb1e359efeac763f',
                'csg_lines': 1,
                'csg_sha256': 'e3b0c44298fc1c14'},
 'metric_fast': {'source': 'use <MCAD/metric_fastners.scad>\n'
                           'cap_bolt(3, 10); translate([10,0,0]) flat_nut(3); translate([20,0,0]) '
                           'washer(3);\n',
                 'echo': [],
                 'log_lines': 0,
                 'log_sha256': 'e3b0c44298fc1c14',
                 'csg_lines': 42,
                 'csg_sha256': 'ed4e012612237790'},
 'motors': {'source': 'include <MCAD/stepper.scad>\nmotor(Nema17, size=NemaMedium);\n',
            'echo': ['ECHO: "  Motor: Nema17, length= 39mm, dual axis=false"'],
            'log_lines': 1,
            'log_sha256': 'fd2dc71ccc3cb96c',
            'csg_lines': 71,
            'csg_sha256': 'd0f00dd7861ecf2c'},
 'nuts_bolts': {'source': 'include <MCAD/nuts_and_bolts.scad>\n'
                          'nutHole(3); translate([10,0,0]) boltHole(3, length=10);\n'
                          'translate([20,0,0]) nutHole(4, proj=1); translate([30,0,0]) boltHole(8, '
                          'length=20, proj=2);\n'
                          'translate([40,0,0]) nutHole(3, units=INCH);\n'
                          'echo(METRIC_NUT_AC_WIDTHS[3], METRIC_NUT_THICKNESS[8]);\n',
                'echo': ['ECHO: 6.4, 6.5'],
                'log_lines': 1,
                'log_sha256': '1b6315cc99ab5fa0',
                'csg_lines': 39,
                'csg_sha256': 'e39a8ffb0f00cc5d'},
 'polyholes': {'source': 'use <MCAD/polyholes.scad>\npolyhole(5, 3); translate([10,0,0]) polyhole(5, 8);\n',
               'echo': [],
               'log_lines': 0,
               'log_sha256': 'e3b0c44298fc1c14',
               'csg_lines': 12,
               'csg_sha256': 'f20abad99b8f2f2d'},
 'regular_polygons': {'source': 'use <MCAD/regular_shapes.scad>\n'
                                'triangle(5); translate([10,0]) pentagon(5); translate([20,0]) hexagon(5);\n'
                                'translate([30,0]) octagon(5); translate([40,0]) dodecagon(5);\n'
                                'translate([0,20]) regular_polygon(7, 4); translate([0,40]) ring(10, 2);\n'
                                'translate([0,60]) ellipse(10, 4); translate([0,80]) egg_outline(10, 16);\n',
                      'echo': ['ECHO: "<font color=\'red\'>        DEPRECATED: function \'reg_polygon\' is '
                               'now deprecated        please use \'regular_polygon\' instead</font>"',
                               'ECHO: "<font color=\'red\'>        DEPRECATED: function \'reg_polygon\' is '
                               'now deprecated        please use \'regular_polygon\' instead</font>"',
                               'ECHO: "<font color=\'red\'>        DEPRECATED: function \'reg_polygon\' is '
                               'now deprecated        please use \'regular_polygon\' instead</font>"',
                               'ECHO: "<font color=\'red\'>        DEPRECATED: function \'reg_polygon\' is '
                               'now deprecated        please use \'regular_polygon\' instead</font>"'],
                      'log_lines': 4,
                      'log_sha256': '23ba0ec2c39d59d9',
                      'csg_lines': 90,
                      'csg_sha256': 'ec92687b70ae9b86'},
 'regular_prisms': {'source': 'use <MCAD/regular_shapes.scad>\n'
                              'hexagon_prism(5, 3); translate([10,0,0]) triangle_tube(5, 4, 1);\n'
                              'translate([20,0,0]) cylinder_tube(5, 3, 1); translate([30,0,0]) oval_tube(5, '
                              '4, 2, 0.5);\n'
                              'translate([40,0,0]) cone(5, 2); translate([0,20,0]) torus(5, 3);\n'
                              'translate([0,40,0]) triangle_pyramid(4); translate([0,60,0]) '
                              'square_pyramid(3, 4, 5);\n'
                              'translate([0,80,0]) egg(6, 10);\n',
                    'echo': ['ECHO: "<font color=\'red\'>        DEPRECATED: function \'reg_polygon\' is now '
                             'deprecated        please use \'regular_polygon\' instead</font>"'],
                    'log_lines': 3,
                    'log_sha256': '2f5f3a68b06865fb',
                    'csg_lines': 121,
                    'csg_sha256': '3643bec76db2eadb'},
 'servos': {'source': 'use <MCAD/servos.scad>\n'
                      'alignds420([0,0,0], [0,0,0]); translate([50,0,0]) futabas3003([0,0,0], [0,0,0]);\n',
            'echo': [],
            'log_lines': 0,
            'log_sha256': 'e3b0c44298fc1c14',
            'csg_lines': 74,
            'csg_sha256': 'b0f60e0a1ddaeec1'},
 'shapes2d': {'source': 'include <MCAD/2Dshapes.scad>\n'
                        'ellipse(10, 4); translate([20,0]) donutSlice(2, 5, 0, 90); translate([40,0]) '
                        'pieSlice(5, 0, 120);\n'
                        'translate([0,20]) complexRoundSquare([10,6], [1,1], [2,2], [1,1], [2,2], '
                        'center=true);\n',
              'echo': [],
              'log_lines': 14,
              'log_sha256': '7dfb4cfa046c19b5',
              'csg_lines': 162,
              'csg_sha256': '29f6f08ec205103d'},
 'shapes_misc': {'source': 'include <MCAD/shapes.scad>\n'
                           'box(2, 3, 4); translate([10,0,0]) roundedBox(5, 6, 7, 1);\n'
                           'translate([20,0,0]) ellipticalCylinder(2, 3, 4); translate([30,0,0]) '
                           'ellipsoid(3, 2);\n'
                           'translate([40,0,0]) tube(5, 3, 1); translate([50,0,0]) tube2(5, 2, 4);\n'
                           'translate([0,10,0]) hexagon(4, 2); translate([0,20,0]) octagon(4, 2);\n'
                           'translate([0,30,0]) dodecagon(4, 2); translate([0,40,0]) hexagram(4, 2);\n'
                           'translate([0,50,0]) rightTriangle(3, 4, 2); translate([0,60,0]) equiTriangle(3, '
                           '2);\n'
                           'translate([0,70,0]) 12ptStar(4, 2);\n',
                 'echo': ['ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"',
                          'ECHO: "<font color=\'red\'>           DEPRECATED: \'shapes\' library is now '
                          'deprecated           please use \'regular_shapes\' instead</font>"'],
                 'log_lines': 17,
                 'log_sha256': '7b7ffc445d664201',
                 'csg_lines': 216,
                 'csg_sha256': '7f1b1686b5843380'},
 'teardrop_basic': {'source': 'use <MCAD/teardrop.scad>\n'
                              'teardrop(5, 20, 90);\n'
                              'translate([20,0,0]) teardrop(3, 10, 45);\n',
                    'echo': [],
                    'log_lines': 0,
                    'log_sha256': 'e3b0c44298fc1c14',
                    'csg_lines': 38,
                    'csg_sha256': 'cdc135c819325548'},
 'teardrop_test': {'source': 'use <MCAD/teardrop.scad>\ntest_teardrop();\n',
                   'echo': [],
                   'log_lines': 0,
                   'log_sha256': 'e3b0c44298fc1c14',
                   'csg_lines': 62,
                   'csg_sha256': 'cf2d97ff452635db'},
 'transformations': {'source': 'use <MCAD/transformations.scad>\n'
                               'use <MCAD/layouts.scad>\n'
                               'list(10) { cube(); sphere(); }\n'
                               'grid(10, 10, false, 3) { cube(); }\n',
                     'echo': [],
                     'log_lines': 1,
                     'log_sha256': '2bc5780a48e10a08',
                     'csg_lines': 17,
                     'csg_sha256': 'a2870e80b1696ac2'},
 'triangles': {'source': 'use <MCAD/triangles.scad>\n'
                         'triangle(3, 4, 5, 2); translate([10,0,0]) a_triangle(30, 5, 2);\n',
               'echo': [],
               'log_lines': 0,
               'log_sha256': 'e3b0c44298fc1c14',
               'csg_lines': 18,
               'csg_sha256': 'ef3c39924536c278'},
 'trochoids': {'source': 'use <MCAD/trochoids.scad>\nepitrochoid(R=10, r=3, d=2, n=4, thickness=2);\n',
               'echo': [],
               'log_lines': 1,
               'log_sha256': 'f247834e5f62007d',
               'csg_lines': 8,
               'csg_sha256': '6810d76d723b2f5b'}}


def _digest(lines: list[str]) -> tuple[int, str]:
    return len(lines), hashlib.sha256("\n".join(lines).encode()).hexdigest()[:16]


def ours(name: str, folder: Path) -> tuple[list[str], str]:
    """Our ECHO/WARNING/DEPRECATED lines (an ERROR last) and .csg text for one program."""
    path = folder / f"{name}.scad"
    path.write_text(PROGRAMS[name]["source"])
    try:
        result = evaluate_source(PROGRAMS[name]["source"], filename=str(path), preview=True)
        log, csg = result.log, result.csg().rstrip("\n")
    except ScadRuntimeError as error:
        log, csg = [*error.log, error.openscad_text], ""
    library = os.path.relpath(BUILTIN_LIBRARY, folder) + "/"
    lines = "\n".join(log).replace(library, "<lib>/").splitlines()
    return [line for line in lines if line.startswith(_PREFIXES)], csg


def matches(name: str, log: list[str], csg: str) -> bool:
    want = PROGRAMS[name]
    return ([line for line in log if line.startswith("ECHO:")] == want["echo"]
            and _digest(log) == (want["log_lines"], want["log_sha256"])
            and _digest(csg.split("\n")) == (want["csg_lines"], want["csg_sha256"]))


needs_mcad = pytest.mark.skipif(not (BUILTIN_LIBRARY / "MCAD").is_dir(), reason="MCAD is not installed")


@needs_mcad
@pytest.mark.parametrize("name", [n for n in PROGRAMS if n not in KNOWN_DIFFERENT])
def test_program_matches_recorded(name: str, tmp_path: Path) -> None:
    log, csg = ours(name, tmp_path)
    assert [line for line in log if line.startswith("ECHO:")] == PROGRAMS[name]["echo"]
    assert matches(name, log, csg)


@pytest.mark.slow
@needs_mcad
def test_mcad_score_live(tmp_path: Path) -> None:
    if shutil.which("openscad") is None:
        pytest.skip("openscad is not installed")
    differ = []
    for name, program in PROGRAMS.items():
        folder = tmp_path / name
        folder.mkdir()
        (folder / f"{name}.scad").write_text(program["source"])
        done = subprocess.run(["openscad", "-o", "out.csg", f"{name}.scad"], capture_output=True, text=True,
                              cwd=folder, timeout=120, check=False)
        library = os.path.relpath(BUILTIN_LIBRARY, folder) + "/"
        want_log = [line for line in done.stderr.replace(library, "<lib>/").splitlines()
                    if line.startswith(_PREFIXES)]
        out = folder / "out.csg"
        want_csg = out.read_text().rstrip("\n") if out.exists() else ""
        log, csg = ours(name, folder)
        if (log, csg) != (want_log, want_csg):
            differ.append(name)
    print(f"MCAD programs identical: {len(PROGRAMS) - len(differ)} of {len(PROGRAMS)}")
    assert sorted(differ) == sorted(KNOWN_DIFFERENT)
