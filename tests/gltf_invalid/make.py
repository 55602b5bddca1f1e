#!/usr/bin/env python3
"""Writes the hand-made invalid glTF files of this folder and expected.txt.

Each file breaks exactly one rule; expected.txt holds, per file, the text
the loader's error must contain. Run it again after changing a case."""
import base64, json, struct

def buffer_bytes(positions, indices=None, normals=None):
    data = b"".join(struct.pack("<3f", *p) for p in positions)
    views, accessors = [], []
    views.append({"buffer": 0, "byteOffset": 0, "byteLength": len(data)})
    accessors.append({"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
                      "min": [0, 0, 0], "max": [1, 1, 1]})
    if normals is not None:
        off = len(data)
        nd = b"".join(struct.pack("<3f", *n) for n in normals)
        data += nd
        views.append({"buffer": 0, "byteOffset": off, "byteLength": len(nd)})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126, "count": len(normals), "type": "VEC3"})
    if indices is not None:
        off = len(data)
        idx = b"".join(struct.pack("<H", i) for i in indices)
        data += idx + b"\0" * ((4 - len(idx) % 4) % 4)
        views.append({"buffer": 0, "byteOffset": off, "byteLength": len(idx)})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"})
    return data, views, accessors

def doc(positions=((0, 0, 0), (1, 0, 0), (0, 1, 0)), indices=(0, 1, 2), normals=None, **patch):
    data, views, accessors = buffer_bytes(positions, indices, normals)
    attrs = {"POSITION": 0}
    if normals is not None:
        attrs["NORMAL"] = 1
    prim = {"attributes": attrs}
    if indices is not None:
        prim["indices"] = len(accessors) - 1
    d = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [prim]}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": views,
        "accessors": accessors,
    }
    for k, v in patch.items():
        v(d) if callable(v) else d.__setitem__(k, v)
    return d

cases = {}
def case(name, expect, d=None, raw=None):
    cases[name] = expect
    with open(name, "wb") as f:
        f.write(raw if raw is not None else json.dumps(d, indent=1).encode())

case("index_out_of_range.gltf", "element 2 is 5, but there are only 3 vertices", doc(indices=(0, 1, 5)))
case("nan_position.gltf", "vertex 1 is NaN or Inf", doc(positions=((0, 0, 0), (float("inf"), 0, 0), (0, 1, 0))))
def nan_node(d): d["nodes"][0]["matrix"] = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1e39, 0, 0, 1]
case("inf_transform.gltf", "node 0: its transform contains NaN or Inf", doc(x=nan_node))
case("mismatched_counts.gltf", "NORMAL accessor 1 has 2 elements, but POSITION has 3",
     doc(normals=((0, 0, 1), (0, 0, 1))))
def overrun(d): d["accessors"][0]["count"] = 100
case("accessor_overrun.gltf", "accessor 0 (100 elements of 12 bytes at offset 0) overruns buffer view 0", doc(x=overrun))
def view_overrun(d): d["bufferViews"][0]["byteLength"] = 4000
case("view_overrun.gltf", "buffer view 0 (offset 0, length 4000) overruns buffer 0", doc(x=view_overrun))
def cycle(d):
    d["nodes"] = [{"children": [1]}, {"children": [0], "mesh": 0}]
case("node_cycle.gltf", "is its own ancestor", doc(x=cycle))
def two_parents(d):
    d["nodes"] = [{"children": [2]}, {"children": [2]}, {"mesh": 0}]
    d["scenes"] = [{"nodes": [0, 1]}]
case("two_parents.gltf", "node 2 has two parents (nodes 0 and 1)", doc(x=two_parents))
def no_position(d):
    d["meshes"][0]["primitives"][0]["attributes"] = {"NORMAL": 0}
case("missing_position.gltf", "POSITION", doc(x=no_position))
def required(d): d["extensionsRequired"] = ["KHR_texture_basisu"]; d["extensionsUsed"] = ["KHR_texture_basisu"]
case("required_extension.gltf", "KHR_texture_basisu", doc(x=required))
def bad_uri(d): d["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@not base64@@@"
case("bad_data_uri.gltf", "data URI is not valid base64", doc(x=bad_uri))
def short(d): d["buffers"][0]["byteLength"] = 1000
case("buffer_too_short.gltf", "buffer 0 declares 1000 bytes but holds", doc(x=short))
def lines(d): d["meshes"][0]["primitives"][0]["mode"] = 1
case("lines_only.gltf", "has no triangles (1 primitive(s) were points or lines)", doc(x=lines))
def missing_file(d): d["buffers"][0]["uri"] = "does-not-exist.bin"
case("missing_buffer_file.gltf", "does-not-exist.bin", doc(x=missing_file))
case("not_json.gltf", "not a valid glTF 2.0 file", raw=b"this is not json {")
# GLB: right magic, wrong version.
case("bad_glb_version.glb", "not a valid glTF 2.0 file", raw=b"glTF" + struct.pack("<II", 1, 20) + b"\0" * 8)
# GLB: a JSON chunk that claims more bytes than the file has.
case("truncated_glb.glb", "not a valid glTF 2.0 file", raw=b"glTF" + struct.pack("<II", 2, 28) + struct.pack("<I", 1000) + b"JSON" + b"{}  ")

with open("expected.txt", "w") as f:
    for name, expect in cases.items():
        f.write(f"{name}\t{expect}\n")
