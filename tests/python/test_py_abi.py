"""The ctypes mirrors against the library's own layout table (both sides:
offsets and sizes from the C compiler through wg_abi_field, from ctypes
through the generated Structures), the generator up to date, and the
loader's refusal of a mirror that drifted."""
import ctypes
import os
import subprocess
import sys

import wgpy
from wgpy import check, ROOT

import weingarten as wg

sys.path.insert(0, os.path.join(ROOT, "tools"))
import abi_gen  # noqa: E402

lib = wg.load_library()

# 1. the generated blocks match the header (a struct changed without
#    regenerating fails here)
p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "abi_gen.py"), "--check"],
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
check("abi_gen_up_to_date", p.returncode == 0, p.stdout.strip())

# 2. every public struct of the header is in the library's table and in
#    the module, member for member
with open(os.path.join(ROOT, "weingarten.h")) as f:
    header = abi_gen.public_part(f.read())
names = [n for n, _ in abi_gen.parse_structs(header)]
check("abi_struct_count", len(names) == len(wg.ABI_STRUCTS) and len(names) >= 40,
      "%d in the header, %d mirrored" % (len(names), len(wg.ABI_STRUCTS)))
bad = []
members = 0
for st in wg.ABI_STRUCTS:
    c = wg.abi_layout(lib, st.__name__)
    if c is None:
        bad.append(st.__name__ + " (unknown to the library)")
        continue
    size, cm = c
    py = [(n, getattr(st, n).offset, getattr(st, n).size) for n, _ in st._fields_]
    members += len(py)
    if size != ctypes.sizeof(st) or cm != py:
        bad.append("%s: C %d %s, ctypes %d %s" % (st.__name__, size, cm, ctypes.sizeof(st), py))
check("abi_layout_all_structs", not bad and members > 400,
      "%d members compared; differing: %s" % (members, "; ".join(bad[:3])))

# a few layouts known by hand on LP64 (x86-64, aarch64 Linux): the table
# is not a copy of ctypes' own arithmetic
if ctypes.sizeof(ctypes.c_long) == 8 and ctypes.sizeof(ctypes.c_void_p) == 8:
    size, m = wg.abi_layout(lib, "wg_error")
    check("abi_wg_error_lp64", size == 536 and  # 4 + 256 + 256, padded to 520, + 8 + 8
          m == [("status", 0, 4), ("what", 4, 256), ("file", 260, 256), ("line", 520, 8),
                ("index", 528, 8)], "%d %s" % (size, m))
    size, m = wg.abi_layout(lib, "wg_allocator")
    check("abi_wg_allocator_lp64", size == 32 and [x[1] for x in m] == [0, 8, 16, 24],
          "%d %s" % (size, m))
else:
    wgpy.skip("abi_lp64_layouts", "not an LP64 platform")

# 3. the table's answers at its edges
name, size, off = ctypes.c_char_p(), ctypes.c_size_t(), ctypes.c_size_t()
r = [lib.wg_abi_field(b"wg_mesh", 10000, ctypes.byref(name), None, None),
     lib.wg_abi_field(b"no_such_struct", 0, None, None, None),
     lib.wg_abi_field(None, 0, None, None, None),
     lib.wg_abi_field(b"wg_mesh", -2, None, None, None)]
check("abi_field_edges", r == [wg.STATUS_NAMES.index("WG_ERR_INDEX_RANGE"),
                               wg.STATUS_NAMES.index("WG_ERR_INVALID_ARG"),
                               wg.STATUS_NAMES.index("WG_ERR_INVALID_ARG"),
                               wg.STATUS_NAMES.index("WG_ERR_INDEX_RANGE")], str(r))

# 4. a drifted mirror is refused at load: wg_error with line and index
#    swapped in type (int instead of long) must not pass the check
class wg_error(ctypes.Structure):  # noqa: N801 (the C name, on purpose)
    _fields_ = [("status", ctypes.c_int), ("what", ctypes.c_char * 256),
                ("file", ctypes.c_char * 256), ("line", ctypes.c_int),
                ("index", ctypes.c_long)]


saved = wg.ABI_STRUCTS
wg.ABI_STRUCTS = [wg_error]
try:
    wg._check_layout(lib, "test")
    refused = ""
except OSError as e:
    refused = str(e)
finally:
    wg.ABI_STRUCTS = saved
check("abi_drift_refused", "wg_error differs" in refused, refused[:120])

# 5. version
n = lib.wg_version_number()
check("abi_version", wg.version() == "%d.%d.%d" % (n // 10000, n // 100 % 100, n % 100)
      and (n // 10000, n // 100 % 100) == wg.MODULE_VERSION, "%s %d" % (wg.version(), n))
wgpy.finish()
