#!/usr/bin/env python3
"""accuracy: every method is measured against the exact limit surface.

Bfr's surface near an extraordinary vertex is a patch approximation to
Subdivision::kApproxLevelSmooth (4); Far's limit masks are exact. On the
cube (eight valence-3 vertices, one base face per patch) with the height
scaled to nothing, measured against Bfr's level-4 surface (the old reference)
Far's error levels off; against the default reference (level 10) it
converges. Uniform Bfr tessellates the reference's surface and converges on
both. The adaptive rule works on a refined cage at the tessellator's level,
where the approximation is too small to show: its errors are the same
against both references."""
import csv, subprocess, sys, pathlib

binary, cube_scene, out = sys.argv[1:4]


def run(level):
    d = pathlib.Path(out) / ("level%s" % level)
    cmd = [binary, "accuracy", "--scene", cube_scene, "--size", "320x180", "--tolerances", "1", "--dicing", "2",
           "--reps", "1", "--hausdorff-samples", "0", "--max-vertices", "1.1e5", "--far-max-vertices", "1.1e5",
           "--height-scale", "1e-12", "--threads", "2", "--out", str(d)]
    if level is not None:
        cmd += ["--reference-approx-level", str(level)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(d / "results.csv")))
    return {(r["method"], float(r["param"])): float(r["max_error_px"]) for r in rows}


old, exact = run(4), run(None)
for key in sorted(exact):
    print("%-12s %4g  level 4 %.4f  exact %.4f px" % (key[0], key[1], old[key], exact[key]))
far = lambda e, L: e[("far_uniform", L)]
uni = lambda e, L: e[("uniform", L)]
# Against the level-4 surface: Far levels off (L6 -> L7 does not fall), uniform
# Bfr converges.
assert far(old, 7) > 0.12 and far(old, 7) > 0.8 * far(old, 6), (far(old, 6), far(old, 7))
assert uni(old, 7) < 0.03, uni(old, 7)
# Against the exact surface: Far converges (its error more than halves per
# level, as a refinement's should), and so does uniform Bfr on it, to the
# same errors: two independent evaluations of the limit (Far's masks at
# Far's vertices, Bfr's patches at Bfr's) meeting on it. (On the level-4
# surface uniform's L7 is lower, 0.016 px: Bfr's patches there are smoother
# than the limit, whose behaviour at an extraordinary vertex no polynomial
# patch has.)
assert far(exact, 7) < 0.06 and far(exact, 7) < 0.5 * far(exact, 6), (far(exact, 6), far(exact, 7))
assert uni(exact, 7) < 0.5 * uni(exact, 6), (uni(exact, 6), uni(exact, 7))
for L in (6, 7):
    assert abs(uni(exact, L) - far(exact, L)) < 0.1 * far(exact, L), (L, uni(exact, L), far(exact, L))
# The two references agree away from the extraordinary vertices: the coarse
# levels, whose error is the tessellation's, not the approximation's.
for L in (1, 2, 3):
    assert abs(far(old, L) - far(exact, L)) < 0.02 * far(exact, L), L
# The adaptive rule on its refined cage: the same errors.
a_old, a_exact = old[("adaptive", 1.0)], exact[("adaptive", 1.0)]
assert abs(a_old - a_exact) < 1e-3 and a_exact <= 1.0, (a_old, a_exact)
print("ok")
