"""Meshes from Python: arrays in and out, files, errors as exceptions with
the library's detail, deterministic freeing, no leak over 1000 cycles."""
import array
import gc
import math
import os
import sys

import wgpy
from wgpy import check, close, raises, skip, SCRATCH

import weingarten as wg

# a 3 x 2 grid of quads (12 vertices), and a pentagon beside a triangle
V = [(float(i), float(j), 0.1 * i * j) for j in range(3) for i in range(4)]
Q = [(j * 4 + i, j * 4 + i + 1, (j + 1) * 4 + i + 1, (j + 1) * 4 + i)
     for j in range(2) for i in range(3)]

with wg.Mesh.from_arrays(V, Q) as m:
    check("from_arrays_sizes", (m.num_vertices, m.num_faces, m.num_edges) == (12, 6, 17),
          str((m.num_vertices, m.num_faces, m.num_edges)))
    check("from_arrays_faces", m.faces == Q, str(m.faces[:2]))
    check("vertex", m.vertex(5) == V[5] and m.vertex(11) == V[11], str(m.vertex(5)))
    raises("vertex_range", IndexError, lambda: m.vertex(12))
    flat = list(m.vertices.ravel()) if wg.has_numpy() else list(m.vertices)
    check("from_arrays_vertices", flat == [x for p in V for x in p], str(flat[:6]))
    st = m.stats()
    check("stats", st["quads"] == 6 and st["boundary_loops"] == 1 and st["boundary_vertices"] == 10,
          str(st))
    # moving the points keeps the connectivity
    moved = [(x, y, z + 1.0) for x, y, z in V]
    m.vertices = moved
    got = list(m.vertices.ravel()) if wg.has_numpy() else list(m.vertices)
    check("set_vertices", got == [x for p in moved for x in p], str(got[:6]))
    raises("set_vertices_nan", ValueError, lambda: setattr(m, "vertices", [float("nan")] * 36))
    raises("set_vertices_count", ValueError, lambda: setattr(m, "vertices", [0.0] * 35))
    # round trip through OBJ and PLY files (exact: 17 significant digits)
    for ext in ("obj", "ply"):
        path = os.path.join(SCRATCH, "py_roundtrip." + ext)
        m.write(path)
        with wg.Mesh.read(path) as r:
            a = list(r.vertices.ravel()) if wg.has_numpy() else list(r.vertices)
            check("roundtrip_" + ext, a == got and r.faces == Q, "%s %s" % (a[:3], r.faces[:1]))
    raises("write_bad_extension", ValueError, lambda: m.write(os.path.join(SCRATCH, "x.stl")))

# mixed faces, array('d') input
with wg.Mesh.from_arrays(array.array("d", [0, 0, 0, 1, 0, 0, 1.5, 1, 0, 0.5, 1.6, 0, -0.5, 1, 0, 2.5, 0.2, 0]),
                         [(0, 1, 2, 3, 4), (1, 5, 2)]) as m:
    check("mixed_faces", m.faces == [(0, 1, 2, 3, 4), (1, 5, 2)] and m.stats()["triangles"] == 1,
          str(m.faces))

# binary STL from bytes, welded (a tetrahedron, one corner 1e-6 off)
import struct  # noqa: E402
tet = [((0, 0, 0), (0, 1, 0), (1, 0, 0)), ((0, 0, 0), (0, 0, 1), (0, 1, 0)),
       ((0, 0, 0), (1, 0, 0), (0, 0, 1)), ((1, 0, 1e-6), (0, 1, 0), (0, 0, 1))]
stl = b"binary tet".ljust(80, b" ") + struct.pack("<I", 4) + b"".join(
    struct.pack("<12fH", 0, 0, 0, *[x for c in t for x in c], 0) for t in tet)
with wg.Mesh.from_string(stl, "tet.stl") as a, \
        wg.Mesh.from_string(stl, "tet.stl", weld_tolerance=1e-5) as w:
    check("stl_weld", (a.num_vertices, w.num_vertices, w.stats()["boundary_loops"]) == (5, 4, 0),
          str((a.num_vertices, w.num_vertices)))
raises("stl_weld_negative", wg.Error, lambda: wg.Mesh.from_string(stl, "t.stl", weld_tolerance=-1),
       lambda e: e.status_name == "WG_ERR_INVALID_ARG")

# errors: the status and the detail of wg_error
def is_error(name, fn, status, **detail):
    def test(e):
        ok = e.status_name == status and e.status == wg.STATUS_NAMES.index(status)
        for k, v in detail.items():
            ok = ok and getattr(e, k) == v
        return ok and e.message and e.what
    raises(name, wg.Error, fn, test)


is_error("error_parse_line", lambda: wg.Mesh.from_string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n",
                                                         "bad.obj"),
         "WG_ERR_PARSE", file="bad.obj", line=4)
is_error("error_index_range", lambda: wg.Mesh.from_arrays([(0, 0, 0), (1, 0, 0), (0, 1, 0)],
                                                          [(0, 1, 7)]),
         "WG_ERR_INDEX_RANGE", index=0)
is_error("error_nonfinite", lambda: wg.Mesh.from_arrays([(0, 0, 0), (1, float("nan"), 0), (0, 1, 0)],
                                                        [(0, 1, 2)]),
         "WG_ERR_NONFINITE", index=1)
is_error("error_nonmanifold", lambda: wg.Mesh.from_arrays(
    [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)], [(0, 1, 2), (0, 1, 3), (1, 0, 4)]),
    "WG_ERR_NONMANIFOLD_EDGE")
is_error("error_io", lambda: wg.Mesh.read(os.path.join(SCRATCH, "no", "such.obj")), "WG_ERR_IO")
is_error("error_small_face", lambda: wg.Mesh.from_arrays([(0, 0, 0), (1, 0, 0)], [(0, 1)]),
         "WG_ERR_FACE_TOO_SMALL", index=0)
raises("error_message_names_file", wg.Error,
       lambda: wg.Mesh.from_string("v 0 0\n", "short.obj"),
       lambda e: "short.obj:1" in str(e) and "WG_ERR_PARSE" in str(e))
raises("error_vertices_shape", ValueError, lambda: wg.Mesh.from_arrays([0.0] * 7, [(0, 1, 2)]))
raises("error_option_name", ValueError,
       lambda: wg.Mesh.grid("sphere", 5, 5, u=(0.1, 3), v=(0, 6)).panel(no_such_option=1))
raises("error_surface_name", ValueError, lambda: wg.Mesh.grid("klein", 5, 5))
m = wg.Mesh.from_arrays(V, Q)
m.close()
m.close()  # twice is fine
raises("closed_mesh", ValueError, lambda: m.num_vertices)

# grids: a built-in surface and a Python function agree
with wg.Mesh.grid("sphere", 9, 7, u=(0.3, 2.8), v=(-1.2, 1.2), a=2.0) as s, \
        wg.Mesh.grid(lambda u, v: (2 * math.cos(v) * math.cos(u), 2 * math.cos(v) * math.sin(u),
                                   2 * math.sin(v)), 9, 7, u=(0.3, 2.8), v=(-1.2, 1.2)) as f:
    a = list(s.vertices.ravel()) if wg.has_numpy() else list(s.vertices)
    b = list(f.vertices.ravel()) if wg.has_numpy() else list(f.vertices)
    check("grid_python_function", s.num_faces == 48 and max(abs(x - y) for x, y in zip(a, b)) < 1e-14,
          "%d faces, max difference %.3g" % (s.num_faces, max(abs(x - y) for x, y in zip(a, b))))
raises("grid_function_raises", ZeroDivisionError, lambda: wg.Mesh.grid(lambda u, v: (1 / 0, 0, 0), 3, 3))


# no leak: 1000 create/free cycles of a mesh, its curvature and a copy.
# One cycle holds ~80 kB of C memory, so a leak of any of them would grow
# the resident size by tens of MB; the bar is 4 MB.
def rss_kb():
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024
    except (OSError, ValueError):
        return None


def cycle():
    with wg.Mesh.grid("catenoid", 15, 15, u=(-1, 1), v=(0, 3)) as g:
        g.curvature()
        with g.copy() as c:
            c.check()
        try:
            wg.Mesh.from_string("v 0 0 0\nf 1 2 3\n", "leak.obj")
        except wg.Error:
            pass


if rss_kb() is None:
    skip("no_leak_1000_cycles", "/proc/self/statm not readable")
else:
    for _ in range(100):
        cycle()
    gc.collect()
    before = rss_kb()
    for _ in range(1000):
        cycle()
    gc.collect()
    grew = rss_kb() - before
    check("no_leak_1000_cycles", grew < 4096, "resident size grew by %d kB" % grew)

# the rest of the surface: cube sphere, checks, a rendered picture
with wg.Mesh.cube_sphere(3, 2.0) as cs:
    st, ck = cs.stats(), cs.check()
    v = list(cs.vertices.ravel()) if wg.has_numpy() else list(cs.vertices)
    radius = max(abs(math.sqrt(v[i] ** 2 + v[i + 1] ** 2 + v[i + 2] ** 2) - 2.0)
                 for i in range(0, len(v), 3))
    check("cube_sphere", st["faces"] == 54 and st["euler_characteristic"] == 2 and
          radius < 1e-14 and ck["folded_faces"] == 0 and ck["components"] == 1,
          "%s, radius error %.3g, %s" % (st["faces"], radius, ck))
    png = os.path.join(SCRATCH, "py_cube_sphere.png")
    cs.render_png(png, 120, 90, face_labels=[f % 5 for f in range(54)], supersample=1)
    sys.path.insert(0, os.path.join(wgpy.ROOT, "tests"))
    import png_decode  # noqa: E402
    pix, info = png_decode.decode(open(png, "rb").read())
    colours = {pix[i:i + 3] for i in range(0, len(pix), 4)}
    check("render_png", "w=120 h=90" in info and len(colours) > 5, "%s, %d colours" % (
        info, len(colours)))
    raises("render_png_labels", ValueError, lambda: cs.render_png(png, 10, 10, face_labels=[0]))
    raises("render_png_option", ValueError, lambda: cs.render_png(png, 10, 10, bogus=1))

# numpy: arrays in and out when importable
if wg.has_numpy():
    import numpy as np
    P = np.array(V)
    with wg.Mesh.from_arrays(P, np.array(Q)) as m:
        vv = m.vertices
        check("numpy_vertices", isinstance(vv, np.ndarray) and vv.shape == (12, 3) and
              np.array_equal(vv, P), str(type(vv)))
        c = m.curvature()
        check("numpy_curvature", isinstance(c.k1, np.ndarray) and c.k1.shape == (12,) and
              c.d1.shape == (12, 3) and c.flags.dtype == np.uint8, str(c.d1.shape))
        m.vertices = P * 2.0
        check("numpy_set_vertices", np.array_equal(m.vertices, 2.0 * P), "")
else:
    skip("numpy_arrays", "numpy is not importable in %s" % os.path.realpath(__import__("sys").executable))
wgpy.finish()
