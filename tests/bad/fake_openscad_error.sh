#!/bin/sh
# popup90 bad-input corpus: an openscad that reports an error but exits 0.
case "$1" in --version) echo "OpenSCAD version 2021.01" >&2; exit 0;; --help) echo "usage" >&2; exit 0;; esac
echo "ERROR: Parser error in file bad.scad, line 3: syntax error" >&2
exit 0
