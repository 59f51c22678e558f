#!/usr/bin/env python3
"""Writes one variant of a glTF scene per light (the other lights' KHR_lights_punctual references removed),
into OUT_DIR as NAME_<light>.gltf, with buffer and IES paths made relative to OUT_DIR (tinygltf joins
every uri to the file's folder, so absolute ones do not work). scripts/validate.sh compares
each light alone, so that a difference can be pinned on one light type. Prints "PATH TYPE" per variant
(TYPE: directional, point, spot, or ies for a light with an EXT_lights_ies profile)."""
import json
import os
import sys


def main():
    src, out_dir = sys.argv[1], sys.argv[2]
    g = json.load(open(src))
    base = os.path.relpath(os.path.dirname(os.path.abspath(src)), os.path.abspath(out_dir))
    for b in g.get("buffers", []):
        if not b.get("uri", "data:").startswith("data:"):
            b["uri"] = os.path.join(base, b["uri"])
    for ies in g.get("extensions", {}).get("EXT_lights_ies", {}).get("lights", []):
        if "uri" in ies and not ies["uri"].startswith("data:"):
            ies["uri"] = os.path.join(base, ies["uri"])
    lit = [i for i, n in enumerate(g["nodes"]) if "KHR_lights_punctual" in n.get("extensions", {})]
    stem = os.path.splitext(os.path.basename(src))[0]
    lights = g["extensions"]["KHR_lights_punctual"]["lights"]
    for keep in lit:
        ext = g["nodes"][keep]["extensions"]
        kind = "ies" if "EXT_lights_ies" in ext else lights[ext["KHR_lights_punctual"]["light"]]["type"]
        h = json.loads(json.dumps(g))
        for i in lit:
            if i != keep:
                ext = h["nodes"][i]["extensions"]
                del ext["KHR_lights_punctual"]
                ext.pop("EXT_lights_ies", None)
        name = "".join(c if c.isalnum() else "_" for c in g["nodes"][keep].get("name", "light%d" % keep))
        path = os.path.join(out_dir, "%s_%s.gltf" % (stem, name))
        json.dump(h, open(path, "w"))
        print(path, kind)


main()
