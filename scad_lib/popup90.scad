// LibFile: popup90.scad
// popup90-hash: 0000000000000000
//   The OpenSCAD library behind the pop-ups that popup90 generates: patch slabs with hinge webs
//   and 45° bevels, cut-outs, and the rigid fold motion of paper Eq. 1 (Fujikawa & Ijiri,
//   "Fabricatable 90° Pop-ups", Pacific Graphics 2023).
//
//   Frame: millimetres, Z up, X along every fold. In the flat (printed) state every slab occupies
//   z in [-T, 0] with its visible face at z = 0; y is the unfolded coordinate: the base floor is
//   y in [-D, 0], the base wall y in [0, H].
//
//   Lengths that depend on the print parameters default to the special variables $T (patch
//   thickness) and $T_f (hinge web thickness), which the generated file sets from its Customizer
//   parameters.
// Includes:
//   use <popup90.scad>

// Constant: p90_version
// Description: version of this library, written by popup90 beside the files it generates.
p90_version = [0, 1, 0];

// Function: p90_fold_motion()
// Usage:
//   q = p90_fold_motion(theta, p);
// Description:
//   Paper Eq. 1 in popup90's frame: where the point p of the popped-up (theta = 90) pop-up is when
//   the base fold opens to theta: M(x, y, z) = [x, y - z cos(theta), z sin(theta)].
//   M is the identity at 90 and flattens the wall onto y in [0, H] at 180.
// Arguments:
//   theta = opening angle of the base fold, degrees in [90, 180].
//   p = a point [x, y, z].
// Example:
//   echo(p90_fold_motion(180, [0, 0, 10]));  // ECHO: [0, 10, 0]
function p90_fold_motion(theta, p) = [p[0], p[1] - p[2] * cos(theta), p[2] * sin(theta)];

// Function: p90_theta_at()
// Usage:
//   theta = p90_theta_at($t);
// Description:
//   Opening angle for animation time t in [0, 1]: flat at t = 0 and 1, popped up at t = 0.5.
function p90_theta_at(t) = 180 - 90 * (t < 0.5 ? 2 * t : 2 - 2 * t);

// Module: p90_highlight()
// Usage:
//   p90_highlight(on) children();
// Description:
//   Colours its children red when `on` (the Customizer's `highlight` names a component), else
//   leaves them as they are. Colour shows in previews only; the rendered solid is the same.
// Arguments:
//   on = true to colour.
module p90_highlight(on) {
  if (on) color("red") children();
  else children();
}

// Module: p90_pose()
// Usage:
//   p90_pose(kind, pivot, theta) children();
// Description:
//   Moves a patch body built in the flat frame rigidly to the fold angle theta. A horizontal patch
//   translates by M(pivot) - M180(pivot); a vertical patch rotates about X by 180 - theta around the
//   flat position of its concave fold and moves with it. pivot is the patch's concave-fold origin in
//   the popped-up (theta = 90) frame.
//   Reference: Kinematics::pose (generator/include/popup90/model/kinematics.hpp), which the
//   native engine's exact poses are tested against (tests/unit/test_node_keys.cpp).
// Arguments:
//   kind = "vertical" or "horizontal".
//   pivot = concave fold origin [x, y, z] at theta = 90.
//   theta = opening angle of the base fold, degrees in [90, 180].
// Example:
//   p90_pose("vertical", [0, 0, 0], 90) cube([10, 5, 1]);  // the base wall, popped up
module p90_pose(kind, pivot, theta) {
  assert(kind == "vertical" || kind == "horizontal", str("p90_pose: unknown kind ", kind));
  flat = p90_fold_motion(180, pivot);
  if (kind == "horizontal")
    translate(p90_fold_motion(theta, pivot) - flat) children();
  else
    translate(p90_fold_motion(theta, pivot)) rotate([180 - theta, 0, 0]) translate(-flat) children();
}

// Module: p90_slab()
// Usage:
//   p90_slab(x, y, hinge, [bevel=], [lip=], [T=], [T_f=]);
// Description:
//   One patch in the flat frame: thickness T below z = 0 over x in [x[0], x[1]], running from its
//   concave end y[0] to its far end y[1] (y[1] may be less than y[0]). The top T_f layer, the
//   hinge web, spans the whole length and reaches lip[0] / lip[1] beyond the ends so that hinge
//   unions overlap instead of touching. The full-thickness body stops hinge[0] short of the
//   concave end and hinge[1] short of the far end; with bevel = true its underside rises at 45°
//   to the far end, so two patches meeting at a convex fold close in a mitre when folded to 90°.
//   Reference: csg::slab_profile (generator/src/csg/csg.cpp), the polygon the native engine
//   extrudes and the analytic volume integrates; this is the same union of web and body.
// Arguments:
//   x = [x0, x1] extent along the folds.
//   y = [concave end, far end] in the unfolded coordinate.
//   hinge = [gap at the concave end, gap at the far end]: lengths of web without body.
//   bevel = 45° bevel at the far end (convex folds). Default: false
//   lip = [overlap beyond the concave end, beyond the far end] of the web. Default: [0, 0]
//   T = patch thickness. Default: $T
//   T_f = web thickness. Default: $T_f
// Example:
//   p90_slab(x=[0, 20], y=[0, 15], hinge=[0.5, 0.25], bevel=true, T=2, T_f=0.2);
module p90_slab(x, y, hinge, bevel=false, lip=[0, 0], T=$T, T_f=$T_f) {
  assert(x[1] > x[0], "p90_slab: empty x range");
  assert(T_f > 0 && T_f < T, str("p90_slab: need 0 < T_f < T, got T_f = ", T_f, ", T = ", T));
  L = abs(y[1] - y[0]);
  dir = y[1] >= y[0] ? 1 : -1;
  // Profile in (s, t): s along the patch from its concave end, t depth below the top face.
  web = [[-lip[0], 0], [L + lip[1], 0], [L + lip[1], T_f], [-lip[0], T_f]];
  body = [[hinge[0], 0], [L - hinge[1], 0], [L - hinge[1], T], [hinge[0], T]];
  cut45 = [[-1, 0], [L, 0], [L - T - 1, T + 1], [-1, T + 1]];  // s + t <= L
  function place(pts) = [for (p = pts) [y[0] + dir * p[0], -p[1]]];
  translate([x[0], 0, 0]) rotate([90, 0, 90]) linear_extrude(height = x[1] - x[0])
    union() {
      polygon(place(web));
      if (bevel) intersection() { polygon(place(body)); polygon(place(cut45)); }
      else polygon(place(body));
    }
}

// Module: p90_cut()
// Usage:
//   p90_cut(x, y, [top=], [T=]);
// Description:
//   The box removed by a cut-out or gap: x in [x[0], x[1]], y in [y[0], y[1]], through the whole
//   slab (z from -T - 1 up to top, above any relief it must clear). Subtract it from a patch.
// Arguments:
//   x = [x0, x1].
//   y = [y0, y1].
//   top = upper end of the cut. Default: 1
//   T = patch thickness. Default: $T
// Example:
//   difference() { p90_slab([0, 20], [0, 15], [0.5, 0.25], T=2, T_f=0.2); p90_cut([5, 8], [3, 9], T=2); }
module p90_cut(x, y, top=1, T=$T) {
  translate([x[0], y[0], -T - 1]) cube([x[1] - x[0], y[1] - y[0], T + 1 + top]);
}

// Module: p90_flatten()
// Usage:
//   p90_flatten(kind, pivot) children();
// Description:
//   The inverse of p90_pose(kind, pivot, 90): lays a patch body given in the popped-up
//   (theta = 90) frame into the flat frame, where the print is assembled.
// Arguments:
//   kind = "vertical" or "horizontal".
//   pivot = concave fold origin [x, y, z] at theta = 90.
// Example:
//   p90_flatten("vertical", [0, 0, 0]) cube([10, 2, 30]);  // a wall slab, unfolded onto the bed
module p90_flatten(kind, pivot) {
  assert(kind == "vertical" || kind == "horizontal", str("p90_flatten: unknown kind ", kind));
  flat = p90_fold_motion(180, pivot);
  if (kind == "horizontal")
    translate(flat - pivot) children();
  else
    translate(flat) rotate([-90, 0, 0]) translate(-pivot) children();
}

// Module: p90_box()
// Usage:
//   p90_box(x, y, z);
// Description:
//   The axis-aligned box [x[0], x[1]] x [y[0], y[1]] x [z[0], z[1]]: sweep regions and blocks of
//   the spatial segmentation (paper Eq. 3-4), in the popped-up frame.
// Arguments:
//   x = [x0, x1].
//   y = [y0, y1].
//   z = [z0, z1].
// Example:
//   p90_box([0, 10], [-5, 0], [2, 8]);
module p90_box(x, y, z) {
  translate([x[0], y[0], z[0]]) cube([x[1] - x[0], y[1] - y[0], z[1] - z[0]]);
}

// Module: p90_outline_cut()
// Usage:
//   p90_outline_cut(x, y, [top=], [g=], [T=]) children();
// Description:
//   The cut-out a component leaves in its ancestors' patches: the outline of its children (its
//   trimmed patches, flat frame) projected onto the bed, offset by g, kept within the band
//   x in [x[0], x[1]], y in [y[0], y[1]] (so it never crosses the component's own concave
//   hinges), through the slab from z = -T - 1 up to top. Subtract it from a patch.
//   Reference: its offset(delta = g) (mitred) of the children's projections, united, is what
//   the native engine's outline_rings() matches with Clipper's mitre join.
// Arguments:
//   x = [x0, x1] band along the folds (the component's width widened by g).
//   y = [y0, y1] band across the folds (the component's flat footprint).
//   top = upper end of the cut. Default: 1
//   fill = polygons added to the grown outline: its holes, so no material of the ancestor is
//          left floating inside a ring. Default: []
//   g = the gap. Default: $g
//   T = patch thickness. Default: $T
module p90_outline_cut(x, y, top=1, fill=[], g=$g, T=$T) {
  translate([0, 0, -T - 1]) linear_extrude(height = T + 1 + top)
    intersection() {
      union() {
        // Each child projected alone and the projections united in 2D: OpenSCAD 2025's Manifold
        // offset of the projection of their 3D union lost area where two trimmed patches meet
        // at a fold (the authors' bunny at g_f = 0.4), and CGAL need not unite them in 3D.
        offset(delta = g) union() for (i = [0:1:$children - 1]) projection() children(i);
        for (p = fill) polygon(p);
      }
      translate([x[0], y[0]]) square([x[1] - x[0], y[1] - y[0]]);
    }
}
