#!/usr/bin/env python3
"""Generates render/palette_data.cpp from shared/colormaps/*.txt (run once; the output is
committed). Usage: gen_palette_data.py COLORMAP_DIR > render/palette_data.cpp"""
import os
import sys

TABLES = [  # (name in lakecast, file, source note)
    ("algae", "cmocean-algae.txt", "cmocean"),
    ("deep", "cmocean-deep.txt", "cmocean"),
    ("thermal", "cmocean-thermal.txt", "cmocean"),
    ("haline", "cmocean-haline.txt", "cmocean"),
    ("turbid", "cmocean-turbid.txt", "cmocean"),
    ("oxy", "cmocean-oxy.txt", "cmocean"),
    ("matter", "cmocean-matter.txt", "cmocean"),
    ("dense", "cmocean-dense.txt", "cmocean"),
    ("viridis", "viridis.txt", "matplotlib"),
    ("cividis", "cividis.txt", "matplotlib"),
    ("magma", "magma.txt", "matplotlib"),
]

def main():
    d = sys.argv[1]
    lic = open(os.path.join(d, "LICENSE.cmocean.txt")).read().strip().splitlines()
    out = []
    out.append("// palette_data.cpp -- embedded 256-entry colour tables (sRGB in [0, 1]).")
    out.append("// GENERATED once by scripts/gen_palette_data.py from shared/colormaps/*.txt;")
    out.append("// edit the script, not this file.")
    out.append("//")
    out.append("// algae, deep, thermal, haline, turbid, oxy, matter, dense: cmocean (Thyng et al. 2016,")
    out.append("// \"True colors of oceanography\", Oceanography 29(3)), cmocean/rgb/*-rgb.txt,")
    out.append("// under the MIT licence (also in data/colormaps/LICENSE.cmocean.txt):")
    out.append("//")
    for l in lic:
        out.append("//   " + l if l else "//")
    out.append("//")
    out.append("// viridis, magma: matplotlib _cm_listed.py (CC0). cividis: matplotlib _cm_listed.py")
    out.append("// (Nunez, Anderton, Renslow 2018), distributed under matplotlib's licence.")
    out.append('#include "render/palette_data.h"')
    out.append("")
    out.append("namespace lakecast::detail {")
    out.append("")
    out.append("namespace {")
    for name, fn, _ in TABLES:
        rows = [l.split() for l in open(os.path.join(d, fn)) if l.strip()]
        assert len(rows) == 256, fn
        out.append(f"const float k{name.capitalize()}[256][3] = {{")
        for r in rows:
            vals = [float(x) for x in r]
            assert all(0.0 <= v <= 1.0 for v in vals), fn
            out.append("    {" + ", ".join(f"{v:.6f}f" for v in vals) + "},")
        out.append("};")
    out.append("}  // namespace")
    out.append("")
    out.append("const EmbeddedTable kEmbeddedTables[] = {")
    for name, fn, src in TABLES:
        out.append(f'    {{"{name}", "{src}", k{name.capitalize()}}},')
    out.append("};")
    out.append(f"const int kEmbeddedTableCount = {len(TABLES)};")
    out.append("")
    out.append("}  // namespace lakecast::detail")
    print("\n".join(out))

main()
