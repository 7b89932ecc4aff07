#!/usr/bin/env bash
# STYLE.md §1: no GL, GLFW or EGL header anywhere in src/core.
set -u
n=$(ls "$1"/*.h "$1"/*.cpp 2>/dev/null | wc -l)
if [ "$n" -lt 20 ]; then echo "only $n source files in $1: wrong directory?"; exit 1; fi
hits=$(grep -nE '#\s*include\s*[<"](GL/|GLES|EGL/|epoxy/|GLFW/|glad|imgui)' "$1"/*.h "$1"/*.cpp)
if [ -n "$hits" ]; then echo "GL header in core:"; echo "$hits"; exit 1; fi
echo "src/core is GL-free ($(ls "$1"/*.h "$1"/*.cpp | wc -l) files checked)"
