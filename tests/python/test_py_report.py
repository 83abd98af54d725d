"""wg panel --out DIR's report.html (and --units), checked as a reader
would get it: self-contained (no script, nothing fetched: every src and
href a data: URI or an anchor), the Table-1 cells equal to report.json to
the last digit, the embedded pictures byte for byte DIR's own files, the
units in the headings, no figure changed by --units; then rendered by a
real headless browser (Debian's chromium) and the screenshot checked: the
page is drawn, the panels picture shows (its main colours on screen) and
the warning colour is there exactly when the fit did not converge."""
import base64
import html.parser
import json
import os
import shutil
import subprocess
import sys

import wgpy
from wgpy import check, skip, run_wg, ROOT, SCRATCH

import weingarten as wg

sys.path.insert(0, os.path.join(ROOT, "tests"))
import png_decode  # noqa: E402

mesh = os.path.join(SCRATCH, "py_report_cat.obj")
with wg.Mesh.grid("catenoid", 9, 9, u=(-1.0, 1.0), v=(0.0, 3.0)) as m:
    m.write(mesh)
dirs = {}
for units in ("mm", None):  # the run without units writes no files
    d = os.path.join(SCRATCH, "py_report_" + (units or "none"))
    shutil.rmtree(d, ignore_errors=True)
    args = ["panel", mesh, "--json", "--iterations", "20"] + (
        ["--units", units, "--out", d] if units else [])
    rc, out, err = run_wg(*args)
    dirs[units] = (d, rc, json.loads(out) if out.strip() else {})
d, rc, js = dirs["mm"]
check("report_written", rc in (0, 1) and os.path.exists(os.path.join(d, "report.html")),
      "exit %d" % rc)
_, rc2, js2 = dirs[None]
same = {k: v for k, v in js.items() if k not in ("units", "seconds")} == \
    {k: v for k, v in js2.items() if k not in ("units", "seconds")}
check("units_change_no_figure", same and js.get("units") == "mm" and js2.get("units") is None,
      "units %r / %r" % (js.get("units"), js2.get("units")))
rc, out, err = run_wg("panel", mesh, "--units", "furlong")
check("units_unknown", rc == 2 and "--units" in err and err.count("\n") == 1, err.strip())


class Page(html.parser.HTMLParser):
    def __init__(self):
        html.parser.HTMLParser.__init__(self)
        self.tags, self.cells, self.imgs, self.text, self.external = [], {}, [], [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        for k in ("src", "href"):
            v = a.get(k)
            if v is not None and not (v.startswith("data:") or v.startswith("#")):
                self.external.append(v)
        if "style" in a and "url(" in a["style"]:
            self.external.append(a["style"])
        if tag == "td" and "id" in a and "data-value" in a:
            self.cells[a["id"]] = float(a["data-value"])
        if tag == "img":
            self.imgs.append(a.get("src", ""))

    def handle_data(self, data):
        self.text.append(data)


page = Page()
with open(os.path.join(d, "report.html"), encoding="utf-8") as f:
    source = f.read()
page.feed(source)
text = " ".join(page.text)
check("report_self_contained", "script" not in page.tags and not page.external and
      "url(" not in source.split("</style>")[0].split("<style>")[-1],
      "external references: %s" % page.external[:3])
rows = {"shared": js, "initial": js.get("initial", {}), "baseline": js.get("baseline") or {}}
bad = []
for row, ref in rows.items():
    for key in ("molds", "panels", "gap_median", "gap_max", "kink_median_deg", "kink_max_deg",
                "ref_rms", "ref_max", "seam_samples"):
        got = page.cells.get("%s-%s" % (row, key))
        if got is None or key not in ref or got != float(ref[key]):
            bad.append("%s-%s: %r vs %r" % (row, key, got, ref.get(key)))
check("report_table1_as_json", not bad and len(page.cells) == 27, "; ".join(bad[:4]))
check("report_units", "gap max (mm)" in text and "Lengths in mm" in text and
      "weingarten.h " + wg.version() in text, text[:200])
check("report_sections", all(h in text for h in ("Input", "Options", "Table 1", "Gaps and kinks",
                                                  "Worst seams", "Pictures")), "")
conv = js.get("converged")
check("report_convergence", ("did not converge" in text) == (conv is False), "converged %r" % conv)

# the embedded pictures are DIR's own files
embedded = {}
for src in page.imgs:
    head, _, data = src.partition(",")
    embedded.setdefault(head, []).append(base64.b64decode(data))
want = {name: open(os.path.join(d, name), "rb").read()
        for name in ("panels.png", "zebra.png", "lm.png", "gaps.svg", "kinks.svg")}
pngs = embedded.get("data:image/png;base64", [])
svgs = embedded.get("data:image/svg+xml;base64", [])
check("report_images_embedded", pngs == [want["panels.png"], want["zebra.png"], want["lm.png"]] and
      svgs == [want["gaps.svg"], want["kinks.svg"]],
      "%d PNG, %d SVG embedded" % (len(pngs), len(svgs)))

# a real browser: Debian's chromium, headless
browser = shutil.which("chromium") or shutil.which("chromium-browser")
if not browser:
    skip("report_in_chromium", "chromium not found (apt-get install chromium; .ci/run installs it)")
else:
    shot = os.path.join(SCRATCH, "py_report_shot.png")
    if os.path.exists(shot):
        os.remove(shot)
    w, h = 1000, 3600
    p = subprocess.run(["timeout", "120", browser, "--headless", "--no-sandbox", "--disable-gpu",
                        "--hide-scrollbars", "--force-device-scale-factor=1",
                        "--window-size=%d,%d" % (w, h), "--screenshot=" + shot,
                        "file://" + os.path.abspath(os.path.join(d, "report.html"))],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if not os.path.exists(shot):
        check("report_in_chromium", False, "no screenshot (exit %d): %s" % (
            p.returncode, p.stderr.decode("utf-8", "replace")[-300:]))
    else:
        pix, info = png_decode.decode(open(shot, "rb").read())
        n = len(pix) // 4
        colours = {}
        for i in range(0, len(pix), 4 * 7):  # every 7th pixel (fast enough)
            c = pix[i:i + 3]
            colours[c] = colours.get(c, 0) + 1
        drawn = sum(v for c, v in colours.items() if c != b"\xff\xff\xff")
        check("report_chromium_drawn", "w=%d h=%d" % (w, h) in info and drawn > 0.05 * n / 7,
              "%s, %d of %d sampled pixels not white" % (info, drawn, n // 7))
        # the panels picture's most frequent colours (not its background) on screen
        ppix, _ = png_decode.decode(want["panels.png"])
        pc = {}
        for i in range(0, len(ppix), 4 * 5):
            c = ppix[i:i + 3]
            pc[c] = pc.get(c, 0) + 1
        top = [c for c, _ in sorted(pc.items(), key=lambda x: -x[1])[1:6]]
        near = lambda c: any(max(abs(a - b) for a, b in zip(c, s)) <= 2 for s in colours)
        shown = sum(1 for c in top if near(c))
        check("report_chromium_panels_shown", shown >= 4,
              "%d of the panels picture's 5 main colours on screen" % shown)
        warn = any(max(abs(a - b) for a, b in zip(c, b"\xb0\x00\x00")) <= 2 for c in colours)
        check("report_chromium_warning_colour", warn == (conv is False),
              "warning colour on screen: %s, converged: %s" % (warn, conv))
wgpy.finish()
