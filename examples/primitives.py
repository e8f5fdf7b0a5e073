"""Every primitive, in a row: OpenSCAD's and the lecture's own."""
from solidgen import cube, cylinder, prism, pyramid, sphere, torus, union, wedge

parts = [
    cube(10),
    sphere(6).translate([5, 5, 6]),
    cylinder(h=12, r1=6, r2=2),
    torus(6, 2).translate([0, 0, 2]),
    prism(6, 10, r=6),
    pyramid(4, 12, r=7),
    wedge([10, 10, 10]),
]
model = union(*[p.translate([i * 18, 0, 0]) for i, p in enumerate(parts)])
