// Target of the torus example (paper Fig. 12a/b): a ring standing upright in front of the wall,
// its hole facing the viewer. Rendered to torus.stl by scripts/make_targets.sh.
translate([50, -8, 27]) rotate([90, 0, 0]) rotate_extrude($fn = 72) translate([20, 0]) circle(r = 9, $fn = 36);
