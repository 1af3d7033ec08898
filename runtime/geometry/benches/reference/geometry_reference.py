"""Reference timings for docs/performance.md: trimesh mass properties and manifold3d
booleans on the same meshes as benches/geometry.rs.

    python -m venv /work/targets/geometry-venv
    /work/targets/geometry-venv/bin/pip install trimesh manifold3d numpy
    /work/targets/geometry-venv/bin/python benches/reference/geometry_reference.py

Each case is timed end to end as the Rust benchmark is (construction of the operands,
the operation, and the result as a mesh), best and median of repeated runs.
"""
import statistics
import time

import manifold3d as mf
import numpy as np
import trimesh


def timeit(fn, repeat):
    fn()  # warm up
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts), statistics.median(ts)


def report(name, fn, repeat):
    best, median = timeit(fn, repeat)
    print(f"{name:40s} best {best * 1e3:10.3f} ms   median {median * 1e3:10.3f} ms")


# mass_properties/sphere_1m: the same sphere as the Rust bench (Manifold tessellation,
# 4*354 segments = 1 002 528 triangles), mass properties only (mesh built beforehand;
# trimesh caches properties, so a fresh Trimesh is made from the arrays every run).
m = mf.Manifold.sphere(1.0, 4 * 354).to_mesh()
verts = np.asarray(m.vert_properties, dtype=np.float64)[:, :3]
faces = np.asarray(m.tri_verts, dtype=np.int64)
print("sphere_1m triangles:", len(faces))


def trimesh_mass():
    t = trimesh.Trimesh(vertices=verts, faces=faces, process=False, validate=False)
    return t.mass_properties


report("trimesh mass_properties/sphere_1m", trimesh_mass, 10)

ico = trimesh.creation.icosphere(subdivisions=4)
iv, iff = ico.vertices.copy(), ico.faces.copy()
report(
    "trimesh mass_properties/icosphere_5120",
    lambda: trimesh.Trimesh(vertices=iv, faces=iff, process=False).mass_properties,
    200,
)


def union_spheres():
    a = mf.Manifold.sphere(1.0, 256)
    b = mf.Manifold.sphere(1.0, 256).translate([0.5, 0.0, 0.0])
    return (a + b).to_mesh()


print("union triangles:", len(union_spheres().tri_verts))
report("manifold3d csg/union_two_spheres_32k", union_spheres, 20)


def cube_minus_ball():
    return (mf.Manifold.cube([1, 1, 1], True) - mf.Manifold.sphere(0.65, 128)).to_mesh()


report("manifold3d csg/cube_minus_ball_128", cube_minus_ball, 50)
