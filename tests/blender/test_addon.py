"""The Blender add-on inside a real Blender, headless (make test-blender):
  blender -b --factory-startup --python-exit-code 1 --python tests/blender/test_addon.py

On a generated surface (a catenoid, built in Blender from the module's
grid) and on a shared real mesh imported with Blender's own OBJ importer,
each operator is run through bpy.ops and what it wrote (attributes,
colours, materials, moved vertices, the object's properties) is compared
with the Python module run on the same coordinates (Blender keeps them as
float32, so the module gets exactly what the add-on gave the library),
and with the geometry where it is known (a catenoid is minimal: H = 0).
Ends with "N passed, M failed" like every test program."""
import importlib.util
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "python"))
import wgpy  # noqa: E402  (sets WEINGARTEN_LIB to build/libweingarten.so)
from wgpy import check, close, skip, SHARED  # noqa: E402

import bpy  # noqa: E402

spec = importlib.util.spec_from_file_location(
    "weingarten_blender", os.path.join(ROOT, "examples", "blender", "weingarten_blender.py"))
addon = importlib.util.module_from_spec(spec)
spec.loader.exec_module(addon)
addon.register()
wg = addon.wg
check("addon_registered", hasattr(bpy.ops.weingarten, "panel") and
      hasattr(bpy.types, "WEINGARTEN_PT_sidebar"), "")


def flat(a):
    return a.ravel().tolist() if hasattr(a, "ravel") else list(a)


def f32(x):
    """x rounded to float32, as Blender stores attributes and coordinates."""
    import struct
    return struct.unpack("f", struct.pack("f", x))[0]


def make_active(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)


def from_module(name, m):
    """A Blender object from a weingarten.Mesh."""
    v = flat(m.vertices)
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(v[3 * i:3 * i + 3]) for i in range(m.num_vertices)], [], m.faces)
    me.update()
    obj = bpy.data.objects.new(name, me)
    bpy.context.collection.objects.link(obj)
    make_active(obj)
    return obj


def attr_values(me, name, field="value"):
    a = me.attributes[name]
    n = len(a.data)
    out = [0.0] * (n * (4 if field == "color" else 1))
    a.data.foreach_get(field, out)
    return out


def check_curvature(tag, obj, quantity):
    r = bpy.ops.weingarten.curvature(quantity=quantity)
    me = obj.data
    got = attr_values(me, "wg_" + quantity)
    with addon.to_wg(me) as m:
        want = flat(getattr(m.curvature(), quantity))
    worst = max(abs(g - f32(w)) for g, w in zip(got, want))
    check("%s_curvature_%s_as_module" % (tag, quantity),
          r == {"FINISHED"} and len(got) == len(want) and worst == 0.0,
          "%s, %d values, worst difference %.3g" % (r, len(got), worst))
    colours = attr_values(me, "wg_%s_color" % quantity, "color")
    ref = addon.curvature_colours(want)
    cw = max(abs(a - f32(b)) for a, b in zip(colours, ref))
    check("%s_curvature_%s_colours" % (tag, quantity),
          cw == 0.0 and me.color_attributes.active_color.name == "wg_%s_color" % quantity,
          "worst colour difference %.3g" % cw)
    return got


def check_panel(tag, obj):
    t0 = time.perf_counter()
    r = bpy.ops.weingarten.panel()
    secs = time.perf_counter() - t0
    me = obj.data
    row = obj.get("wg_panel")
    with addon.to_wg(me) as m:
        with m.panel() as p:
            want, labels, molds = p.report, flat(p.labels), p.num_molds
            iters = p.lm_iterations
    check("%s_panel_progress" % tag, obj.get("wg_panel_steps") == iters,
          "the progress indicator saw %s joint steps of %d" % (obj.get("wg_panel_steps"), iters))
    mi = [0] * len(me.polygons)
    me.polygons.foreach_get("material_index", mi)
    check("%s_panel_as_module" % tag, r == {"FINISHED"} and row is not None and
          row["molds"] == molds and row["gap_max"] == want["gap_max"] and
          row["kink_max_deg"] == want["kink_max_deg"] and row["cost"] == want["cost"],
          "%s: %s against %s" % (r, dict(row) if row else None, want["gap_max"]))
    check("%s_panel_materials" % tag, len(me.materials) == molds and mi == labels and
          all(me.materials[k].name == "wg_mold_%03d" % k for k in range(molds)),
          "%d materials for %d molds" % (len(me.materials), molds))
    rgb = wg.palette_color(3)
    d = me.materials[3].diffuse_color
    check("%s_panel_palette" % tag, all(abs(d[i] - f32(addon._linear(rgb[i]))) < 1e-7 for i in range(3)),
          "%s vs %s" % (tuple(d), rgb))
    check("%s_panel_mold_attribute" % tag, [int(x) for x in attr_values(me, "wg_mold")] == labels, "")
    n = len(me.polygons)
    check("%s_panel_molds_sqrt" % tag, molds == math.ceil(math.sqrt(n)), "%d molds, %d faces" % (molds, n))
    return secs


# ---- a generated surface: a catenoid (minimal, H = 0) -----------------------------
with wg.Mesh.grid("catenoid", 17, 17, u=(-1.0, 1.0), v=(-1.0, 1.5)) as g:
    obj = from_module("catenoid", g)
H = check_curvature("catenoid", obj, "H")
k1 = check_curvature("catenoid", obj, "k1")
check_curvature("catenoid", obj, "K")
interior = [i for i, v in enumerate(obj.data.vertices) if 2 <= i % 17 <= 14 and 2 <= i // 17 <= 14]
worst_h = max(abs(H[i]) for i in interior) / max(abs(k1[i]) for i in interior)
check("catenoid_minimal", worst_h < 0.02, "max |H| / max |k1| inside: %.3g" % worst_h)
secs = check_panel("catenoid", obj)
print("note: panel operator on %d faces took %.2f s" % (len(obj.data.polygons), secs))

# isometric bend by two handles: a vertex group, empties, one moved
me = obj.data
base = [tuple(v.co) for v in me.vertices]
vg = obj.vertex_groups.new(name="wg_handles")
last = len(me.vertices) - 1
vg.add([0, last], 1.0, "REPLACE")
r = bpy.ops.weingarten.add_handles()
empties = sorted([e for e in bpy.data.objects if e.parent == obj and "wg_vertex" in e],
                 key=lambda e: e["wg_vertex"])
check("handles_added", r == {"FINISHED"} and [e["wg_vertex"] for e in empties] == [0, last], str(r))
empties[0].location = (base[0][0] + 0.3, base[0][1], base[0][2] + 0.1)
bpy.context.view_layer.update()
co, faces = addon.mesh_arrays(me)
targets, held = addon.handle_targets(obj, "wg_handles")
target0 = targets[0]
check("handle_targets", held == [] and sorted(targets) == [0, last] and
      math.dist(target0, (base[0][0] + 0.3, base[0][1], base[0][2] + 0.1)) < 1e-6 and
      math.dist(targets[last], base[last]) < 1e-6, str(targets))
r = bpy.ops.weingarten.bend()
got = [x for v in me.vertices for x in v.co]
with wg.Mesh.from_arrays(co, faces) as m:
    with m.bend(sorted(targets.items()), fairness=0.1, fairness_rounds=2) as b:
        rep = b.solve()
        want = flat(b.positions)
worst = max(abs(a - f32(w)) for a, w in zip(got, want))
check("bend_as_module", r == {"FINISHED"} and worst == 0.0, "%s, worst difference %.3g" % (r, worst))
moved = math.dist(me.vertices[0].co, target0)
check("bend_reaches_handle", moved < 0.05, "vertex 0 is %.3g from its empty" % moved)
check("bend_report", abs(obj["wg_bend"]["diag_rel_max"] - rep["error"]["diag_rel_max"]) == 0.0 and
      obj["wg_bend"]["diag_rel_max"] < 0.01, str(dict(obj["wg_bend"])))

# Weingarten design: cmc, the value filled from the mesh
co, faces = addon.mesh_arrays(me)
r = bpy.ops.weingarten.design(relation="cmc")
got = [x for v in me.vertices for x in v.co]
with wg.Mesh.from_arrays(co, faces) as m:
    want, rep = m.weingarten_design("cmc")
want = flat(want)
worst = max(abs(a - f32(w)) for a, w in zip(got, want))
check("design_as_module", r == {"FINISHED"} and worst == 0.0 and
      obj["wg_design"]["relation"] == rep["relation"], "%s, worst %.3g, %s" % (
          r, worst, obj["wg_design"]["relation"] if "wg_design" in obj else None))

# errors reach the operator's report, not a traceback
# (an operator that reports an error raises RuntimeError from bpy.ops in
# background mode, and cancels; the mesh is not touched)
before = [x for v in me.vertices for x in v.co]
try:
    r = bpy.ops.weingarten.design(relation="cmc:x")
    msg = str(r)
except RuntimeError as e:
    msg = str(e)
check("design_bad_relation_reported", "WG_ERR_PARSE" in msg and "'x'" in msg and
      [x for v in me.vertices for x in v.co] == before, msg)

# ---- a shared real mesh, through Blender's own OBJ importer ------------------------
path = os.path.join(SHARED, "data", "meshes", "cmc1.obj")
if not os.path.exists(path):
    skip("shared_mesh_cmc1", "%s not found (the shared folder is not beside the project)" % path)
else:
    before = set(bpy.data.objects)
    bpy.ops.wm.obj_import(filepath=path)
    new = [o for o in bpy.data.objects if o not in before and o.type == "MESH"]
    check("shared_imported", len(new) == 1, "%d new mesh objects" % len(new))
    if new:
        make_active(new[0])
        check_curvature("cmc1", new[0], "H")
        check_panel("cmc1", new[0])
        # the module's figures on the file itself (float64) are close
        with wg.Mesh.read(path) as m, m.panel() as p:
            row = new[0]["wg_panel"]
            check("cmc1_panel_float32_vs_file", row["panels"] == p.report["panels"] and
                  row["molds"] == p.report["molds"] and
                  abs(row["gap_median"] - p.report["gap_median"]) <= 0.05 * p.report["gap_median"],
                  "gap median %.4g (Blender, float32) vs %.4g (file)" % (
                      row["gap_median"], p.report["gap_median"]))
wgpy.finish()
