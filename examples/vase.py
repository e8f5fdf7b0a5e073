"""A twisted vase: a rounded polygon extruded with twist and scale."""
from solidgen import circle, linear_extrude, offset

profile = offset(circle(20, fn=5), r=4, fn=32)
shell = linear_extrude(60, profile, twist=144, slices=96, scale=1.3)
inside = linear_extrude(60, offset(profile, delta=-2), twist=144, slices=96, scale=1.3)
model = (shell - inside.translate([0, 0, 2])).color("seagreen")
