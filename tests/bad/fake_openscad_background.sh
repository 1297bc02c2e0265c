#!/bin/sh
# popup90 bad-input corpus: an openscad that exits at once, leaving a background child that holds
# its output open (popup90 must take the exit, not wait for the pipe to close), and no STL.
case "$1" in --version) echo "OpenSCAD version 2021.01" >&2; exit 0;; --help) echo "usage" >&2; exit 0;; esac
sleep 100000 &
echo $! > fake_tool.pid
exit 0
