#!/usr/bin/env python3
"""Generates Flarelab's scenes (scenes/*.gltf + .bin, scenes/ies/*.ies) and the small glTF inputs of the
scene tests (tests/data/scene/). Python standard library only; deterministic output.

    python3 scripts/make_scenes.py            # from the repository root

Units follow KHR_lights_punctual: directional lights in lux, point and spot lights in candela. Colour
temperature: extras {"flarelab_kelvin": K} on the light; IES profiles: EXT_lights_ies (see scenes/README.md).
"""
import base64
import json
import math
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "scenes")
TEST_DATA = os.path.join(ROOT, "tests", "data", "scene")


# ---------------------------------------------------------------- geometry
def uv_sphere(radius, segments=24, rings=12):
    pos, nrm, uv, idx = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            pos.append(tuple(radius * c for c in n))
            nrm.append(n)
            uv.append((s / segments, r / rings))
    for r in range(rings):
        for s in range(segments):
            a = r * (segments + 1) + s
            b = a + segments + 1
            if r != 0:
                idx += [a, b, a + 1]
            if r != rings - 1:
                idx += [a + 1, b, b + 1]
    return pos, nrm, uv, idx


def box(size, inward=False):
    """Axis-aligned box centred at the origin, 4 vertices per face."""
    hx, hy, hz = (s / 2 for s in size)
    pos, nrm, uv, idx = [], [], [], []
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for n, u, v in faces:
        base = len(pos)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = tuple(n[k] * (hx, hy, hz)[k] + su * u[k] * (hx, hy, hz)[k] + sv * v[k] * (hx, hy, hz)[k]
                      for k in range(3))
            pos.append(p)
            nrm.append(tuple(-c for c in n) if inward else n)
            uv.append(((su + 1) / 2, (1 - sv) / 2))
        quad = [base, base + 1, base + 2, base, base + 2, base + 3]
        if inward:
            quad = [base, base + 2, base + 1, base, base + 3, base + 2]
        idx += quad
    return pos, nrm, uv, idx


def plane(size_x, size_z, uv_repeat=1.0):
    hx, hz = size_x / 2, size_z / 2
    pos = [(-hx, 0, hz), (hx, 0, hz), (hx, 0, -hz), (-hx, 0, -hz)]
    nrm = [(0, 1, 0)] * 4
    uv = [(0, uv_repeat), (uv_repeat, uv_repeat), (uv_repeat, 0), (0, 0)]
    return pos, nrm, uv, [0, 1, 2, 0, 2, 3]


def png_rgba(width, height, pixel):
    """A PNG (RGBA8) of pixel(x, y) -> (r, g, b, a)."""
    raw = b"".join(b"\x00" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def quat_axis_angle(axis, degrees):
    h = math.radians(degrees) / 2
    n = math.sqrt(sum(a * a for a in axis))
    return [round(a / n * math.sin(h), 7) for a in axis] + [round(math.cos(h), 7)]


def look_rotation(forward):
    """Quaternion turning -Z onto `forward`, keeping +Y up (no roll)."""
    fx, fy, fz = forward
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    fx, fy, fz = fx / n, fy / n, fz / n
    yaw = math.atan2(-fx, -fz) if abs(fx) + abs(fz) > 1e-9 else 0.0
    pitch = math.asin(fy)
    qy = (0, math.sin(yaw / 2), 0, math.cos(yaw / 2))
    qx = (math.sin(pitch / 2), 0, 0, math.cos(pitch / 2))
    x1, y1, z1, w1 = qy
    x2, y2, z2, w2 = qx
    q = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
         w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
    return [round(c, 7) for c in q]


# ---------------------------------------------------------------- glTF writer
class Gltf:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "flarelab scripts/make_scenes.py"},
                    "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                    "accessors": [], "bufferViews": [], "buffers": []}
        self.bin = bytearray()
        self.lights = []
        self.used = set()
        self.geometry = {}

    def _view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.bin += data
        self.doc["bufferViews"].append(view)
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, values, kind, component=5126, target=34962, minmax=False):
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[kind]
        flat = [c for v in values for c in (v if n > 1 else (v,))]
        fmt = {5126: "f", 5125: "I", 5123: "H"}[component]
        view = self._view(struct.pack("<%d%s" % (len(flat), fmt), *flat), target)
        acc = {"bufferView": view, "componentType": component, "count": len(values), "type": kind}
        if minmax:
            acc["min"] = [min(v[k] for v in values) for k in range(n)]
            acc["max"] = [max(v[k] for v in values) for k in range(n)]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def material(self, name, base=(0.8, 0.8, 0.8, 1.0), metallic=0.0, roughness=0.5, **extra):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(base), "metallicFactor": metallic,
                                                     "roughnessFactor": roughness}}
        m.update(extra)
        self.doc["materials"].append(m)
        return len(self.doc["materials"]) - 1

    def mesh(self, name, geometry, material, normals=True):
        """A one-primitive mesh; meshes made from the same geometry object share its accessors."""
        key = (id(geometry), normals)
        if key not in self.geometry:
            pos, nrm, uv, idx = geometry
            attrs = {"POSITION": self._accessor(pos, "VEC3", minmax=True), "TEXCOORD_0": self._accessor(uv, "VEC2")}
            if normals:
                attrs["NORMAL"] = self._accessor(nrm, "VEC3")
            comp = 5123 if len(pos) < 65536 else 5125
            self.geometry[key] = (attrs, self._accessor(idx, "SCALAR", comp, 34963), geometry)
        attrs, indices, _ = self.geometry[key]
        prim = {"attributes": dict(attrs), "indices": indices, "material": material}
        self.doc["meshes"].append({"name": name, "primitives": [prim]})
        return len(self.doc["meshes"]) - 1

    def node(self, name, parent=None, **fields):
        n = {"name": name}
        n.update(fields)
        self.doc["nodes"].append(n)
        index = len(self.doc["nodes"]) - 1
        if parent is None:
            self.doc["scenes"][0]["nodes"].append(index)
        else:
            self.doc["nodes"][parent].setdefault("children", []).append(index)
        return index

    def light(self, name, kind, intensity, color=(1, 1, 1), kelvin=None, range_m=None, inner=None, outer=None,
              extras=None):
        l = {"name": name, "type": kind, "intensity": intensity, "color": list(color)}
        if range_m:
            l["range"] = range_m
        if kind == "spot":
            l["spot"] = {"innerConeAngle": inner or 0.0, "outerConeAngle": outer or math.pi / 4}
        e = dict(extras or {})
        if kelvin:
            e["flarelab_kelvin"] = kelvin
        if e:
            l["extras"] = e
        self.lights.append(l)
        self.used.add("KHR_lights_punctual")
        return {"KHR_lights_punctual": {"light": len(self.lights) - 1}}

    def camera(self, name, yfov_deg=50.0, znear=0.05, zfar=None):
        p = {"yfov": round(math.radians(yfov_deg), 6), "znear": znear}
        if zfar:
            p["zfar"] = zfar
        self.doc.setdefault("cameras", []).append({"name": name, "type": "perspective", "perspective": p})
        return len(self.doc["cameras"]) - 1

    def finish(self):
        if self.lights:
            self.doc.setdefault("extensions", {})["KHR_lights_punctual"] = {"lights": self.lights}
        if self.used:
            self.doc["extensionsUsed"] = sorted(self.used)
        if not self.doc["materials"]:
            del self.doc["materials"]

    def exposure(self, ev100):
        """The scene's suggested camera exposure: scenes[0].extras.flarelab_ev100."""
        self.doc["scenes"][0].setdefault("extras", {})["flarelab_ev100"] = ev100

    def write(self, folder, name):
        self.finish()
        self.doc["buffers"] = [{"byteLength": len(self.bin), "uri": name + ".bin"}]
        with open(os.path.join(folder, name + ".bin"), "wb") as f:
            f.write(self.bin)
        with open(os.path.join(folder, name + ".gltf"), "w") as f:
            json.dump(self.doc, f, indent=1)
            f.write("\n")

    def write_embedded(self, path):
        """One .gltf with the buffer as a base64 data URI."""
        self.finish()
        self.doc["buffers"] = [{"byteLength": len(self.bin), "uri": "data:application/octet-stream;base64," +
                                base64.b64encode(bytes(self.bin)).decode()}]
        with open(path, "w") as f:
            json.dump(self.doc, f, indent=1)
            f.write("\n")

    def write_glb(self, path):
        self.finish()
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["buffers"] = [{"byteLength": len(self.bin)}]
        js = json.dumps(self.doc).encode()
        js += b" " * ((4 - len(js) % 4) % 4)
        out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(self.bin))
        out += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(self.bin), 0x004E4942) + self.bin
        with open(path, "wb") as f:
            f.write(out)


# ---------------------------------------------------------------- scenes
def validation():
    g = Gltf()
    ground = g.material("Lambert plane", (0.5, 0.5, 0.5, 1.0), 0.0, 1.0)
    g.node("Ground", mesh=g.mesh("Ground", plane(12, 12), ground))
    sphere = uv_sphere(0.4, 32, 16)
    for i in range(5):          # metallic along +X
        for j in range(5):      # roughness along -Z (front row smooth)
            m = g.material("metal %.2f rough %.2f" % (i / 4, j / 4), (0.9, 0.6, 0.3, 1.0), i / 4, max(j / 4, 0.02))
            g.node("Sphere_m%d_r%d" % (i, j), mesh=g.mesh("Sphere_m%d_r%d" % (i, j), sphere, m),
                   translation=[(i - 2) * 1.0, 0.4, -(j - 2) * 1.0])
    g.node("Directional", rotation=look_rotation((0.3, -1.0, -0.5)), extensions=g.light("Directional", "directional", 500.0))
    g.node("Point", translation=[-2.0, 2.0, 2.0], extensions=g.light("Point", "point", 800.0, range_m=20.0))
    g.node("Spot", translation=[2.0, 3.0, 1.0], rotation=look_rotation((0, -1, 0)),
           extensions=g.light("Spot", "spot", 3000.0, inner=math.radians(15), outer=math.radians(30)))
    g.node("Camera", camera=g.camera("Camera", 45.0), translation=[0.0, 4.5, 7.5],
           rotation=look_rotation((0, -4.1, -7.5)))
    g.exposure(9.0)
    g.write(SCENES, "validation")


def downlight_ies():
    """A type C, axially symmetric downlight authored here: 1200 cd * cos^3 up to 60 degrees, a soft edge to
    zero at 75 degrees, nothing above the horizon."""
    vertical = list(range(0, 95, 5))
    values = []
    for v in vertical:
        c = 1200.0 * math.cos(math.radians(v)) ** 3
        if v > 60:
            c *= max(0.0, (75 - v) / 15)
        values.append(round(c, 2))
    lines = ["IESNA:LM-63-2002", "[TEST] flarelab light_room downlight", "[MANUFAC] flarelab (authored)",
             "[LUMCAT] FL-DOWN-1", "[LUMINAIRE] recessed downlight, 1200 cd peak", "TILT=NONE",
             "1 -1 1.0 %d 1 1 2 0.1 0.1 0.0" % len(vertical), "1.0 1.0 15",
             " ".join(str(v) for v in vertical), "0", " ".join("%g" % v for v in values)]
    os.makedirs(os.path.join(SCENES, "ies"), exist_ok=True)
    with open(os.path.join(SCENES, "ies", "downlight.ies"), "w") as f:
        f.write("\n".join(lines) + "\n")


def light_room():
    downlight_ies()
    g = Gltf()
    walls = g.material("Walls", (0.8, 0.8, 0.8, 1.0), 0.0, 0.9)
    g.node("Room", mesh=g.mesh("Room", box((6.0, 3.0, 6.0), inward=True), walls), translation=[0, 1.5, 0])
    g.node("Ball_dielectric", mesh=g.mesh("Ball", uv_sphere(0.5), g.material("White plastic", (0.9, 0.9, 0.9, 1), 0.0, 0.3)),
           translation=[-1.0, 0.5, 0.0])
    g.node("Ball_metal", mesh=g.mesh("Ball_metal", uv_sphere(0.5), g.material("Chrome", (0.95, 0.95, 0.95, 1), 1.0, 0.15)),
           translation=[1.0, 0.5, 0.0])
    g.node("Plinth", mesh=g.mesh("Plinth", box((0.8, 0.8, 0.8)), walls), translation=[0.0, 0.4, -1.8])
    # The IES downlight: a KHR spot for other viewers (peak 1200 cd, 75 degree cut-off), the profile through
    # EXT_lights_ies for flarelab.
    ext = g.light("IES downlight", "spot", 1200.0, outer=math.radians(75), inner=math.radians(50))
    ext["EXT_lights_ies"] = {"light": 0, "multiplier": 1.0}
    g.used.add("EXT_lights_ies")
    g.node("IES_downlight", translation=[0.0, 2.95, 0.0], rotation=look_rotation((0, -1, 0)), extensions=ext)
    g.node("Warm_2700K", translation=[-2.2, 2.2, 2.2], extensions=g.light("Warm 2700K", "point", 120.0, kelvin=2700))
    g.node("Cool_6500K", translation=[2.2, 2.2, -2.2], extensions=g.light("Cool 6500K", "point", 120.0, kelvin=6500))
    g.node("Camera", camera=g.camera("Camera", 70.0), translation=[0.0, 1.6, 2.8],
           rotation=look_rotation((0, -0.35, -1)))
    g.doc["extensions"] = {"EXT_lights_ies": {"lights": [{"uri": "ies/downlight.ies"}]}}
    g.exposure(5.0)
    g.write(SCENES, "light_room")


def checker_uri():
    png = png_rgba(8, 8, lambda x, y: (150, 150, 140, 255) if (x // 4 + y // 4) % 2 else (110, 112, 105, 255))
    return "data:image/png;base64," + base64.b64encode(png).decode()


def outdoor():
    g = Gltf()
    g.doc["images"] = [{"name": "checker", "uri": checker_uri()}]
    g.doc["samplers"] = [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}]
    g.doc["textures"] = [{"sampler": 0, "source": 0}]
    g.used.update({"KHR_texture_transform", "KHR_materials_emissive_strength"})
    ground = g.material("Ground", (1, 1, 1, 1), 0.0, 0.95, **{"pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.95,
        "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {"scale": [40, 40]}}}}})
    g.node("Ground", mesh=g.mesh("Ground", plane(200, 200), ground))
    concrete = g.material("Concrete", (0.55, 0.53, 0.5, 1), 0.0, 0.8)
    glass = g.material("Glassy", (0.2, 0.25, 0.3, 1), 0.0, 0.05)
    for k, (x, z, w, h, d) in enumerate([(-12, -40, 8, 14, 8), (14, -55, 10, 22, 10), (-25, -70, 12, 9, 12)]):
        g.node("Building%d" % k, mesh=g.mesh("Building%d" % k, box((w, h, d)), concrete if k != 1 else glass),
               translation=[x, h / 2, z])
    g.node("Sphere", mesh=g.mesh("Sphere", uv_sphere(1.0, 32, 16), g.material("Chrome", (0.95, 0.95, 0.95, 1), 1.0, 0.1)),
           translation=[2.0, 1.0, -8.0])
    # The sun, 4 degrees above the horizon straight ahead (-Z), 100000 lux, warm at low elevation.
    elev = math.radians(4.0)
    sun = g.light("Sun", "directional", 100000.0, kelvin=4500, extras={"flarelab_sun": True})
    g.node("Sun", rotation=look_rotation((0.0, -math.sin(elev), math.cos(elev))), extensions=sun)
    # Street lamps: a post (parent, rotated a quarter turn) and a head on an arm (child).
    post_mesh = g.mesh("Post", box((0.15, 6.0, 0.15)), concrete)
    head_mat = g.material("Lamp glass", (1, 1, 1, 1), 0.0, 0.5, emissiveFactor=[1.0, 0.85, 0.6],
                          extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 5000.0}})
    head_mesh = g.mesh("LampHead", uv_sphere(0.2, 16, 8), head_mat)
    for k, (x, z, kind) in enumerate([(-4.0, -12.0, "point"), (5.0, -20.0, "spot"), (-6.0, -30.0, "spot")]):
        post = g.node("LampPost%d" % k, translation=[x, 3.0, z], rotation=quat_axis_angle((0, 1, 0), 90))
        g.node("PostBody%d" % k, parent=post, mesh=post_mesh)
        head = g.node("LampHead%d" % k, parent=post, mesh=head_mesh, translation=[1.5, 3.0, 0.0])
        light = g.light("Lamp%d" % k, kind, 4000.0, kelvin=3000, inner=math.radians(40), outer=math.radians(60))
        g.node("LampLight%d" % k, parent=head, translation=[0.0, -0.25, 0.0],
               rotation=quat_axis_angle((1, 0, 0), -90) if kind == "spot" else None, extensions=light)
    g.node("Camera", camera=g.camera("Camera", 55.0, 0.1, 1000.0), translation=[0.0, 1.7, 6.0],
           rotation=look_rotation((0.0, 0.05, -1.0)))
    for n in g.doc["nodes"]:
        if n.get("rotation") is None:
            n.pop("rotation", None)
    g.exposure(15.0)
    g.write(SCENES, "outdoor")


def outdoor_night():
    """The outdoor street after dark: no sun, a 0.25 lx full moon behind the camera, five 3000 K street lamps
    (two points, three spots) whose heads face the camera, for the flare family's cheap flares."""
    g = Gltf()
    g.doc["images"] = [{"name": "checker", "uri": checker_uri()}]
    g.doc["samplers"] = [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}]
    g.doc["textures"] = [{"sampler": 0, "source": 0}]
    g.used.update({"KHR_texture_transform", "KHR_materials_emissive_strength"})
    ground = g.material("Ground", (1, 1, 1, 1), 0.0, 0.95, **{"pbrMetallicRoughness": {
        "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.95,
        "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {"scale": [40, 40]}}}}})
    g.node("Ground", mesh=g.mesh("Ground", plane(200, 200), ground))
    concrete = g.material("Concrete", (0.55, 0.53, 0.5, 1), 0.0, 0.8)
    glass = g.material("Glassy", (0.2, 0.25, 0.3, 1), 0.0, 0.05)
    for k, (x, z, w, h, d) in enumerate([(-12, -40, 8, 14, 8), (14, -55, 10, 22, 10), (-25, -70, 12, 9, 12)]):
        g.node("Building%d" % k, mesh=g.mesh("Building%d" % k, box((w, h, d)), concrete if k != 1 else glass),
               translation=[x, h / 2, z])
    g.node("Sphere", mesh=g.mesh("Sphere", uv_sphere(1.0, 32, 16), g.material("Chrome", (0.95, 0.95, 0.95, 1), 1.0, 0.1)),
           translation=[2.0, 1.0, -8.0])
    # The moon: behind and above the camera (it lights the street faintly and draws no flare).
    elev = math.radians(35.0)
    moon = g.light("Moon", "directional", 0.25, kelvin=4100, extras={"flarelab_sun": True})
    g.node("Moon", rotation=look_rotation((0.2, -math.sin(elev), -math.cos(elev))), extensions=moon)
    post_mesh = g.mesh("Post", box((0.15, 6.0, 0.15)), concrete)
    head_mat = g.material("Lamp glass", (1, 1, 1, 1), 0.0, 0.5, emissiveFactor=[1.0, 0.85, 0.6],
                          extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 5000.0}})
    head_mesh = g.mesh("LampHead", uv_sphere(0.2, 16, 8), head_mat)
    # Spots aimed 60 degrees below the horizon toward the camera (+Z) so that their cones include it; in the
    # post's frame (a quarter turn about +Y) the world's +Z is the local -X.
    lamps = [(-4.0, -12.0, "point"), (5.0, -20.0, "spot"), (-6.0, -30.0, "spot"), (7.0, -42.0, "spot"),
             (-3.5, -55.0, "point")]
    for k, (x, z, kind) in enumerate(lamps):
        post = g.node("LampPost%d" % k, translation=[x, 3.0, z], rotation=quat_axis_angle((0, 1, 0), 90))
        g.node("PostBody%d" % k, parent=post, mesh=post_mesh)
        head = g.node("LampHead%d" % k, parent=post, mesh=head_mesh, translation=[1.5 if x < 0 else -1.5, 3.0, 0.0])
        light = g.light("Lamp%d" % k, kind, 4000.0, kelvin=3000, inner=math.radians(50), outer=math.radians(75))
        aim = (-math.cos(math.radians(60)), -math.sin(math.radians(60)), 0.0)
        g.node("LampLight%d" % k, parent=head, translation=[0.0, -0.25, 0.0],
               rotation=look_rotation(aim) if kind == "spot" else None, extensions=light)
    g.node("Camera", camera=g.camera("Camera", 55.0, 0.1, 1000.0), translation=[0.0, 1.7, 6.0],
           rotation=look_rotation((0.0, 0.12, -1.0)))
    for n in g.doc["nodes"]:
        if n.get("rotation") is None:
            n.pop("rotation", None)
    g.exposure(3.0)
    g.write(SCENES, "outdoor_night")


# ---------------------------------------------------------------- test inputs
def test_inputs():
    os.makedirs(TEST_DATA, exist_ok=True)
    # Hierarchy with matrix and TRS nodes, no normals (flat normals generated), buffer as a data URI.
    g = Gltf()
    m = g.mesh("Tri", ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], None, [(0, 0), (1, 0), (0, 1)], [0, 1, 2]),
               g.material("Red", (1, 0, 0, 1)), normals=False)
    parent = g.node("Parent", translation=[1, 2, 3], rotation=quat_axis_angle((0, 1, 0), 90), scale=[2, 2, 2])
    child = g.node("Child", parent=parent, translation=[1, 0, 0], mesh=m)
    g.node("Grandchild", parent=child, matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1],
           extensions=g.light("Warm", "point", 10.0, kelvin=2700, extras={"flarelab_ies": "iesfile.ies",
                                                                          "flarelab_ies_multiplier": 2.0}))
    g.doc["cameras"] = [{"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1, "znear": 0.1, "zfar": 50}}]
    g.node("OrthoCamera", camera=0, translation=[0, 0, 10])
    g.write_embedded(os.path.join(TEST_DATA, "hierarchy.gltf"))
    with open(os.path.join(TEST_DATA, "iesfile.ies"), "w") as f:
        f.write("IESNA:LM-63-1995\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 1\n0 45 90\n0\n100 80 10\n")
    # A .glb with an embedded PNG in the binary chunk, texture transform and MASK.
    g = Gltf()
    png = png_rgba(2, 2, lambda x, y: (255, 0, 0, 255) if x == y else (0, 0, 255, 0))
    g.doc["images"] = [{"bufferView": g._view(png), "mimeType": "image/png"}]
    g.doc["textures"] = [{"source": 0}]
    g.used.add("KHR_texture_transform")
    mat = g.material("Masked", (1, 1, 1, 1), alphaMode="MASK", alphaCutoff=0.3, doubleSided=True)
    g.doc["materials"][mat]["pbrMetallicRoughness"]["baseColorTexture"] = {
        "index": 0, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0], "rotation": 1.5707963, "scale": [2, 3]}}}
    g.node("Quad", mesh=g.mesh("Quad", plane(1, 1), mat))
    g.write_glb(os.path.join(TEST_DATA, "embedded.glb"))


def main():
    os.makedirs(SCENES, exist_ok=True)
    validation()
    light_room()
    outdoor()
    outdoor_night()
    test_inputs()


if __name__ == "__main__":
    main()
