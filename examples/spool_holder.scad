// A spool holder: modules with defaults, a for loop, hull and rotate_extrude.
$fn = 48;
arm_length = 60;
spokes = 5;

module spoke(length) {
    hull() {
        cylinder(h = 4, r = 5);
        translate([length, 0, 0]) cylinder(h = 4, r = 3);
    }
}

module hub() {
    rotate_extrude() polygon([[6, 0], [12, 0], [12, 4], [9, 14], [6, 14]]);
}

difference() {
    union() {
        hub();
        for (i = [0 : spokes - 1]) rotate([0, 0, i * 360 / spokes]) spoke(arm_length);
    }
    translate([0, 0, -1]) cylinder(h = 20, r = 6);
}
echo(str("spool holder with ", spokes, " spokes of ", arm_length, " mm"));
