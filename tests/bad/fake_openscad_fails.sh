#!/bin/sh
# popup90 bad-input corpus: an openscad that fails every render.
case "$1" in --version) echo "OpenSCAD version 2021.01" >&2; exit 0;; --help) echo "usage" >&2; exit 0;; esac
echo "segmentation fault (pretend)" >&2
exit 139
