#!/usr/bin/env python3
"""Converts an Embree tutorial scene (an .obj with its .mtl, and the .ecs option file that gives
the camera and a point light) into an equivalent mental ray 3 .mi scene for mirage.

    bench/obj_to_mi.py cornell_box.ecs OUT.mi [--size W H] [--samples L]

Correspondence (what pathtracer --max-path-length 1 computes, and the .mi that does the same work):

  obj vertices and faces    one mi object, one identity instance; every face a `c` polygon with
                            its `usemtl` material (pathtracer flattens the OBJ into one scene,
                            --instancing none). Faces stay as written: both renderers see both
                            sides (mirage's default face flag is `both`, Embree culls nothing).
  mtl Kd                    mib_illum_lambert "diffuse" Kd, "ambient" 0. Ka, Ks and emission are
                            not used by pathtracer's direct lighting of an OBJ material without
                            emitting faces; none of the shipped box's light faces is drawn.
  -pointlight P I           a point light at P (mib_light_point, "shadow" on). pathtracer's point
                            light falls off as I / d^2 and its OBJ diffuse BRDF is Kd / pi;
                            mib_light_point has no inverse-square falloff, so its colour is
                            I / (pi d_ref^2), d_ref the height of the light above the lowest
                            vertex (the floor): the shading agrees at distance d_ref from the
                            light and differs by (d_ref / d)^2 elsewhere, so the pictures match in
                            view, geometry and shadow outlines but not in brightness. The work
                            per sample is the same: one eye ray, one shadow ray per lit hit.
  -vp -vi -vu -fov          the camera instance: eye at vp looking at vi with up vu (pathtracer is
                            right-handed by default); mental ray cameras look down -z with +y up,
                            so camera x = normalize(up x back), y = back x x, z = back =
                            normalize(vp - vi). The instance matrix is world -> camera
                            (row vectors, translation in the last row). fov is pathtracer's
                            vertical field of view: focal 1, aperture 2 tan(fov/2) * aspect
                            (the aperture is the film width; the film height is aperture/aspect).
  --size W H, --spp         resolution W H; samples L L with 4^L = spp (mirage samples a pixel on
                            a 2^L x 2^L stratified grid, pathtracer takes spp random samples).
"""
import argparse
import math
import os
import shlex
import sys


def fail(msg):
    sys.stderr.write("obj_to_mi: error: %s\n" % msg)
    sys.exit(1)


def read_ecs(path):
    """The .ecs options as (obj path, camera dict, list of point lights)."""
    with open(path) as f:
        words = shlex.split(f.read(), comments=True)
    base = os.path.dirname(os.path.abspath(path))
    obj, cam, lights = None, {}, []
    i = 0

    def floats(n):
        nonlocal i
        vals = [float(w) for w in words[i + 1:i + 1 + n]]
        if len(vals) != n:
            fail("%s: %s needs %d numbers" % (path, words[i], n))
        i += n
        return vals

    while i < len(words):
        w = words[i].lstrip("-")
        if w == "i":
            obj = os.path.join(base, words[i + 1])
            i += 1
        elif w in ("vp", "vi", "vu"):
            cam[w] = floats(3)
        elif w == "fov":
            cam["fov"] = floats(1)[0]
        elif w == "pointlight":
            v = floats(6)
            lights.append((v[:3], v[3:]))
        else:
            fail("%s: option %s is not converted" % (path, words[i]))
        i += 1
    if not obj:
        fail("%s: no -i scene" % path)
    for k in ("vp", "vi", "vu", "fov"):
        if k not in cam:
            fail("%s: no -%s" % (path, k))
    if not lights:
        fail("%s: no -pointlight" % path)
    return obj, cam, lights


def read_mtl(path):
    kd, name = {}, None
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "newmtl":
                name = t[1]
                kd[name] = [1.0, 1.0, 1.0]
            elif t[0] == "Kd" and name:
                kd[name] = [float(x) for x in t[1:4]]
    return kd


def read_obj(path):
    """Vertices, faces as (material, [vertex index]) and the Kd table."""
    verts, faces, kd, mtl = [], [], {}, "default"
    with open(path) as f:
        for n, line in enumerate(f, 1):
            t = line.split()
            if not t or t[0].startswith("#"):
                continue
            if t[0] == "v":
                verts.append([float(x) for x in t[1:4]])
            elif t[0] == "f":
                idx = []
                for w in t[1:]:
                    k = int(w.split("/")[0])
                    idx.append(k - 1 if k > 0 else len(verts) + k)
                if any(k < 0 or k >= len(verts) for k in idx) or len(idx) < 3:
                    fail("%s:%d: bad face" % (path, n))
                faces.append((mtl, idx))
            elif t[0] == "usemtl":
                mtl = t[1]
            elif t[0] == "mtllib":
                kd.update(read_mtl(os.path.join(os.path.dirname(path), t[1])))
    return verts, faces, kd


def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def unit(a):
    l = math.sqrt(dot(a, a))
    return [a[0] / l, a[1] / l, a[2] / l]


def fmt(xs): return " ".join("%.9g" % x for x in xs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ecs")
    ap.add_argument("out")
    ap.add_argument("--size", nargs=2, type=int, default=[512, 512])
    ap.add_argument("--samples", type=int, default=1, help="4^L samples per pixel")
    a = ap.parse_args()
    obj, cam, lights = read_ecs(a.ecs)
    verts, faces, kd = read_obj(obj)
    used = sorted({m for m, _ in faces})
    w, h = a.size
    aspect = w / h

    back = unit(sub(cam["vp"], cam["vi"]))  # camera +z: mental ray looks down -z
    x = unit(cross(cam["vu"], back))
    y = cross(back, x)
    # world -> camera = [R | t] with the axes as columns of R (row vectors: p_cam = p_world R + t).
    t = [-dot(cam["vp"], x), -dot(cam["vp"], y), -dot(cam["vp"], back)]
    w2c = [x[0], y[0], back[0], 0, x[1], y[1], back[1], 0, x[2], y[2], back[2], 0, t[0], t[1], t[2], 1]
    aperture = 2 * math.tan(math.radians(cam["fov"]) / 2) * aspect
    lowest = min(v[1] for v in verts)

    o = []
    o.append("# Generated by bench/obj_to_mi.py from %s (%s): see that script for the correspondence."
             % (os.path.basename(a.ecs), os.path.basename(obj)))
    o.append('link "base.so"\n$include <base.mi>\n')
    o.append('options "opt"\n    object space\n    samples %d %d\n    trace depth 1 1 1\n    shadow on\n    face both\nend options\n'
             % (a.samples, a.samples))
    o.append('camera "cam"\n    output "rgb" "png" "cornell_box.png"\n    focal 1\n    aperture %.9g\n    aspect %.9g\n'
             '    resolution %d %d\nend camera' % (aperture, aspect, w, h))
    o.append('instance "cam_i" "cam" transform %s end instance\n' % fmt(w2c))
    light_names = []
    for n, (p, inten) in enumerate(lights):
        d_ref = p[1] - lowest
        col = [c / (math.pi * d_ref * d_ref) for c in inten]
        name = "light%d" % n
        light_names.append(name + "_i")
        o.append("# pointlight %s, intensity %s: colour I / (pi %.6g^2)" % (fmt(p), fmt(inten), d_ref))
        o.append('light "%s"\n    "mib_light_point" ("color" %s, "shadow" on, "factor" 0)\n    origin 0 0 0\nend light'
                 % (name, fmt(col)))
        o.append('instance "%s_i" "%s" transform 1 0 0 0  0 1 0 0  0 0 1 0  %s 1 end instance\n'
                 % (name, name, fmt([-p[0], -p[1], -p[2]])))
    lights_list = ", ".join('"%s"' % n for n in light_names)
    for m in used:
        o.append('material "%s" "mib_illum_lambert" ("ambient" 0 0 0, "diffuse" %s, "lights" [%s]) end material'
                 % (m, fmt(kd.get(m, [1, 1, 1])), lights_list))
    o.append("")
    o.append('object "scene"\n    visible on\n    shadow on\n    trace on\n    group')
    for v in verts:
        o.append("        " + fmt(v))
    o.append("        " + " ".join("v %d" % i for i in range(len(verts))))
    for m, idx in faces:
        o.append('        c "%s" %s' % (m, " ".join(str(i) for i in idx)))
    o.append("    end group\nend object")
    o.append('instance "scene_i" "scene" end instance\n')
    o.append('instgroup "root" "cam_i" %s "scene_i" end instgroup\n'
             % " ".join('"%s"' % n for n in light_names))
    o.append('render "root" "cam_i" "opt"')
    with open(a.out, "w") as f:
        f.write("\n".join(o) + "\n")


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError) as e:
        fail(str(e))
