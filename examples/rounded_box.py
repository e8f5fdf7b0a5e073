"""A hollow box with rounded edges: minkowski sum with a sphere, then a cavity."""
from solidgen import cube, minkowski, sphere

outer = minkowski(cube([40, 30, 20], center=True), sphere(4, fn=32))
cavity = cube([38, 28, 30], center=True).translate([0, 0, 6])
model = (outer - cavity).color("#e07a5f")
