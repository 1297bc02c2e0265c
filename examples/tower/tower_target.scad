// Target of the tower example: a building with a porch, an upper storey and a tower with a
// pointed roof, modelled for nested pop-up components. Rendered to tower.stl by
// scripts/make_targets.sh.
union() {
  translate([15, -30, -1]) cube([70, 35, 41]);              // main block
  translate([40, -36, -1]) cube([20, 8, 13]);               // porch
  translate([25, -24, 39]) cube([50, 29, 21]);              // upper storey
  translate([50, -14, 59]) cylinder(r = 8, h = 12, $fn = 48);  // tower
  translate([50, -14, 70.9]) cylinder(r1 = 9, r2 = 0, h = 8, $fn = 48);  // roof
}
