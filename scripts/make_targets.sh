#!/usr/bin/env bash
# Makes the target meshes of the examples (never committed): OpenSCAD-modelled ones, the
# public-domain Stanford bunny of npm's `bunny` package, and meshes of Debian's libcgal-demo.
set -euo pipefail
cd "$(dirname "$0")/.."
ex=examples
made() { [ -s "$1" ] && echo "targets: $1 is there" || return 1; }
for t in torus tower; do
  made "$ex/$t/$t.stl" || { echo "targets: rendering $ex/$t/$t.stl"; openscad -q -o "$ex/$t/$t.stl" "$ex/$t/${t}_target.scad"; }
done
if ! made "$ex/bunny/bunny.off"; then
  npm install --silent --no-audit --no-fund --prefix build/npm bunny@1.0.1 >/dev/null
  node "$ex/bunny/bunny_target.js" build/npm/node_modules "$ex/bunny/bunny.off"
  echo "targets: wrote $ex/bunny/bunny.off (npm bunny, public domain)"
fi
if ! made "$ex/double-torus/double-torus-example.off"; then
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -O data/meshes/double-torus-example.off > "$ex/double-torus/double-torus-example.off.tmp"
  mv "$ex/double-torus/double-torus-example.off.tmp" "$ex/double-torus/double-torus-example.off"
  echo "targets: wrote $ex/double-torus/double-torus-example.off (libcgal-demo)"
fi
