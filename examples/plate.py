"""A mounting plate with a grid of holes: booleans and parameters (-D holes=6)."""
from solidgen import cube, cylinder, param, union

holes = param("holes", 4)
pitch = 12
plate = cube([holes * pitch + 8, holes * pitch + 8, 4])
drills = union(*[cylinder(h=6, r=3, fn=32).translate([8 + i * pitch, 8 + j * pitch, -1])
                 for i in range(holes) for j in range(holes)])
model = (plate - drills).color("steelblue")
