#!/usr/bin/env python3
"""gen-mi-api-table.py - the table of mi_* functions in docs/shader-authors-guide.md.

Reads what mirage exports (engine/host/api/exported_symbols.list), the section and status
tag of each declaration (shaderapi/include/shader.h's "---- 8.x Title [tag]" headers), the
functions the host only stubs (engine/host/api/api_unsupported.cpp), and the functions of
mental ray's API (section 3 of the research reference, ../shared/reference/mi-shader-api.md, or
--reference), and prints a Markdown table: one row per function of either, grouped by section.

    scripts/gen-mi-api-table.py > /tmp/table.md      # then paste it between the guide's markers
    scripts/gen-mi-api-table.py --update docs/shader-authors-guide.md

Not needed to build or test mirage; run it when the ABI or the host's support changes.
"""
import argparse
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
BEGIN = "<!-- mi-api-table: begin (scripts/gen-mi-api-table.py) -->"
END = "<!-- mi-api-table: end -->"


def exported():
    text = (ROOT / "engine/host/api/exported_symbols.list").read_text()
    return set(re.findall(r"^\s*(mi_\w+|mirage_\w+);", text, re.M))


def unsupported():
    text = (ROOT / "engine/host/api/api_unsupported.cpp").read_text()
    return set(re.findall(r"^[A-Za-z][^\n;]*?\b(mi_\w+)\(", text, re.M))


def header_sections():
    """name -> (section title, tag) for each function declared in shader.h / mi_shader_if.h."""
    out = {}
    section, tag = "Parameters and versioning", "supported"
    for line in (ROOT / "shaderapi/include/shader.h").read_text().splitlines():
        m = re.match(r"/\* ---- (8\.\d+) (.*?) \[(.*?)(\]|$)", line)
        if m:
            section, tag = m.group(1) + " " + m.group(2), m.group(3)
            continue
        for name in re.findall(r"\b(mi_\w+)\s*\(", line):
            if re.match(r"^\s*(\w[\w\s\*]*?)\b" + name + r"\s*\(", line) and not line.lstrip().startswith(("*", "/*", "#")):
                out.setdefault(name, (section, tag))
    out.setdefault("mi_get_shader_interface", ("C++ interface (mi_shader_if.h)", "supported"))
    return out


def expand(token):
    """mi_point_to_{world, camera} -> [mi_point_to_world, mi_point_to_camera]."""
    m = re.match(r"(mi_\w*?)\{([^}]*)\}(\w*)", token)
    if not m:
        return [token]
    return [m.group(1) + part.strip() + m.group(3) for part in m.group(2).split(",")]


def mental_ray(reference):
    """The functions (and the macros) of mental ray's API that the reference lists: its section 3,
    the parameter-evaluation functions of its section 2.4, and the families it names by
    pattern only (spelled out here)."""
    text = reference.read_text()
    body = text[text.index("## 3. Library functions"):text.index("## 4. Standard shader libraries")]
    # A bullet's continuation lines join it (a {a, b} list may be broken across lines).
    body = re.sub(r"\n[ \t]+(?![*\s])", " ", body)
    names, macros = set(), set()
    heading = ""
    for line in body.splitlines():
        m = re.match(r"\*\*(.*?)\*\*", line.strip())
        if m:
            heading = m.group(1).lower()
        for tok in re.findall(r"mi_\w*(?:\{[^}]*\}\w*)?(?![\w…*])", line):
            if tok.endswith("_") or tok in ("mi_mem_int", "mi_api", "mi_renderpass"):
                continue   # a family named by its prefix: spelled out below or left out
            for n in expand(tok):
                if "macros" in heading or n in MEM_MACROS:
                    macros.add(n)
                else:
                    names.add(n)
    names |= EXTRA_FUNCTIONS
    macros |= EVAL_MACROS
    spaces = ["world", "camera", "object", "light"]
    for kind in ("vector", "normal"):
        for d in ("to", "from"):
            names.update(f"mi_{kind}_{d}_{s}" for s in spaces)
    for kind in ("reflection_dir", "transmission_dir"):
        for lobe in ("specular", "glossy", "anisglossy", "diffuse"):
            names.add(f"mi_{kind}_{lobe}")
            if lobe != "specular":
                names.add(f"mi_{kind}_{lobe}_x")
    for dim in ("1d", "2d", "3d"):
        names.update({f"mi_noise_{dim}", f"mi_unoise_{dim}", f"mi_noise_{dim}_grad", f"mi_unoise_{dim}_grad"})
    for t in ("color", "scalar", "vector"):
        names.add(f"mi_lookup_{t}_texture_x")
    for v in ("color", "scalar", "vector", "depth", "normal", "label", "coverage"):
        names.update({f"mi_img_get_{v}", f"mi_img_put_{v}"})
    names.update({"mi_mem_int_allocate", "mi_mem_int_reallocate", "mi_mem_int_release",
                  "mi_mem_int_strdup", "mi_mem_int_test_allocate", "mi_mem_blkcreate",
                  "mi_mem_blkallocate", "mi_mem_blkrelease", "mi_api_* (geometry shaders)",
                  "mi_renderpass_*"})
    names = {n for n in names if not n.startswith("mi_api_") or n.startswith("mi_api_*")}
    return names - macros, macros


# Memory macros: the exported functions are mi_mem_int_*.
MEM_MACROS = {"mi_mem_allocate", "mi_mem_release", "mi_mem_reallocate", "mi_mem_strdup",
              "mi_mem_test_allocate"}
# mi_eval_<type> are macros over mi_eval in both.
EVAL_MACROS = {"mi_eval_boolean", "mi_eval_integer", "mi_eval_scalar", "mi_eval_vector",
               "mi_eval_color", "mi_eval_transform", "mi_eval_tag"}
# Section 2.4 (parameter evaluation) and 6 (threads), and the C++ interface's entry point.
EXTRA_FUNCTIONS = {"mi_eval", "mi_is_connected", "mi_is_set", "mi_has_connections", "mi_get_ghost",
                   "mi_has_ghosts", "mi_eval_spectrum", "mi_par_nthreads", "mi_get_shader_interface"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reference", default=str(ROOT.parent / "shared/reference/mi-shader-api.md"))
    ap.add_argument("--update", help="replace the table between the markers in this file")
    args = ap.parse_args()

    mirage = exported()
    stubs = unsupported()
    sections = header_sections()
    mr, macros = mental_ray(pathlib.Path(args.reference))

    rows = {}
    for name in sorted(mr | {n for n in mirage if n.startswith("mi_")}):
        section, tag = sections.get(name, ("Not in mirage", ""))
        if name not in mirage:
            status = "**missing** (not declared: a source using it does not compile)"
        elif name in stubs or tag.startswith("unsupported"):
            status = "declared, **not supported** (returns nothing, warns once)"
        elif tag.startswith("renderer"):
            status = "supported (answered by the renderer's scene)"
        elif tag.startswith("textures"):
            status = "supported (texture system)"
        else:
            status = "supported"
        origin = "yes" if name in mr else "mirage only" if name.startswith("mi_") else ""
        rows.setdefault(section, []).append((name, origin, status))

    def key(sec):
        m = re.match(r"8\.(\d+)", sec)
        return (0, int(m.group(1))) if m else (1 if sec != "Not in mirage" else 2, sec)

    lines = ["| function | in mental ray's API | in mirage |", "|---|---|---|"]
    for sec in sorted(rows, key=key):
        lines.append(f"| **{sec}** | | |")
        for name, origin, status in rows[sec]:
            lines.append(f"| `{name}` | {origin} | {status} |")
    n_mr = len(mr)
    n_ok = sum(1 for r in rows.values() for (n, o, s) in r if o == "yes" and s.startswith("supported"))
    n_stub = sum(1 for r in rows.values() for (n, o, s) in r if o == "yes" and "not supported" in s)
    n_missing = sum(1 for r in rows.values() for (n, o, s) in r if s.startswith("**missing"))
    summary = (f"Of the {n_mr} functions (and families) of mental ray's API listed here, mirage supports "
               f"{n_ok}, declares {n_stub} without supporting them, and lacks {n_missing}. Macros in "
               f"mental ray are macros in mirage too: {', '.join('`' + m + '`' for m in sorted(macros))}.")
    table = "\n".join([BEGIN, summary, "", *lines, END])

    if args.update:
        path = pathlib.Path(args.update)
        text = path.read_text()
        if BEGIN not in text or END not in text:
            sys.exit(f"{path}: no table markers")
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        path.write_text(head + table + tail)
    else:
        print(table)


if __name__ == "__main__":
    main()
