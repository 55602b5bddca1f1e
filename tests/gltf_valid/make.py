#!/usr/bin/env python3
"""Writes the hand-made spec-valid glTF files of this folder and expected.txt.

Each file uses one construct that glTF 2.0 allows and that the gltf crate's
types or validation refused (issue 13); the Khronos validator reports each
with zero errors (`node check.mjs`, run from a folder where
`npm install gltf-validator` was done). expected.txt holds, per file, the
triangle count it must load with."""
import base64, json, struct

POSITIONS = ((0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0))
INDICES = (0, 1, 2, 2, 1, 3)

def base():
    pos = b"".join(struct.pack("<3f", *p) for p in POSITIONS)
    idx = b"".join(struct.pack("<H", i) for i in INDICES)
    data = pos + idx
    uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx), "target": 34963},
        ],
        "buffers": [{"byteLength": len(data), "uri": uri}],
    }

cases = []

def case(name, triangles, d):
    with open(name, "w") as f:
        json.dump(d, f, indent=1)
    cases.append((name, triangles))

# An accessor without bufferView (and without sparse) is all zeros
# (glTF 2.0 §3.6.2.4): here the NORMAL, so the quad loads with zero normals.
d = base()
d["accessors"].append({"componentType": 5126, "count": 4, "type": "VEC3"})
d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2
case("accessor_without_buffer_view.gltf", 2, d)

# A texture without source, its image given by an extension instead
# (EXT_texture_webp, used, not required).
d = base()
png = base64.b64encode(bytes.fromhex(
    "89504e470d0a1a0a0000000d4948445200000001000000010806000000"
    "1f15c4890000000d49444154789c6360f8cf00000301010018dd8db00000000049454e44ae426082")).decode()
webp = base64.b64encode(bytes.fromhex(
    "524946461a000000574542505650384c0d0000002f0000001007101111888808")).decode()
uv = struct.pack("<8f", 0, 0, 1, 0, 0, 1, 1, 1)
blob = base64.b64decode(d["buffers"][0]["uri"].split(",")[1]) + uv
d["buffers"][0] = {"byteLength": len(blob),
                   "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}
d["bufferViews"].append({"buffer": 0, "byteOffset": len(blob) - len(uv), "byteLength": len(uv)})
d["accessors"].append({"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"})
d["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 2
d["extensionsUsed"] = ["EXT_texture_webp"]
d["images"] = [{"uri": "data:image/webp;base64," + webp}, {"uri": "data:image/png;base64," + png}]
d["textures"] = [{"extensions": {"EXT_texture_webp": {"source": 0}}}]
d["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
d["meshes"][0]["primitives"][0]["material"] = 0
case("texture_without_source.gltf", 2, d)

# Integers written as floats: JSON has one number type, and 6.0 is 6.
d = base()
text = json.dumps(d, indent=1)
for key in ("count", "bufferView", "byteLength", "componentType", "mesh", "scene", "indices", "POSITION", "buffer"):
    text = text.replace(f'"{key}": ', f'"{key}": FLOAT')
import re
text = re.sub(r"FLOAT(\d+)", r"\1.0", text)
with open("integers_as_floats.gltf", "w") as f:
    f.write(text)
cases.append(("integers_as_floats.gltf", 2))

# An animation channel without target.node: the spec says it is ignored
# (glTF 2.0 §5.3.1, "When undefined, the animated object MAY be defined
# by an extension").
d = base()
times = struct.pack("<2f", 0, 1)
moves = struct.pack("<6f", 0, 0, 0, 1, 0, 0)
extra = times + moves
blob = base64.b64decode(d["buffers"][0]["uri"].split(",")[1]) + extra
d["buffers"][0] = {"byteLength": len(blob),
                   "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}
off = len(blob) - len(extra)
d["bufferViews"] += [{"buffer": 0, "byteOffset": off, "byteLength": 8},
                     {"buffer": 0, "byteOffset": off + 8, "byteLength": 24}]
d["accessors"] += [{"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                   {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC3"}]
d["animations"] = [{"channels": [{"sampler": 0, "target": {"path": "translation"}}],
                    "samplers": [{"input": 2, "output": 3}]}]
case("channel_without_node.gltf", 2, d)

with open("expected.txt", "w") as f:
    for name, tris in cases:
        f.write(f"{name}\t{tris}\n")
