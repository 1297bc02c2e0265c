#include "popup90/products/svg.hpp"

#include <cstdio>
#include <sstream>

#include "popup90/geom/projection.hpp"

namespace popup90 {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

}  // namespace

std::string flat_pattern_svg(const Kinematics& k, const PrintParams& p, const Mesh& print) {
  const Rect card = k.card();
  // Material seen from above.
  const std::vector<Ring> material = project_up(print, 0.001);

  // SVG y runs down: flip the unfolded coordinate so the wall is at the top, as on the bed.
  const double W = card.width(), H = card.length();
  auto X = [&](double x) { return num(x - card.x0); };
  auto Y = [&](double y) { return num(card.y1 - y); };
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(W) << "mm\" height=\"" << num(H)
    << "mm\" viewBox=\"0 0 " << num(W) << " " << num(H) << "\">\n"
    << "  <title>popup90 flat pattern: cut (black), valley fold (blue, dashed), mountain fold (red, dash-dot)</title>\n"
    << "  <g id=\"cut\" fill=\"none\" stroke=\"black\" stroke-width=\"0.1\">\n";
  for (const auto& ring : material) {
    o << "    <path class=\"cut\" d=\"";
    for (size_t i = 0; i < ring.size(); ++i) o << (i ? " L " : "M ") << X(ring[i][0]) << " " << Y(ring[i][1]);
    o << " Z\"/>\n";
  }
  o << "  </g>\n";
  auto fold = [&](const char* cls, double x0, double x1, double y) {
    o << "    <line class=\"" << cls << "\" x1=\"" << X(x0) << "\" y1=\"" << Y(y) << "\" x2=\"" << X(x1) << "\" y2=\""
      << Y(y) << "\"/>\n";
  };
  o << "  <g id=\"valley\" stroke=\"blue\" stroke-width=\"0.1\" stroke-dasharray=\"1 0.5\">\n";
  for (const auto& h : hinge_pieces(k, p, 0, PatchKind::vertical)) fold("valley", h.x0, h.x1, 0);
  for (const auto& g : k.components()) {
    if (g.id == 0) continue;
    for (const auto& h : hinge_pieces(k, p, g.id, PatchKind::vertical)) fold("valley", h.x0, h.x1, g.Y_V);
    for (const auto& h : hinge_pieces(k, p, g.id, PatchKind::horizontal)) fold("valley", h.x0, h.x1, g.Y_H);
  }
  o << "  </g>\n  <g id=\"mountain\" stroke=\"red\" stroke-width=\"0.1\" stroke-dasharray=\"1 0.3 0.2 0.3\">\n";
  for (const auto& g : k.components())
    if (g.id != 0) fold("mountain", g.x0, g.x1, g.Y_C);
  o << "  </g>\n</svg>\n";
  return o.str();
}

}  // namespace popup90
