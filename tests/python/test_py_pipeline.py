"""The pipeline from Python gives the C API's figures on the same meshes:
the C side is the wg tool (the same header compiled into its own binary),
the Python side the module over build/libweingarten.so. Curvature,
paneling (the Table-1 row), isometric bending with handles, Weingarten
design and measurement, clustering; a shared real mesh when ../shared is
there. Errors of the pipeline come back as exceptions."""
import csv
import io
import json
import os

import wgpy
from wgpy import check, close, raises, skip, run_wg, SCRATCH, SHARED

import weingarten as wg


def flat(a):
    return list(a.ravel()) if wg.has_numpy() else list(a)


def obj_vertices(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                out.extend(float(x) for x in line.split()[1:4])
    return out


def max_rel(a, b):
    scale = max(1e-300, max(abs(x) for x in b))
    return max(abs(x - y) for x, y in zip(a, b)) / scale if len(a) == len(b) else float("inf")


cat_path = os.path.join(SCRATCH, "py_catenoid.obj")
with wg.Mesh.grid("catenoid", 13, 13, u=(-1.0, 1.0), v=(0.0, 3.0)) as m:
    m.write(cat_path)

meshes = [("catenoid", cat_path)]
shared_mesh = os.path.join(SHARED, "data", "meshes", "cmc1.obj")
if os.path.exists(shared_mesh):
    meshes.append(("cmc1", shared_mesh))
else:
    skip("shared_mesh_cmc1", "%s not found (the shared folder is not beside the project)"
         % shared_mesh)

for tag, path in meshes:
    mesh = wg.Mesh.read(path)
    # curvature: every column of wg curvature's CSV, vertices and faces
    for at, flag in (("vertices", []), ("faces", ["--faces"])):
        rc, out, err = run_wg("curvature", path, "-o", "-", *flag)
        rows = list(csv.DictReader(io.StringIO(out)))
        c = mesh.curvature(at=at)
        worst = 0.0
        for name in ("k1", "k2", "H", "K"):
            worst = max(worst, max_rel(flat(getattr(c, name)), [float(r[name]) for r in rows]))
        check("%s_curvature_%s_as_wg" % (tag, at),
              rc in (0, 1) and len(rows) == c.count and worst <= 1e-12,
              "exit %d, %d rows for %d, worst relative difference %.3g" % (rc, len(rows), c.count, worst))

    # paneling: the Table-1 row of wg panel --json
    outdir = os.path.join(SCRATCH, "py_panel_" + tag)
    rc, out, err = run_wg("panel", path, "--json", "--out", outdir)
    row = json.loads(out) if out.strip() else {}
    with mesh.panel() as p:
        keys = ("gap_median", "gap_max", "kink_median_deg", "kink_max_deg", "ref_rms", "cost")
        worst = max(abs(p.report[k] - row.get(k, float("nan"))) / max(abs(row.get(k, 1.0)), 1e-300)
                    for k in keys) if row else float("inf")
        check("%s_panel_as_wg" % tag,
              row and p.report["molds"] == row["molds"] and p.report["panels"] == row["panels"] and
              p.report["seam_samples"] == row["seam_samples"] and
              p.lm_iterations == row["lm_iterations"] and worst <= 1e-9,
              "molds %s/%s, worst relative difference %.3g" % (p.report["molds"], row.get("molds"), worst))
        # the labels as wg wrote them (labels.csv)
        with open(os.path.join(outdir, "labels.csv")) as f:
            wg_labels = [int(line.split(",")[1]) for line in f.read().split("\n")[1:] if line]
        labels = flat(p.labels)
        check("%s_panel_labels_as_wg" % tag, labels == wg_labels and
              len(set(labels)) == p.num_molds,
              "%d labels, %d from wg" % (len(labels), len(wg_labels)))
        # placed panels as wg wrote them: panels.obj holds a 5 x 5 grid of
        # wg_panel_point per panel (%.9g), row by row in v; its centre is
        # (u, v) = (0.5, 0.5)
        grid = obj_vertices(os.path.join(outdir, "panels.obj"))
        worst = 0.0
        for panel in (0, mesh.num_faces // 2, mesh.num_faces - 1):
            q = p.point(panel, 0.5, 0.5)
            w = grid[3 * (25 * panel + 12):3 * (25 * panel + 12) + 3]
            worst = max([worst] + [abs(a - b) / max(1.0, abs(b)) for a, b in zip(q, w)])
        check("%s_panel_point_as_wg" % tag, len(grid) == 75 * mesh.num_faces and worst <= 1e-8,
              "%d grid points, worst difference %.3g" % (len(grid) // 3, worst))
    if tag != "catenoid":
        mesh.close()
        continue

    # isometric bending with two handles: wg deform with the same settings
    v = flat(mesh.vertices)
    hfile = os.path.join(SCRATCH, "py_handles.txt")
    last = mesh.num_vertices - 1
    targets = [(0, (v[0] + 0.3, v[1], v[2] + 0.1)), (last, tuple(v[3 * last:3 * last + 3]))]
    with open(hfile, "w") as f:
        for i, t in targets:
            f.write("%d %.17g %.17g %.17g\n" % ((i,) + t))
    outp = os.path.join(SCRATCH, "py_bent.obj")
    rc, out, err = run_wg("deform", path, "--handles", hfile, "-o", outp, "--json")
    row = json.loads(out) if out.strip() else {}
    with mesh.bend(targets, fairness=0.1, fairness_rounds=2) as b:
        rep = b.solve()
        diff = max_rel(flat(b.positions), obj_vertices(outp))
        check("bend_as_wg_deform", row and rep["iterations"] == row["iterations"] and diff <= 1e-12,
              "iterations %s/%s, positions differ by %.3g relative" % (rep["iterations"],
                                                                      row.get("iterations"), diff))
        iso = mesh.isometry_error(b.positions)
        close("bend_isometry_measure", iso["diag_rel_max"], rep["error"]["diag_rel_max"], 1e-12)
        # the same handles from a handle file's text
    with mesh.bend(open(hfile).read(), fairness=0.1, fairness_rounds=2) as b2:
        b2.solve()
        check("bend_handle_text", max_rel(flat(b2.positions), obj_vertices(outp)) <= 1e-12, "")
        # dragging: move a handle, re-solve warm
        b2.move(0, (v[0] + 0.35, v[1], v[2] + 0.1))
        r2 = b2.resolve()
        p0 = flat(b2.positions)[:3]
        check("bend_drag", abs(p0[0] - (v[0] + 0.35)) < 0.02, "handle 0 at x %.4f, target %.4f (%s)"
              % (p0[0], v[0] + 0.35, r2["stop"]))
        # frozen Gauss-Newton re-solve while dragging further: isometric again
        b2.move(0, (v[0] + 0.4, v[1], v[2] + 0.1))
        r3 = b2.resolve(frozen_iterations=5)
        iso3 = mesh.isometry_error(b2.positions)
        check("bend_drag_frozen", r3["iterations"] >= 1 and iso3["diag_rel_max"] < 0.01 and
              abs(flat(b2.positions)[0] - (v[0] + 0.4)) < 0.03,
              "diag %.3g, x %.4f (%s)" % (iso3["diag_rel_max"], flat(b2.positions)[0], r3["stop"]))
    raises("bend_bad_handle", wg.Error, lambda: mesh.bend([(10 ** 6, (0, 0, 0))]),
           lambda e: e.status_name in ("WG_ERR_INDEX_RANGE", "WG_ERR_INVALID_ARG"))
    raises("bend_bad_option", ValueError, lambda: mesh.bend(targets, fairnes=0.1))

    # Weingarten design and measurement: wg weingarten
    outw = os.path.join(SCRATCH, "py_cmc.obj")
    rc, out, err = run_wg("weingarten", path, "--relation", "cmc", "-o", outw, "--json")
    row = json.loads(out) if out.strip() else {}
    pos, rep = mesh.weingarten_design("cmc")
    diff = max_rel(flat(pos), obj_vertices(outw))
    check("design_as_wg_weingarten", row and rep["relation"] == row["relation"] and
          rep["iterations"] == row["iterations"] and diff <= 1e-12,
          "%s/%s, iterations %s/%s, positions differ by %.3g" % (
              rep["relation"], row.get("relation"), rep["iterations"], row.get("iterations"), diff))
    close("design_deviation_as_wg", rep["deviation_max"], row.get("deviation_max", float("nan")), 1e-12)
    rc, out, err = run_wg("weingarten", path, "--measure", "--json")
    row = json.loads(out) if out.strip() else {}
    me = mesh.weingarten_measure(min_rings=2)
    close("measure_rho_as_wg", me["rho"], row.get("rho", float("nan")), 1e-12)
    close("measure_spread_as_wg", me["spread"], row.get("spread", float("nan")), 1e-12)

    # a caller's relation as a Python function: F = H - c by finite
    # differences and with its gradient, against the cmc preset
    cval = float(rep["relation"].split(":")[1])  # the input's best H (converges)
    pa, ra = mesh.weingarten_design("cmc:%r" % cval)
    pf, rf = mesh.weingarten_design(wg.Relation(lambda H, K: H - cval))
    pg, rg = mesh.weingarten_design(wg.Relation(lambda H, K: (H - cval, 1.0, 0.0), gradient=True))
    check("design_python_relation_gradient", max_rel(flat(pg), flat(pa)) <= 1e-9,
          "differs from cmc by %.3g" % max_rel(flat(pg), flat(pa)))
    check("design_python_relation_fd", ra["stop"] == rf["stop"] and max_rel(flat(pf), flat(pa)) <= 1e-6,
          "differs from cmc by %.3g" % max_rel(flat(pf), flat(pa)))

    def boom(H, K):
        raise KeyError("from the callback")
    raises("design_relation_raises", KeyError, lambda: mesh.weingarten_design(wg.Relation(boom)))
    raises("design_bad_relation", wg.Error, lambda: mesh.weingarten_design("cmc:x"),
           lambda e: e.status_name in ("WG_ERR_PARSE", "WG_ERR_INVALID_ARG"))
    mesh.close()

# the fewest molds for a tolerance: the same answer and curve as wg panel
small = os.path.join(SCRATCH, "py_search.obj")
with wg.Mesh.grid("catenoid", 9, 9, u=(-1.0, 1.0), v=(0.0, 3.0)) as m9:
    m9.write(small)
    rc, out, err = run_wg("panel", small, "--gap-tol", "0.004", "--kink-tol", "0.8",
                          "--iterations", "20", "--no-baseline", "--json")
    row = json.loads(out) if out.strip() else {}
    p9, rep9 = m9.fewest_molds(0.004, 0.8, max_iterations=20, skip_baseline=1)
    ts = row.get("tolerance_search", {})
    curve = [list(c) for c in rep9["curve"]]
    check("fewest_molds_as_wg", ts and rep9["met"] == ts["met"] and rep9["molds"] == ts["molds"] and
          rep9["gap"] == ts["gap"] and rep9["kink_deg"] == ts["kink_deg"] and
          curve == row.get("molds_curve") and p9.num_molds == rep9["molds"],
          "%s vs %s" % ((rep9["met"], rep9["molds"], curve), (ts, row.get("molds_curve"))))
    p9.close()
    raises("fewest_molds_bad_tolerance", wg.Error, lambda: m9.fewest_molds(0.0, 1.0),
           lambda e: e.status_name == "WG_ERR_INVALID_ARG")

    # progress from Python: every trial step of the joint fit (as many as
    # lm_iterations, the cost never rising) and of the baseline; a true
    # return stops that fit; an exception in it stops the fit and comes back
    calls = []

    def log(stage, iteration, cost, seconds):
        calls.append((stage, iteration, cost))
        return False
    with m9.panel(progress=log, max_iterations=20) as p:
        joint = [c for c in calls if c[0] == "joint"]
        base = [c for c in calls if c[0] == "baseline"]
        rises = sum(1 for a, b in zip(joint, joint[1:]) if b[2] > a[2] * (1 + 1e-12))
        check("panel_progress", len(joint) == p.lm_iterations and 0 < len(base) <= 20 and
              rises == 0 and [c[1] for c in joint] == list(range(1, len(joint) + 1)),
              "%d joint calls for %d iterations, %d baseline calls, %d rises"
              % (len(joint), p.lm_iterations, len(base), rises))
    with m9.panel(progress=lambda stage, i, c, t: stage == "joint" and i >= 3,
                  max_iterations=20) as p:
        check("panel_progress_stops", p.lm_iterations == 3 and p.lm_stop == "callback",
              "%d iterations, stop %s" % (p.lm_iterations, p.lm_stop))
    raises("panel_progress_raises", ZeroDivisionError,
           lambda: m9.panel(progress=lambda *a: 1 / 0, max_iterations=5))
    raises("panel_progress_not_callable", TypeError, lambda: m9.panel(progress=3))
    fits = []

    def count_fits(stage, iteration, cost, seconds):
        if stage == "joint" and iteration == 1:
            fits.append(1)
        return False
    p9b, rep9b = m9.fewest_molds(0.004, 0.8, max_iterations=20, skip_baseline=1,
                                 progress=count_fits)
    check("fewest_molds_progress", len(fits) == rep9b["probes"] + rep9b["full_fits"] and
          rep9b["molds"] == rep9["molds"],
          "%d fits seen, %d probes + %d full fits" % (len(fits), rep9b["probes"],
                                                      rep9b["full_fits"]))
    p9b.close()

    # the joint fits on conjugate-gradient steps: what wg panel --linear-solver
    # pcg gives; "auto" at 64 panels is the exact steps, bit for bit
    rc, out, err = run_wg("panel", small, "--linear-solver", "pcg", "--iterations", "20",
                          "--json")
    row = json.loads(out) if out.strip() else {}
    with m9.panel(linear_solver="pcg", max_iterations=20) as pp, \
            m9.panel(linear_solver="cholesky", max_iterations=20) as pc, \
            m9.panel(max_iterations=20) as pa:
        check("panel_pcg_as_wg", row and pp.report["gap_max"] == row["gap_max"] and
              pp.report["kink_max_deg"] == row["kink_max_deg"] and
              pp.baseline["gap_max"] == row["baseline"]["gap_max"],
              "%s vs %s" % (pp.report, row))
        check("panel_auto_is_cholesky", pa.report == pc.report and pa.lm_iterations == pc.lm_iterations,
              "%s vs %s" % (pa.report, pc.report))
    raises("panel_bad_linear_solver", ValueError, lambda: m9.panel(linear_solver="lu"))

# bendable panels: the catenoid bent onto its associate surface at pi/4
# (an exact isometric image), as wg panel --intrinsic / --bendable gives
ref_path = os.path.join(SCRATCH, "py_bent_W.obj")
img_path = os.path.join(SCRATCH, "py_bent_S.obj")
with wg.Mesh.grid("catenoid", 7, 7, u=(-1.0, 1.0), v=(-1.0, 1.0)) as W7:
    W7.write(ref_path)
    import math
    t = math.pi / 4
    pos = []
    for i in range(W7.num_vertices):
        x, y, z = W7.vertex(i)
        v_ = z
        u_ = math.atan2(y, x)
        pos += [math.cos(t) * math.cosh(v_) * math.cos(u_) + math.sin(t) * math.sinh(v_) * math.sin(u_),
                math.cos(t) * math.cosh(v_) * math.sin(u_) - math.sin(t) * math.sinh(v_) * math.cos(u_),
                math.cos(t) * v_ + math.sin(t) * u_]
with open(ref_path) as f:
    lines = f.read().splitlines()
k = 0
with open(img_path, "w") as f:
    for line in lines:
        if line.startswith("v "):
            f.write("v %.17g %.17g %.17g\n" % tuple(pos[3 * k:3 * k + 3]))
            k += 1
        else:
            f.write(line + "\n")
with wg.Mesh.read(ref_path) as Wm, wg.Mesh.read(img_path) as Sm:
    rc, out, err = run_wg("panel", img_path, "--intrinsic", ref_path, "--molds", "3", "--json")
    row = json.loads(out) if out.strip() else {}
    b = Sm.intrinsic(Wm, panel={"molds": 3})
    check("intrinsic_as_wg", row and b.report["gap_max"] == row["gap_max"] and
          b.strain_max == row["strain_max"] and b.strain_median == row["strain_median"] and
          b.rigid["kink_median_deg"] == row["rigid"]["kink_median_deg"] and
          b.reference["gap_median"] == row["reference"]["gap_median"],
          "%s vs %s" % ((b.report["gap_max"], b.strain_max), (row.get("gap_max"), row.get("strain_max"))))
    check("intrinsic_kinds", b.mold_kinds == ["cubic"] * 3 and b.num_panels == 36 and
          len(flat(b.strain)) == 36 and b.over_strain == sum(1 for x in flat(b.strain) if x > b.strain_tol))
    p = b.point(0, 0.5, 0.5)
    check("intrinsic_point", len(p) == 3 and all(math.isfinite(x) for x in p))
    b.close()
    rc, out, err = run_wg("panel", img_path, "--bendable", "--json")
    row = json.loads(out) if out.strip() else {}
    b = Sm.bendable(strain_tol=1e-3)
    check("bendable_as_wg", row and b.report["kink_max_deg"] == row["kink_max_deg"] and
          b.strain_max == row["strain_max"] and
          [m["kind"] for m in row["mold_list"]] == b.mold_kinds,
          "%s vs %s" % (b.mold_kinds, row.get("mold_list")))
    b.close()
    raises("intrinsic_mismatch", wg.Error,
           lambda: Sm.intrinsic(wg.Mesh.grid("catenoid", 5, 5)),
           lambda e: e.status_name == "WG_ERR_INVALID_ARG")
    raises("bendable_bad_option", wg.Error, lambda: Sm.bendable(samples=2),
           lambda e: e.status_name == "WG_ERR_INVALID_ARG")
    g = Sm.group_faces([f // 2 for f in range(Sm.num_faces)])
    check("group_faces", g.num_faces == Sm.num_faces // 2 and g.num_vertices == Sm.num_vertices)
    g.close()
    raises("group_faces_hole", wg.Error,
           lambda: Sm.group_faces([1 if f == 14 else 0 for f in range(Sm.num_faces)]),
           lambda e: e.status_name == "WG_ERR_INVALID_ARG" and "hole" in str(e))

# clustering: one-dimensional points with three clear groups
pts = [0.0, 0.1, 0.2, 5.0, 5.1, 9.0, 9.2, 9.1]
c = wg.cluster([(x,) for x in pts], k=3)
labels = flat(c["labels"])
check("cluster_groups", c["k"] == 3 and labels[0] == labels[1] == labels[2] and
      labels[3] == labels[4] and labels[5] == labels[6] == labels[7] and
      len({labels[0], labels[3], labels[5]}) == 3,
      str(labels))
close("cluster_sse", c["sse"], 0.02 + 0.005 + 0.02, 1e-12)
raises("cluster_bad_k", wg.Error, lambda: wg.cluster([(x,) for x in pts], k=99),
       lambda e: e.status_name == "WG_ERR_INVALID_ARG")
wgpy.finish()
