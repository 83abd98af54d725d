"""Blender add-on: principal curvature, paneling into molds, isometric
bending and Weingarten design on the active mesh object, through
weingarten.h's shared library (build/libweingarten.so, `make lib`) and its
Python module (examples/python/weingarten.py). Blender 3.4 API; works in
the UI (sidebar tab "Weingarten" in the 3D view) and headless
(`blender -b ... --python`), where the operators are called as
bpy.ops.weingarten.*().

Install: copy this file, weingarten.py and libweingarten.so into one
folder and install this file as an add-on (Edit > Preferences > Add-ons >
Install), or keep the project layout (examples/blender beside
examples/python and build/). WEINGARTEN_PYTHON names the folder of
weingarten.py and WEINGARTEN_LIB the library, when they are elsewhere.

Operators (all on the active object's mesh, in its local coordinates):
  weingarten.curvature     k1, k2, H or K per vertex: a float attribute
                           "wg_<quantity>" with the values and a colour
                           attribute "wg_<quantity>_color" (cool-warm,
                           symmetric about 0) made the active colours
  weingarten.panel         molds per face: material "wg_mold_NNN" per mold
                           (palette colour), face attribute "wg_mold", the
                           Table-1 row in the report and in the object's
                           property "wg_panel" (plus "wg_panel_baseline")
  weingarten.add_handles   one empty per vertex of the vertex group
                           (default "wg_handles"), parented to the object,
                           its "wg_vertex" property naming the vertex
  weingarten.bend          isometric bend: each handle empty pulls its
                           vertex to the empty's position; the vertices
                           moved in place; the isometry errors in the
                           report and in "wg_bend"
  weingarten.design        Weingarten design F(k1, k2) = 0 (a relation
                           spec: minimal, cmc[:H], gauss[:K], linear:a,b,c,
                           ...); vertices moved; report in "wg_design"
"""
import os
import sys

import bpy
from bpy.props import EnumProperty, FloatProperty, IntProperty, StringProperty

bl_info = {
    "name": "Weingarten paneling",
    "author": "the weingarten.h authors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Weingarten",
    "description": "Principal curvature, panels from few molds, isometric "
                   "bending and Weingarten design (weingarten.h)",
    "category": "Mesh",
}


def _import_module():
    """weingarten.py from WEINGARTEN_PYTHON, beside this file, or the
    project's examples/python."""
    try:
        import weingarten
        return weingarten
    except ImportError:
        pass
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.environ.get("WEINGARTEN_PYTHON"), here, os.path.join(here, "..", "python")):
        if d and os.path.exists(os.path.join(d, "weingarten.py")):
            sys.path.insert(0, d)
            if "WEINGARTEN_LIB" not in os.environ:
                lib = os.path.join(d, "libweingarten.so")
                if os.path.exists(lib):
                    os.environ["WEINGARTEN_LIB"] = lib
            import weingarten
            return weingarten
    raise ImportError("weingarten.py not found: copy it beside the add-on or set "
                      "WEINGARTEN_PYTHON")


wg = _import_module()


# ---- Blender mesh <-> weingarten.Mesh ------------------------------------------

def mesh_arrays(me):
    """Vertex coordinates (flat, 3 per vertex) and faces of a Blender mesh."""
    co = [0.0] * (3 * len(me.vertices))
    me.vertices.foreach_get("co", co)
    loops = [0] * len(me.loops)
    me.loops.foreach_get("vertex_index", loops)
    faces = [tuple(loops[p.loop_start:p.loop_start + p.loop_total]) for p in me.polygons]
    return co, faces


def to_wg(me):
    co, faces = mesh_arrays(me)
    return wg.Mesh.from_arrays(co, faces)


def set_positions(me, positions):
    flat = [float(x) for x in (positions.ravel() if hasattr(positions, "ravel") else positions)]
    me.vertices.foreach_set("co", flat)
    me.update()


def _typed(x):
    """The decimal a float property was given as: Blender keeps it as
    float32 (0.1 becomes 0.100000001490116), seven digits give it back."""
    return float("%.7g" % x)


def _flat(a):
    return a.ravel().tolist() if hasattr(a, "ravel") else list(a)


def _store(obj, key, report):
    """A report dict as an ID property (numbers and lists of numbers)."""
    clean = {}
    for k, v in report.items():
        if isinstance(v, dict):
            v = {kk: vv for kk, vv in v.items() if isinstance(vv, (int, float))}
        if isinstance(v, (int, float, str, dict)) or (isinstance(v, list) and
                                                     all(isinstance(x, (int, float)) for x in v)):
            clean[k] = v
    obj[key] = clean


def _active_mesh(context):
    obj = context.active_object
    return obj if obj is not None and obj.type == "MESH" else None


class _MeshOperator(object):
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_mesh(context) is not None

    def fail(self, e):
        self.report({"ERROR"}, "weingarten: %s" % e)
        return {"CANCELLED"}


# ---- operators ------------------------------------------------------------------

class WEINGARTEN_OT_curvature(_MeshOperator, bpy.types.Operator):
    """Principal curvature per vertex as colours"""
    bl_idname = "weingarten.curvature"
    bl_label = "Curvature colours"

    quantity: EnumProperty(name="Quantity", default="H", items=[
        ("k1", "k1", "larger principal curvature"),
        ("k2", "k2", "smaller principal curvature"),
        ("H", "H", "mean curvature (k1 + k2) / 2"),
        ("K", "K", "Gaussian curvature k1 k2")])
    rings: IntProperty(name="Rings", default=0, min=0, max=8,
                       description="neighbourhood rings of the fit (0: 2)")

    def execute(self, context):
        obj = _active_mesh(context)
        me = obj.data
        try:
            with to_wg(me) as m:
                c = m.curvature(rings=self.rings)
        except (wg.Error, ValueError) as e:
            return self.fail(e)
        values = _flat(getattr(c, self.quantity))
        name = "wg_" + self.quantity
        attr = me.attributes.get(name) or me.attributes.new(name, "FLOAT", "POINT")
        attr.data.foreach_set("value", values)
        colours = curvature_colours(values)
        cname = name + "_color"
        ca = me.color_attributes.get(cname) or me.color_attributes.new(cname, "FLOAT_COLOR", "POINT")
        ca.data.foreach_set("color", colours)
        me.color_attributes.active_color = ca
        me.update()
        scale = max(abs(v) for v in values) if values else 0.0
        obj["wg_curvature"] = {"quantity": self.quantity, "max_abs": scale,
                               "vertices": len(values)}
        self.report({"INFO"}, "%s on %d vertices, |%s| up to %.4g" % (
            self.quantity, len(values), self.quantity, scale))
        return {"FINISHED"}


def curvature_colours(values):
    """RGBA floats (4 per value) of the cool-warm map, symmetric about 0
    with the 99th percentile of |value| at the ends."""
    mags = sorted(abs(v) for v in values)
    top = mags[min(len(mags) - 1, int(0.99 * len(mags)))] if mags else 0.0
    out = []
    for v in values:
        t = 0.5 if top == 0 else min(1.0, max(0.0, 0.5 + 0.5 * v / top))
        r, g, b = wg.colormap_color(t, "diverging")
        out.extend((_linear(r), _linear(g), _linear(b), 1.0))
    return out


def _linear(byte):
    """sRGB byte to the linear float Blender's colour attributes hold."""
    c = byte / 255.0
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


class WEINGARTEN_OT_panel(_MeshOperator, bpy.types.Operator):
    """Panel the faces into shared molds (a material per mold)"""
    bl_idname = "weingarten.panel"
    bl_label = "Panel into molds"

    molds: IntProperty(name="Molds", default=0, min=0,
                       description="number of molds (0: ceil(sqrt(faces)))")
    shape: EnumProperty(name="Mold shape", default="cubic", items=[
        ("cubic", "Cubic", "cubic height field (the paper's)"),
        ("paraboloid", "Paraboloid", "quadratic height field")])
    seed: IntProperty(name="Seed", default=0, min=0)
    baseline: bpy.props.BoolProperty(name="Baseline", default=True,
                                     description="also fit one mold per panel (Table 1's reference)")

    def execute(self, context):
        obj = _active_mesh(context)
        me = obj.data
        wm = context.window_manager
        steps = {"joint": 0, "baseline": 0}

        def progress(stage, iteration, cost, seconds):
            # Blender's progress indicator: the joint fit's steps, then the
            # baseline's from 1000 on (a long fit is not a frozen window)
            steps[stage] = iteration
            wm.progress_update(min(iteration, 999) + (1000 if stage == "baseline" else 0))
            return False
        wm.progress_begin(0, 2000)
        try:
            with to_wg(me) as m:
                with m.panel(molds=self.molds, shape=self.shape, seed=self.seed,
                             skip_baseline=0 if self.baseline else 1,
                             progress=progress) as p:
                    labels, report, baseline = _flat(p.labels), p.report, p.baseline
                    nmolds = p.num_molds
        except (wg.Error, ValueError) as e:
            return self.fail(e)
        finally:
            wm.progress_end()
        assign_molds(obj, labels, nmolds)
        _store(obj, "wg_panel", report)
        obj["wg_panel_steps"] = steps["joint"]  # the joint fit's steps shown
        if baseline:
            _store(obj, "wg_panel_baseline", baseline)
        self.report({"INFO"}, "%d panels, %d molds: gap median %.3g max %.3g, kink median "
                    "%.3g max %.3g deg" % (report["panels"], report["molds"],
                                          report["gap_median"], report["gap_max"],
                                          report["kink_median_deg"], report["kink_max_deg"]))
        return {"FINISHED"}


def assign_molds(obj, labels, nmolds):
    """Material wg_mold_NNN per mold (palette colour), material index and
    face attribute wg_mold per face."""
    me = obj.data
    me.materials.clear()
    for k in range(nmolds):
        name = "wg_mold_%03d" % k
        mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
        r, g, b = wg.palette_color(k)
        mat.diffuse_color = (_linear(r), _linear(g), _linear(b), 1.0)
        me.materials.append(mat)
    me.polygons.foreach_set("material_index", labels)
    attr = me.attributes.get("wg_mold") or me.attributes.new("wg_mold", "INT", "FACE")
    attr.data.foreach_set("value", labels)
    me.update()


class WEINGARTEN_OT_add_handles(_MeshOperator, bpy.types.Operator):
    """One empty per vertex of the handle vertex group"""
    bl_idname = "weingarten.add_handles"
    bl_label = "Add handle empties"

    group: StringProperty(name="Vertex group", default="wg_handles")

    def execute(self, context):
        obj = _active_mesh(context)
        vg = obj.vertex_groups.get(self.group)
        if vg is None:
            return self.fail("no vertex group %r" % self.group)
        made = 0
        for v in obj.data.vertices:
            if any(g.group == vg.index and g.weight > 0 for g in v.groups):
                e = bpy.data.objects.new("wg_handle_%d" % v.index, None)
                e.empty_display_type = "SPHERE"
                e.empty_display_size = 0.05
                context.collection.objects.link(e)
                e.parent = obj
                e.location = v.co
                e["wg_vertex"] = v.index
                made += 1
        self.report({"INFO"}, "%d handle empties" % made)
        return {"FINISHED"}


def handle_targets(obj, group):
    """(vertex, local target) per handle empty, and the vertices of the
    group without an empty (held where they are)."""
    inv = obj.matrix_world.inverted()
    targets = {}
    for e in bpy.data.objects:
        if e.type == "EMPTY" and e.parent == obj and "wg_vertex" in e:
            p = inv @ e.matrix_world.translation
            targets[int(e["wg_vertex"])] = (p.x, p.y, p.z)
    held = []
    vg = obj.vertex_groups.get(group)
    if vg is not None:
        for v in obj.data.vertices:
            if v.index not in targets and any(g.group == vg.index and g.weight > 0 for g in v.groups):
                held.append((v.index, tuple(v.co)))
    return targets, held


class WEINGARTEN_OT_bend(_MeshOperator, bpy.types.Operator):
    """Bend the mesh isometrically so that the handles reach their empties"""
    bl_idname = "weingarten.bend"
    bl_label = "Isometric bend"

    group: StringProperty(name="Vertex group", default="wg_handles")
    fairness: FloatProperty(name="Fairness", default=0.1, min=0.0)
    rounds: IntProperty(name="Rounds", default=2, min=1, max=10)

    def execute(self, context):
        obj = _active_mesh(context)
        targets, held = handle_targets(obj, self.group)
        if not targets:
            return self.fail("no handle empties (weingarten.add_handles makes them)")
        handles = sorted(targets.items()) + held
        try:
            with to_wg(obj.data) as m:
                with m.bend(handles, fairness=_typed(self.fairness),
                            fairness_rounds=self.rounds) as b:
                    rep = b.solve()
                    pos = b.positions
        except (wg.Error, ValueError) as e:
            return self.fail(e)
        set_positions(obj.data, pos)
        err = rep["error"]
        _store(obj, "wg_bend", dict(err, iterations=rep["iterations"], stop=rep["stop"]))
        level = {"INFO"} if rep["stop"] not in ("max_iterations", "lambda") else {"WARNING"}
        self.report(level, "bent by %d handles: diagonals within %.3g, angles %.3g deg (%s)" % (
            len(handles), err["diag_rel_max"], err["angle_max_deg"], rep["stop"]))
        return {"FINISHED"}


class WEINGARTEN_OT_design(_MeshOperator, bpy.types.Operator):
    """Move the mesh as little as possible so that F(k1, k2) = 0"""
    bl_idname = "weingarten.design"
    bl_label = "Weingarten design"

    relation: StringProperty(name="Relation", default="cmc",
                             description="minimal | cmc[:H] | gauss[:K] | hk:a,b,c | "
                                         "linear[:a,b,c] | ratio[:c] | tube[:c]")
    closeness: FloatProperty(name="Closeness", default=0.0, min=0.0,
                             description="0: the library's default (0.01)")
    fairness: FloatProperty(name="Fairness", default=0.0, min=0.0,
                            description="0: the library's default (0.1)")

    def execute(self, context):
        obj = _active_mesh(context)
        try:
            with to_wg(obj.data) as m:
                pos, rep = m.weingarten_design(self.relation,
                                               closeness=_typed(self.closeness),
                                               fairness=_typed(self.fairness))
        except (wg.Error, ValueError) as e:
            return self.fail(e)
        set_positions(obj.data, pos)
        _store(obj, "wg_design", rep)
        self.report({"INFO"}, "%s: residual %.3g -> %.3g, moved up to %.3g of the diagonal (%s)"
                    % (rep["relation"], rep["residual_before"], rep["residual_after"],
                       rep["deviation_max"], rep["stop"]))
        return {"FINISHED"}


class WEINGARTEN_PT_sidebar(bpy.types.Panel):
    bl_label = "Weingarten"
    bl_idname = "WEINGARTEN_PT_sidebar"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Weingarten"

    def draw(self, context):
        col = self.layout.column(align=True)
        col.operator("weingarten.curvature")
        col.operator("weingarten.panel")
        col.operator("weingarten.add_handles")
        col.operator("weingarten.bend")
        col.operator("weingarten.design")
        obj = _active_mesh(context)
        if obj is not None and "wg_panel" in obj:
            r = obj["wg_panel"]
            box = self.layout.box()
            box.label(text="%d panels, %d molds" % (r["panels"], r["molds"]))
            box.label(text="gap %.3g / %.3g" % (r["gap_median"], r["gap_max"]))
            box.label(text="kink %.3g / %.3g deg" % (r["kink_median_deg"], r["kink_max_deg"]))


CLASSES = (WEINGARTEN_OT_curvature, WEINGARTEN_OT_panel, WEINGARTEN_OT_add_handles,
           WEINGARTEN_OT_bend, WEINGARTEN_OT_design, WEINGARTEN_PT_sidebar)


def register():
    for c in CLASSES:
        bpy.utils.register_class(c)


def unregister():
    for c in reversed(CLASSES):
        bpy.utils.unregister_class(c)


if __name__ == "__main__":
    register()
