# Body of the Blender script written by `flarelab reference cycles` (embedded into the flarelab binary at
# build time; the generated script prepends FLARELAB = json.loads(...) with the scene data).
# Builds the scene directly from flarelab's own loader output (positions and normals already in world
# space, in glTF's Y-up frame: Blender's Z-up only matters for its UI), maps each material to a
# Diffuse + Glossy (GGX) node graph that reproduces glTF appendix B, each light to a Cycles light with
# radius 0, renders one view layer per light (so that Cycles' one-light-per-sample selection adds no
# noise) and writes a linear multilayer EXR. docs/VALIDATION.md explains every choice.
import array
import sys

import bpy

# Debian 12's numpy 1.24 removed the numpy.bool alias that Blender 3.4's bundled glTF importer uses; we do
# not import through it (and read the geometry without numpy, which Blender's Python may lack), but set
# the alias when numpy is there so that a user extending this script with the importer does not trip.
try:
    import numpy
    if not hasattr(numpy, "bool"):
        numpy.bool = bool
except ImportError:
    pass

D = FLARELAB  # noqa: F821 (defined by the generated header)


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def render_settings(scene):
    s = D["settings"]
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = s["samples"]
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = s["seed"]
    c.light_sampling_threshold = 0.0      # the default 0.01 drops dim lights at random
    c.max_bounces = s["max_bounces"]
    c.diffuse_bounces = s["max_bounces"]
    c.glossy_bounces = s["max_bounces"]
    c.transmission_bounces = 0
    c.volume_bounces = 0
    c.transparent_max_bounces = 0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.filter_width = 0.01                 # sample near pixel centres, as a rasteriser without MSAA does
    c.pixel_filter_type = "GAUSSIAN"   # (BOX ignores the width: it spreads samples over the whole pixel)
    scene.render.threads_mode = "AUTO"
    scene.render.resolution_x = s["width"]
    scene.render.resolution_y = s["height"]
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0    # exposure is applied by flarelab when it converts the EXR
    scene.view_settings.gamma = 1.0
    f = scene.render.image_settings
    f.file_format = "OPEN_EXR_MULTILAYER"
    f.color_depth = "32"
    f.exr_codec = "ZIP"
    scene.render.filepath = s["blender_exr"]
    scene.render.use_file_extension = False
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.world = world


def add_node(tree, kind, location, **inputs):
    n = tree.nodes.new(kind)
    n.location = location
    for k, v in inputs.items():
        setattr(n, k, v)
    return n


def math_node(tree, op, a, b=None, x=0, clamp=False, c=None):
    n = add_node(tree, "ShaderNodeMath", (x, 0), operation=op, use_clamp=clamp)
    for i, v in enumerate((a, b, c)):
        if v is None:
            continue
        if isinstance(v, (int, float)):
            n.inputs[i].default_value = v
        else:
            tree.links.new(v, n.inputs[i])
    return n.outputs[0]


def vec_node(tree, op, a, b, x=0):
    n = add_node(tree, "ShaderNodeVectorMath", (x, -300), operation=op)
    for i, v in enumerate((a, b)):
        if isinstance(v, (list, tuple)):
            n.inputs[i].default_value = v
        elif isinstance(v, (int, float)):
            n.inputs["Scale"].default_value = v
        else:
            tree.links.new(v, n.inputs["Scale"] if (op == "SCALE" and i == 1) else n.inputs[i])
    return n.outputs[0]


def vnode(tree, op, a, b=None, x=0):
    """Vector Math: inputs are sockets or constant 3-vectors; returns the Vector (or Value) output."""
    n = add_node(tree, "ShaderNodeVectorMath", (x, -300), operation=op)
    for i, v in enumerate((a, b)):
        if v is None:
            continue
        if isinstance(v, (list, tuple)):
            n.inputs[i].default_value = v
        else:
            tree.links.new(v, n.inputs[i])
    return n.outputs["Value"] if op in ("DOT_PRODUCT", "LENGTH", "DISTANCE") else n.outputs["Vector"]


def smith_lambda(t, c, alpha, x):
    """GGX Smith Lambda(c) = (sqrt(1 + alpha^2 (1/c^2 - 1)) - 1) / 2 for the cosine c (a socket)."""
    c2 = math_node(t, "MULTIPLY", c, c, x)
    inv = math_node(t, "DIVIDE", 1.0, math_node(t, "MAXIMUM", c2, 1e-8, x), x)
    u = math_node(t, "MULTIPLY_ADD", math_node(t, "SUBTRACT", inv, 1.0, x), alpha * alpha, x, c=1.0)
    return math_node(t, "MULTIPLY", math_node(t, "SUBTRACT", math_node(t, "SQRT", u, None, x), 1.0, x), 0.5, x)


def material(m, light):
    """glTF appendix B: f = (1 - metallic) (1 - F_d) base / pi  +  mix(F_d, F_m, metallic) D V with Schlick
    F(V.H), f90 = 1. Cycles' closures do not expose the half vector, but each copy of the material belongs
    to one light's view layer, so L (hence H) is known in the node graph: F(V.H) is exact for that light's
    direct term. Diffuse BSDF (roughness 0 = Lambert) and Glossy BSDF (GGX, node roughness squared =
    alpha) are added with those colours. Cycles 3.4's GGX uses the separable Smith G1(V) G1(L); the
    Glossy colour carries G_correlated / G_separable so that the product is glTF's height-correlated V."""
    name = (m["name"] or "material") + ("" if light is None else " / " + light["name"])
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    t = mat.node_tree
    t.nodes.clear()
    out = add_node(t, "ShaderNodeOutputMaterial", (1400, 0))
    geo = add_node(t, "ShaderNodeNewGeometry", (-1200, 0))
    v = geo.outputs["Incoming"]
    n = geo.outputs["Normal"]
    if light is None:
        l = v
    elif light["type"] == "ambient":
        # The world layer: the shader cannot see the sampled direction, so F is taken at N.V (L = the
        # mirror direction, H = N), the usual approximation; see docs/VALIDATION.md.
        l = vnode(t, "REFLECT", vec_node(t, "SCALE", v, -1.0, -1100), n, -1000)
    elif light["type"] == "sun":
        l = vnode(t, "NORMALIZE", [-c for c in light["direction"]], None, -1000)
    else:
        l = vnode(t, "NORMALIZE", vnode(t, "SUBTRACT", light["position"], geo.outputs["Position"], -1000), None, -900)
    h = vnode(t, "NORMALIZE", vnode(t, "ADD", v, l, -800), None, -700)
    vdoth = vnode(t, "DOT_PRODUCT", v, h, -600)
    one_minus = math_node(t, "SUBTRACT", 1.0, vdoth, -400, clamp=True)
    m5 = math_node(t, "POWER", one_minus, 5.0, -200, clamp=True)
    base = m["base_color"]
    metallic = m["metallic"]
    f0d = m["f0"]
    # Diffuse: colour = base (1 - metallic) (1 - F_d), F_d = f0d + (1 - f0d) m5.
    fd = math_node(t, "MULTIPLY_ADD", m5, 1.0 - f0d, 0, clamp=True, c=f0d)
    kd = math_node(t, "SUBTRACT", 1.0, fd, 200, clamp=True)
    dcol = vec_node(t, "SCALE", [c * (1.0 - metallic) for c in base], kd, 400)
    diffuse = add_node(t, "ShaderNodeBsdfDiffuse", (700, 200))
    diffuse.inputs["Roughness"].default_value = 0.0
    t.links.new(dcol, diffuse.inputs["Color"])
    # Specular: colour = f0 + (1 - f0) m5, f0 = mix(f0d, base, metallic) per channel.
    f0 = [f0d * (1.0 - metallic) + c * metallic for c in base]
    scol = vec_node(t, "ADD", vec_node(t, "SCALE", [1.0 - c for c in f0], m5, 400), f0, 550)
    alpha = m["cycles_roughness"] ** 2
    if light is not None and light["type"] != "ambient" and D["settings"]["smith_correlated"]:
        nv = math_node(t, "MAXIMUM", vnode(t, "DOT_PRODUCT", n, v, 0), 1e-4, 0)
        nl = math_node(t, "MAXIMUM", vnode(t, "DOT_PRODUCT", n, l, 0), 1e-4, 0)
        lv = smith_lambda(t, nv, alpha, 100)
        ll = smith_lambda(t, nl, alpha, 100)
        sep = math_node(t, "MULTIPLY", math_node(t, "ADD", lv, 1.0, 200), math_node(t, "ADD", ll, 1.0, 200), 300)
        cor = math_node(t, "ADD", math_node(t, "ADD", lv, ll, 200), 1.0, 300)
        ratio = math_node(t, "DIVIDE", sep, cor, 400)
        scol = vec_node(t, "SCALE", scol, ratio, 600)
    glossy = add_node(t, "ShaderNodeBsdfGlossy", (700, -200), distribution="GGX")
    glossy.inputs["Roughness"].default_value = m["cycles_roughness"]
    t.links.new(scol, glossy.inputs["Color"])
    part = light.get("part") if light is not None else None
    if part == "diffuse":      # one closure per layer: no closure-selection noise (ambient layers)
        shader = diffuse.outputs[0]
    elif part == "specular":
        shader = glossy.outputs[0]
    else:
        add = add_node(t, "ShaderNodeAddShader", (1000, 0))
        t.links.new(diffuse.outputs[0], add.inputs[0])
        t.links.new(glossy.outputs[0], add.inputs[1])
        shader = add.outputs[0]
    if m["emission_strength"] > 0.0:
        em = add_node(t, "ShaderNodeEmission", (1000, 300))
        em.inputs["Color"].default_value = list(m["emission_color"]) + [1.0]
        em.inputs["Strength"].default_value = m["emission_strength"]
        if light is not None:
            # In a light's layer the surface glows for the camera only, so that the direct passes hold the
            # punctual light alone (flarelab's direct term); its light on other surfaces is rendered in
            # the emission layer 'E' and counted as indirect ("what is missing").
            path = add_node(t, "ShaderNodeLightPath", (600, 500))
            t.links.new(math_node(t, "MULTIPLY", path.outputs["Is Camera Ray"], m["emission_strength"], 800),
                        em.inputs["Strength"])
        add2 = add_node(t, "ShaderNodeAddShader", (1200, 0))
        t.links.new(shader, add2.inputs[0])
        t.links.new(em.outputs[0], add2.inputs[1])
        shader = add2.outputs[0]
    t.links.new(shader, out.inputs["Surface"])
    return mat


def geometry():
    g = D["geometry"]
    path = g["file"]
    meshes = []
    nv, ni_all = g["vertex_count"], g["index_count"]
    floats, ints = array.array("f"), array.array("I")
    assert floats.itemsize == 4 and ints.itemsize == 4
    with open(path, "rb") as f:
        floats.fromfile(f, nv * 6)
        ints.fromfile(f, ni_all)
    if sys.byteorder != "little":
        floats.byteswap()
        ints.byteswap()
    def triples(a, first, count):
        return [tuple(a[3 * (first + k):3 * (first + k) + 3]) for k in range(count)]
    for o in D["objects"]:
        v0, vn, i0, ni = o["first_vertex"], o["vertex_count"], o["first_index"], o["index_count"]
        tris = [tuple(ints[i0 + 3 * k:i0 + 3 * k + 3]) for k in range(ni // 3)]
        mesh = bpy.data.meshes.new(o["name"])
        mesh.from_pydata(triples(floats, v0, vn), [], tris)
        mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
        mesh.use_auto_smooth = True
        mesh.normals_split_custom_set_from_vertices(triples(floats, nv + v0, vn))
        mesh.materials.append(None)
        meshes.append((mesh, o["material"]))
    return meshes


def instance(meshes, collection, materials):
    """Objects of the shared meshes in one collection, with that collection's materials (object-linked
    slots), so each light's view layer shades with its own material copies."""
    for mesh, index in meshes:
        obj = bpy.data.objects.new(mesh.name, mesh)
        collection.objects.link(obj)
        obj.material_slots[0].link = "OBJECT"
        obj.material_slots[0].material = materials[index]


def look_rotation(forward, up):
    from mathutils import Matrix, Vector
    f = Vector(forward).normalized()
    r = f.cross(Vector(up)).normalized()
    u = r.cross(f)
    # Blender cameras and lights look along their local -Z with +Y up, as glTF's do.
    return Matrix(((r.x, u.x, -f.x), (r.y, u.y, -f.y), (r.z, u.z, -f.z))).to_4x4()


def camera(scene, collection):
    c = D["camera"]
    cam = bpy.data.cameras.new("camera")
    cam.sensor_fit = "VERTICAL"
    cam.angle_y = c["yfov_rad"]
    cam.clip_start = c["znear"]
    cam.clip_end = 1e5
    obj = bpy.data.objects.new("camera", cam)
    from mathutils import Matrix
    obj.matrix_world = Matrix.Translation(c["position"]) @ look_rotation(c["forward"], c["up"])
    collection.objects.link(obj)
    scene.camera = obj


def light_shader(light, l):
    """Point and spot lights: a Cycles point light whose node shader applies the glTF spot cone
    saturate(cos * scale + offset)^2, the IES profile and the KHR range window exactly (Cycles 3.4's own
    spot multiplies by an extra cos and uses a smoothstep; see docs/VALIDATION.md)."""
    light.use_nodes = True
    t = light.node_tree
    t.nodes.clear()
    out = add_node(t, "ShaderNodeOutputLight", (800, 0))
    em = add_node(t, "ShaderNodeEmission", (600, 0))
    em.inputs["Color"].default_value = list(l["color"]) + [1.0]
    strength = None
    if l["type"] == "spot":
        geo = add_node(t, "ShaderNodeNewGeometry", (-600, 0))
        dot = add_node(t, "ShaderNodeVectorMath", (-400, 0), operation="DOT_PRODUCT")
        t.links.new(geo.outputs["Normal"], dot.inputs[0])
        # In a light shader, N points from the light to the lit point.
        dot.inputs[1].default_value = l["direction"]
        x = math_node(t, "MULTIPLY_ADD", dot.outputs["Value"], l["cone_scale"], -200, clamp=True,
                      c=l["cone_offset"])
        strength = math_node(t, "MULTIPLY", x, x, 0)
    if l.get("ies"):
        # IES Texture node (intern/cycles/kernel/svm/ies.h): v = acos(-vec.z), h = atan2(vec.x, vec.y) + pi,
        # so vertical 0 is -Z of its vector and horizontal 0 its -Y, 90 its -X. flarelab's frame
        # (engine/scene/ies.h): vertical 0 along the aim, horizontal 0 along the node's +X, 90 along +Y.
        # With d from the light to the point: vec = (-d.Y, -d.X, -d.aim) gives the same v and h.
        geo_i = add_node(t, "ShaderNodeNewGeometry", (-900, 400))
        d = geo_i.outputs["Normal"]   # in a light shader: from the light to the lit point, world space
        comb = add_node(t, "ShaderNodeCombineXYZ", (-200, 400))
        for k, axis in enumerate((l["ies_axis_y"], l["ies_axis_x"], l["direction"])):
            t.links.new(math_node(t, "MULTIPLY", vnode(t, "DOT_PRODUCT", d, axis, -700), -1.0, -400),
                        comb.inputs[k])
        text = bpy.data.texts.new((l["name"] or "light") + ".ies")
        text.from_string(l["ies_text"])
        ies = add_node(t, "ShaderNodeTexIES", (0, 400))
        ies.mode = "INTERNAL"
        ies.ies = text
        ies.inputs["Strength"].default_value = 1.0
        t.links.new(comb.outputs[0], ies.inputs["Vector"])
        # Fac = candela * 0.0706650768394 (4 pi / 177.83); the light's power carries the rest.
        fac = ies.outputs["Fac"]
        strength = fac if strength is None else math_node(t, "MULTIPLY", strength, fac, 200)
    if l["range_m"] > 0.0:
        fall = add_node(t, "ShaderNodeLightFalloff", (-600, -300))
        fall.inputs["Strength"].default_value = 1.0
        fall.inputs["Smooth"].default_value = 0.0
        r = math_node(t, "DIVIDE", fall.outputs["Linear"], l["range_m"], -400)   # Linear = d
        r4 = math_node(t, "POWER", r, 4.0, -200)
        window = math_node(t, "SUBTRACT", 1.0, r4, 0, clamp=True)
        strength = window if strength is None else math_node(t, "MULTIPLY", strength, window, 200)
    if strength is not None:
        t.links.new(strength, em.inputs["Strength"])
    else:
        em.inputs["Strength"].default_value = 1.0
    t.links.new(em.outputs[0], out.inputs["Surface"])


def lights(scene, meshes):
    from mathutils import Matrix
    made = []
    for i, l in enumerate(D["lights"]):
        col = bpy.data.collections.new("light_%d" % i)
        scene.collection.children.link(col)
        if l["type"] == "sun":
            light = bpy.data.lights.new(l["name"] or "sun", "SUN")
            light.energy = l["sun_strength_w_m2"]
            light.angle = 0.0
            light.color = l["color"]
        else:
            light = bpy.data.lights.new(l["name"] or "light", "POINT")
            light.energy = l["power_w"]
            light.shadow_soft_size = 0.0
            light.color = (1.0, 1.0, 1.0)
            light_shader(light, l)
        light.cycles.cast_shadow = l["cast_shadow"]
        light.cycles.max_bounces = 1024
        light.use_shadow = l["cast_shadow"]
        obj = bpy.data.objects.new(light.name, light)
        obj.matrix_world = Matrix.Translation(l["position"]) @ look_rotation(l["direction"], l["up"])
        col.objects.link(obj)
        instance(meshes, col, [material(m, l) for m in D["materials"]])
        made.append(col.name)
    if D["settings"]["emission_layer"]:
        col = bpy.data.collections.new("emission")
        scene.collection.children.link(col)
        instance(meshes, col, [material(m, None) for m in D["materials"]])
        made.append(col.name)
    return made


def view_layers(scene, light_collections):
    """One view layer per light (Cycles 3.4 picks one light per sample: with several lights that adds
    noise of several percent; alone, a punctual light's direct term is exact), plus 'E' without punctual
    lights, where emissive surfaces light the scene, when the scene has emission or no lights."""
    names = ["L%d" % i for i in range(len(D["lights"]))]
    if D["settings"]["emission_layer"]:
        names.append("E")
    first = scene.view_layers[0]
    first.name = names[0]
    for n in names[1:]:
        scene.view_layers.new(n)
    for i, n in enumerate(names):
        vl = scene.view_layers[n]
        vl.use_pass_combined = True
        vl.use_pass_z = False
        vl.use_pass_diffuse_direct = True
        vl.use_pass_diffuse_indirect = True
        vl.use_pass_diffuse_color = True
        vl.use_pass_glossy_direct = True
        vl.use_pass_glossy_indirect = True
        vl.use_pass_glossy_color = True
        vl.use_pass_emit = True
        for j, c in enumerate(light_collections):
            vl.layer_collection.children[c].exclude = (j != i)
    return names


def ambient(scene, meshes, layer_names):
    """Second render: a constant white world of the given radiance, no punctual lights, objects invisible
    to all but camera rays (flarelab's image-based ambient is unoccluded). View layer 'WD' holds the diffuse closures
    only and 'WS' the glossy ones, so that Cycles does not pick between them per sample (noise); their
    direct passes are the ambient term. A Blender scene has one world for all its view layers, hence the
    separate render."""
    s = D["settings"]
    bg = scene.world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    bg.inputs["Strength"].default_value = s["world_strength"]
    # BSDF sampling only: for a constant, unoccluded world, cosine sampling of the Diffuse BSDF has zero
    # variance and GGX's visible-normal sampling little; light sampling of the world (MIS) only adds noise.
    # (A BSDF ray from the first surface that reaches the world still counts as direct light.)
    scene.world.cycles.sampling_method = "NONE"
    for n in layer_names:
        scene.view_layers[n].use = False
    for layer, part in (("WD", "diffuse"), ("WS", "specular")):
        col = bpy.data.collections.new("ambient_" + part)
        scene.collection.children.link(col)
        marker = {"type": "ambient", "name": "ambient " + part, "part": part}
        instance(meshes, col, [material(m, marker) for m in D["materials"]])
        for obj in col.objects:
            # Unoccluded, as flarelab's ambient: shadow rays and BSDF rays pass through every object
            # (the camera still sees them), so each surface sees the whole world.
            obj.visible_shadow = False
            obj.visible_diffuse = False
            obj.visible_glossy = False
            obj.visible_transmission = False
            obj.visible_volume_scatter = False
        vl = scene.view_layers.new(layer)
        vl.use_pass_combined = True
        vl.use_pass_z = False
        for attr in ("diffuse_direct", "diffuse_color", "glossy_direct", "glossy_color"):
            setattr(vl, "use_pass_" + attr, True)
    for layer, part in (("WD", "diffuse"), ("WS", "specular")):
        for child in scene.view_layers[layer].layer_collection.children:
            child.exclude = child.name not in ("ambient_" + part, "camera")
    scene.render.filepath = s["ambient_exr"]
    print("flarelab: ambient layers WD WS, world %.6g W/(m^2 sr)" % s["world_strength"])
    sys.stdout.flush()
    bpy.ops.render.render(write_still=True)
    print("flarelab: wrote " + s["ambient_exr"])


def main():
    scene = reset()
    render_settings(scene)
    cams = bpy.data.collections.new("camera")
    scene.collection.children.link(cams)
    camera(scene, cams)
    meshes = geometry()
    names = view_layers(scene, lights(scene, meshes))
    print("flarelab: view layers %s, %d samples, %dx%d" % (
        " ".join(names), D["settings"]["samples"], D["settings"]["width"], D["settings"]["height"]))
    sys.stdout.flush()
    bpy.ops.render.render(write_still=True)
    print("flarelab: wrote " + D["settings"]["blender_exr"])
    if D["settings"]["world_strength"] > 0.0:
        ambient(scene, meshes, names)


main()
