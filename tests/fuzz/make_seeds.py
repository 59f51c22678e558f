#!/usr/bin/env python3
"""Writes the generated seeds of the fuzz corpora from the project's own files (docs/HARDENING.md):
glTF scenes made self-contained (buffers and images as data URIs, images shrunk to 8x8 with ImageMagick
so that a seed stays small), and small PNG and Radiance HDR images from media/. The EXR seeds are written
by the program itself (`flarelab render --out x.exr`, see HARDENING.md). Run from anywhere; needs `convert`."""
import base64, json, os, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
corpus = os.path.join(here, "corpus")

def shrink(src, fmt, size="8x8"):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "x." + fmt)
        subprocess.run(["convert", src, "-resize", size + "!", out], check=True)
        return open(out, "rb").read()

def embed(gltf_path, name):
    g = json.load(open(gltf_path))
    base = os.path.dirname(gltf_path)
    for b in g.get("buffers", []):
        uri = b.get("uri", "")
        if uri and not uri.startswith("data:"):
            data = open(os.path.join(base, uri), "rb").read()
            b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    for im in g.get("images", []):
        uri = im.get("uri", "")
        if uri and not uri.startswith("data:"):
            im["uri"] = "data:image/png;base64," + base64.b64encode(shrink(os.path.join(base, uri), "png")).decode()
    with open(os.path.join(corpus, "gltf", name), "w") as f:
        json.dump(g, f, separators=(",", ":"))

scenes = {
    "node_hierarchy.gltf": "scenes/gltf-blender-io/02_node_hierarchy/02_node_hierarchy.gltf",
    "alpha_mask.gltf": "scenes/gltf-blender-io/01_alpha_mask/01_alpha_mask.gltf",
    "textured_sphere.gltf": "scenes/gltf-blender-io/01_textured_sphere/01_textured_sphere.gltf",
    "light_room.gltf": "scenes/light_room.gltf",
    "hierarchy.gltf": "tests/data/scene/hierarchy.gltf",
}
for name, rel in scenes.items():
    embed(os.path.join(repo, rel), name)

for name, src, size in [("aperture16.png", "media/flare-aperture.png", "16x16"),
                        ("aperture64x48.png", "media/flare-aperture.png", "64x48"),
                        ("contact8.png", "media/demo-contact-sheet.png", "8x8")]:
    open(os.path.join(corpus, "aperture_png", name), "wb").write(shrink(os.path.join(repo, src), "png", size))
for name, src, size in [("sky16x8.hdr", "media/flare-family-night.png", "16x8"),
                        ("room8x4.hdr", "media/validation-room-ies.png", "8x4")]:
    open(os.path.join(corpus, "env_hdr", name), "wb").write(shrink(os.path.join(repo, src), "hdr", size))
print("seeds written under", corpus)
