"""A chess pawn turned on a lathe: rotate_extrude of a 2D profile."""
from solidgen import circle, polygon, rotate_extrude, square, union

profile = union(
    polygon([(0, 0), (14, 0), (14, 3), (10, 6), (6, 20), (9, 22), (9, 24), (4, 26), (0, 26)]),
    circle(7, fn=48).translate([0, 32]),
) & square([20, 40])
model = rotate_extrude(profile, fn=96).color("ivory")
