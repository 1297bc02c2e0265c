#!/bin/sh
# popup90 bad-input corpus: an openscad that answers --version, starts writing its output (a part
# file beside it, as a real tool might), then never finishes.
case "$1" in --version) echo "OpenSCAD version 2021.01" >&2; exit 0;; --help) echo "usage" >&2; exit 0;; esac
while [ $# -gt 0 ]; do
  if [ "$1" = "-o" ]; then echo "solid partial" > "$2.part"; fi
  shift
done
echo $$ > fake_tool.pid
exec sleep 100000
