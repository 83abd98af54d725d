"""Hosts against the C tool (make bench; docs/PERFORMANCE.md):
  - loading: `import weingarten` + load_library() in a fresh python3,
    with and without cached bytecode (target < 50 ms)
  - paneling the demo surface: `wg panel` (the C tool, reading the file)
    against Mesh.read + Mesh.panel from Python (target < 5 % more), and
    the Blender operator weingarten.panel on the same mesh inside
    `blender -b` (target <= 1.5x wg panel)
Best of REPEAT runs each (default 3)."""
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
B = os.environ.get("B", os.path.join(ROOT, "build"))
WG = os.path.join(B, "wg")
LIB = os.path.join(B, "libweingarten.so")
REPEAT = int(os.environ.get("REPEAT", "3"))
env = dict(os.environ, WEINGARTEN_LIB=LIB)
tmp = tempfile.mkdtemp(prefix="wg_bench_hosts_")
subprocess.run([WG, "demo", "--out", tmp], check=True, stdout=subprocess.DEVNULL)
surface = os.path.join(tmp, "surface.obj")
py = os.path.join(ROOT, "examples", "python")


def best(cmd, extra_env=None, parse=None):
    times = []
    out = None
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, env=dict(env, **(extra_env or {})))
        times.append(time.perf_counter() - t0)
        out = p.stdout
    return (min(times) if parse is None else min(parse(out) for _ in [0])), out


load_code = ("import sys, time; t = time.perf_counter(); sys.path.insert(0, %r); "
             "import weingarten as wg; wg.load_library(); "
             "print(time.perf_counter() - t)" % py)
import shutil  # noqa: E402
for label, fresh in (("cached bytecode", False), ("first import, compiled", True)):
    ts = []
    for k in range(6):
        # a fresh copy of the module (no __pycache__ of its own) compiles it;
        # the standard library keeps its cache either way
        d = os.path.join(tmp, "py%d" % k if fresh else "py")
        os.makedirs(d, exist_ok=True)
        shutil.copy(os.path.join(py, "weingarten.py"), d)
        code = load_code.replace(repr(py), repr(d))
        t = float(subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE,
                                 universal_newlines=True,
                                 env=dict(env, PYTHONDONTWRITEBYTECODE="")).stdout)
        if fresh or k > 0:  # the cached case's first run writes the cache
            ts.append(t)
    ts = ts[:5]
    print("python load (%s): best %.1f ms, median %.1f ms" % (label, 1e3 * min(ts),
                                                             1e3 * sorted(ts)[2]))

t_wg, out = best([WG, "panel", surface, "--json"])
row = json.loads(out)
print("wg panel %s: %.3f s (process, read + fit + report), %d panels %d molds gap_max %.6g"
      % (os.path.basename(surface), t_wg, row["panels"], row["molds"], row["gap_max"]))
py_code = ("import sys, time, json; sys.path.insert(0, %r); import weingarten as wg; "
           "t = time.perf_counter(); m = wg.Mesh.read(%r); p = m.panel(); "
           "print(json.dumps([time.perf_counter() - t, p.report['gap_max']]))" % (py, surface))
ts = []
for _ in range(REPEAT):
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", py_code], stdout=subprocess.PIPE,
                       universal_newlines=True, env=env)
    ts.append((time.perf_counter() - t0, json.loads(r.stdout)))
t_py = min(t for t, _ in ts)
t_py_in = min(x[0] for _, x in ts)
print("python Mesh.read + panel: %.3f s (process, with interpreter start and import), "
      "%.3f s inside; gap_max %.6g (same as wg: %s); overhead over wg panel %+.1f %%"
      % (t_py, t_py_in, ts[0][1][1], ts[0][1][1] == row["gap_max"], 100 * (t_py / t_wg - 1)))

bl = subprocess.run(["sh", "-c", "command -v blender"], stdout=subprocess.PIPE).stdout.strip()
if not bl:
    print("blender: not found (apt-get install blender): the operator was not timed")
else:
    script = os.path.join(tmp, "bench_blender.py")
    with open(script, "w") as f:
        f.write("""
import sys, time, importlib.util, json
sys.path.insert(0, %r)
import bpy
spec = importlib.util.spec_from_file_location("wb", %r)
addon = importlib.util.module_from_spec(spec); spec.loader.exec_module(addon); addon.register()
wg = addon.wg
with wg.Mesh.read(%r) as m:
    v = m.vertices.ravel().tolist() if hasattr(m.vertices, "ravel") else list(m.vertices)
    me = bpy.data.meshes.new("s"); me.from_pydata([tuple(v[3*i:3*i+3]) for i in range(m.num_vertices)], [], m.faces)
obj = bpy.data.objects.new("s", me); bpy.context.collection.objects.link(obj)
bpy.context.view_layer.objects.active = obj
best = 1e9
for _ in range(%d):
    t = time.perf_counter(); bpy.ops.weingarten.panel(); best = min(best, time.perf_counter() - t)
print("BENCH", json.dumps([best, obj["wg_panel"]["gap_max"], len(me.polygons)]))
""" % (py, os.path.join(ROOT, "examples", "blender", "weingarten_blender.py"), surface, REPEAT))
    r = subprocess.run([bl, "-b", "--factory-startup", "-noaudio", "--python", script],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, env=env)
    line = [l for l in r.stdout.splitlines() if l.startswith("BENCH")]
    if not line:
        print("blender: the benchmark failed:\n" + r.stdout[-2000:])
        sys.exit(1)
    t_bl, gap, nf = json.loads(line[0][6:])
    print("blender operator weingarten.panel on %d faces: %.3f s (%.2fx wg panel's process), "
          "gap_max %.6g (float32 coordinates)" % (nf, t_bl, t_bl / t_wg, gap))
