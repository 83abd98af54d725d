"""Docs as a contract (issue 14, item 9), the parts a script can hold:
every public function of weingarten.h (a WGDEF declaration) is named in
docs/api.md, every public struct in the header's own table of contents
of a section is named in docs/ somewhere, and every wg command listed by
`wg --help` has a row in docs/guide.md."""
import os
import re

import wgpy
from wgpy import check, run_wg, ROOT

with open(os.path.join(ROOT, "weingarten.h")) as f:
    header = f.read()
public = header[:header.index("#ifndef WEINGARTEN_IMPLEMENTATION_DONE")]
functions = sorted(set(re.findall(r"^WGDEF [^;{]*?\b(wg_[a-z0-9_]+)\(", public, re.M)))
with open(os.path.join(ROOT, "docs", "api.md")) as f:
    api = f.read()
missing = [fn for fn in functions if not re.search(r"\b%s\b" % fn, api)]
check("api_md_lists_every_function", len(functions) > 120 and not missing,
      "%d public functions, missing from docs/api.md: %s" % (len(functions), missing))

structs = sorted(set(re.findall(r"typedef struct (wg_[a-z0-9_]+) \{", public)))
docs = ""
for root, _, files in os.walk(os.path.join(ROOT, "docs")):
    for name in files:
        if name.endswith(".md"):
            with open(os.path.join(root, name)) as f:
                docs += f.read()
missing = [s for s in structs if not re.search(r"\b%s\b" % s, docs)]
check("docs_name_every_struct", len(structs) > 40 and not missing,
      "%d public structs, not named in docs/: %s" % (len(structs), missing))

rc, out, err = run_wg("--help")
commands = re.findall(r"^  ([a-z]+) ", out, re.M)
with open(os.path.join(ROOT, "docs", "guide.md")) as f:
    guide = f.read()
missing = [c for c in commands if "`wg %s" % c not in guide]
check("guide_md_has_every_command", rc == 0 and len(commands) >= 8 and not missing,
      "commands %s, missing from docs/guide.md: %s" % (commands, missing))
wgpy.finish()
