#!/usr/bin/python3
"""Converts the LibHand hand (OGRE XML mesh and skeleton) into the glTF 2.0 binary that
hotrack's mesh hand loader reads (src/sim/mesh_hand.cc): models/meshes/libhand/right.glb.

A one-time conversion; the .glb is committed. The steps (models/meshes/libhand/README.md):

    apt-get install -y ogre-1.12-tools
    OgreXMLConverter /path/to/libhand/hand.mesh /tmp/libhand/hand.mesh.xml
    /usr/bin/python3 scripts/convert-libhand.py /tmp/libhand/hand.mesh.xml \\
        /path/to/libhand/hand.skeleton.xml models/meshes/libhand/right.glb

Needs python3 and numpy (Debian: python3-numpy). The output is the same byte for byte on
every run.

What it does:
  * keeps the "skin" submesh (the "blackness" submesh is the cap of the forearm's cut end) and
    drops the forearm: every triangle with a vertex more than --forearm-mm proximal of the wrist
    joint (along the forearm bone) goes, and the vertices nothing uses any more;
  * maps the 22 LibHand bones onto the 25 WebXR hand joints (the table BONE_TO_JOINT below;
    the four helper bones, which LibHand never poses, go to the wrist with the palm),
    sums each vertex's weights per joint, keeps the four largest and renormalises them (OGRE
    too blends at most four bones per vertex and normalises their weights);
  * places the joints at LibHand's bone heads, except two kinds that have no LibHand bone:
    the finger metacarpals (WebXR's joints sit near the carpometacarpal joints): a third of
    the way from the wrist to the finger's MCP joint; the tips: on the distal bone's axis at
    the farthest skin vertex that bone moves (with at least half its weight);
  * gives every joint WebXR's frame convention: -z along the bone toward the next joint, +y out
    of the back of the hand (the nail side of a phalanx; the palm's back for the wrist and
    finger metacarpals);
  * turns and moves the whole mesh so that the wrist joint sits at the origin with the frame of
    the WebXR generic right hand's wrist (fingers toward -y, the back of the hand toward +x, the
    thumb toward -z), and scales LibHand's units to metres (--metres-per-unit).
"""

import argparse
import json
import math
import struct
import sys
import xml.etree.ElementTree as ET

import numpy as np

JOINT_NAMES = [
    "wrist",
    "thumb-metacarpal", "thumb-phalanx-proximal", "thumb-phalanx-distal", "thumb-tip",
    "index-finger-metacarpal", "index-finger-phalanx-proximal",
    "index-finger-phalanx-intermediate", "index-finger-phalanx-distal", "index-finger-tip",
    "middle-finger-metacarpal", "middle-finger-phalanx-proximal",
    "middle-finger-phalanx-intermediate", "middle-finger-phalanx-distal", "middle-finger-tip",
    "ring-finger-metacarpal", "ring-finger-phalanx-proximal",
    "ring-finger-phalanx-intermediate", "ring-finger-phalanx-distal", "ring-finger-tip",
    "pinky-finger-metacarpal", "pinky-finger-phalanx-proximal",
    "pinky-finger-phalanx-intermediate", "pinky-finger-phalanx-distal", "pinky-finger-tip",
]
J = {name: i for i, name in enumerate(JOINT_NAMES)}

# LibHand's fingers, from the skeleton's geometry: finger5 hangs off "metacarpals" directly,
# starts near the wrist and volar of the palm: the thumb; finger4 is next to it (index),
# finger1 farthest from it and shortest (little). "Bone" … "Bone.003" are helper bones from
# the end of "metacarpals" to each finger's first joint: that finger's metacarpal.
FINGERS = {"thumb": 5, "index-finger": 4, "middle-finger": 3, "ring-finger": 2,
           "pinky-finger": 1}
HELPER = {"pinky-finger": "Bone", "ring-finger": "Bone.001", "middle-finger": "Bone.002",
          "index-finger": "Bone.003"}

# LibHand bone -> WebXR joint whose skin weights it becomes. root and carpals lie proximal of
# the wrist (the forearm), metacarpals is the palm: all three are the wrist. The helper bones
# are never posed by LibHand (scene_spec.yml's bone map leaves them out): their skin moves
# rigidly with metacarpals, so it is the wrist's too, and the WebXR finger metacarpal joints
# carry no skin: LibHand's palm is one rigid bone.
BONE_TO_JOINT = {"root": "wrist", "carpals": "wrist", "metacarpals": "wrist",
                 "finger5joint1": "thumb-metacarpal", "finger5joint2": "thumb-phalanx-proximal",
                 "finger5joint3": "thumb-phalanx-distal"}
for _finger, _n in FINGERS.items():
    if _finger == "thumb":
        continue
    BONE_TO_JOINT[HELPER[_finger]] = "wrist"
    BONE_TO_JOINT["finger%djoint1" % _n] = _finger + "-phalanx-proximal"
    BONE_TO_JOINT["finger%djoint2" % _n] = _finger + "-phalanx-intermediate"
    BONE_TO_JOINT["finger%djoint3" % _n] = _finger + "-phalanx-distal"

# The WebXR generic right hand's wrist frame in its file (columns x, y, z): the bone toward
# the fingers along -y (the joint's -z), the back of the hand +x (the joint's +y).
WEBXR_WRIST_FRAME = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


def axis_angle_matrix(axis, angle):
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    c, s = math.cos(angle), math.sin(angle)
    t = 1 - c
    return np.array([[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
                     [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
                     [z * x * t - y * s, z * y * t + x * s, c + z * z * t]])


def read_skeleton(path):
    """Bone name -> (rotation, head) in the mesh's frame, the bind pose (OGRE's initial state)."""
    root = ET.parse(path).getroot()
    local = {}
    for bone in root.find("bones"):
        p, r = bone.find("position"), bone.find("rotation")
        a = r.find("axis")
        local[bone.get("name")] = (
            axis_angle_matrix([float(a.get(k)) for k in "xyz"], float(r.get("angle"))),
            np.array([float(p.get(k)) for k in "xyz"]))
    parent = {bp.get("bone"): bp.get("parent") for bp in root.find("bonehierarchy")}
    ids = {bone.get("name"): int(bone.get("id")) for bone in root.find("bones")}
    world = {}

    def resolve(name):
        if name not in world:
            r, t = local[name]
            if name in parent:
                pr, pt = resolve(parent[name])
                r, t = pr @ r, pr @ t + pt
            world[name] = (r, t)
        return world[name]

    for name in local:
        resolve(name)
    return world, ids


def read_mesh(path, ids):
    root = ET.parse(path).getroot()
    geometry = root.find("sharedgeometry")
    positions, normals = [], []
    for buffer in geometry.findall("vertexbuffer"):
        if buffer.get("positions") != "true":
            continue
        for v in buffer.findall("vertex"):
            p, n = v.find("position"), v.find("normal")
            positions.append([float(p.get(k)) for k in "xyz"])
            normals.append([float(n.get(k)) for k in "xyz"])
    positions, normals = np.array(positions), np.array(normals)
    submeshes = {}
    for sub in root.find("submeshes"):
        if sub.get("usesharedvertices") != "true" or sub.get("operationtype") != "triangle_list":
            sys.exit("unexpected submesh layout")
        submeshes[sub.get("material")] = np.array(
            [[int(f.get(k)) for k in ("v1", "v2", "v3")] for f in sub.find("faces")])
    weights = np.zeros((len(positions), max(ids.values()) + 1))
    for a in root.find("boneassignments"):
        weights[int(a.get("vertexindex")), int(a.get("boneindex"))] += float(a.get("weight"))
    return positions, normals, submeshes, weights


def unit(v):
    return v / np.linalg.norm(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh_xml")
    ap.add_argument("skeleton_xml")
    ap.add_argument("out_glb")
    ap.add_argument("--metres-per-unit", type=float, default=0.05,
                    help="LibHand's length unit in metres (default 0.05)")
    ap.add_argument("--forearm-mm", type=float, default=10.0,
                    help="keep the forearm's skin this far proximal of the wrist joint")
    args = ap.parse_args()

    bones, ids = read_skeleton(args.skeleton_xml)
    positions, normals, submeshes, bone_weights = read_mesh(args.mesh_xml, ids)
    if set(BONE_TO_JOINT) != set(ids):
        sys.exit("the skeleton's bones are not LibHand's: %s" % sorted(ids))

    # Bone name -> its head and its frame columns (LibHand/Blender: +y along the bone).
    head = {n: bones[n][1] for n in bones}
    along = {n: bones[n][0][:, 1] for n in bones}
    back = {n: bones[n][0][:, 2] for n in bones}  # +z: the back of the hand / the nail side

    # --- joint positions (LibHand units, LibHand frame) ---
    joint = np.zeros((25, 3))
    joint[J["wrist"]] = head["metacarpals"]
    for finger, n in FINGERS.items():
        names = ["finger%djoint%d" % (n, k) for k in (1, 2, 3)]
        if finger == "thumb":
            slots = ["thumb-metacarpal", "thumb-phalanx-proximal", "thumb-phalanx-distal"]
        else:
            slots = [finger + "-phalanx-" + s for s in ("proximal", "intermediate", "distal")]
            joint[J[finger + "-metacarpal"]] = (
                joint[J["wrist"]] + (head[names[0]] - joint[J["wrist"]]) / 3.0)
        for slot, name in zip(slots, names):
            joint[J[slot]] = head[name]
        # The tip: on the distal bone's axis, as far as its skin reaches (vertices it moves
        # with at least half their weight).
        distal = names[2]
        moved = bone_weights[:, ids[distal]] / np.maximum(bone_weights.sum(1), 1e-9) >= 0.5
        reach = ((positions[moved] - head[distal]) @ along[distal]).max()
        joint[J[finger + "-tip"]] = head[distal] + reach * along[distal]

    # --- the palm's frame: along from the wrist to the middle MCP, back = the palm's normal ---
    wrist = joint[J["wrist"]]
    palm_along = unit(joint[J["middle-finger-phalanx-proximal"]] - wrist)
    knuckles = joint[J["index-finger-phalanx-proximal"]] - joint[J["pinky-finger-phalanx-proximal"]]
    palm_back = unit(np.cross(knuckles, palm_along))
    if palm_back @ back["metacarpals"] < 0:
        palm_back = -palm_back

    # --- the dorsal (+y) direction of every joint's frame ---
    dorsal = np.zeros((25, 3))
    dorsal[J["wrist"]] = palm_back
    for finger, n in FINGERS.items():
        first = J[finger + "-metacarpal"]
        if finger == "thumb":
            # LibHand's thumb metacarpal bone is rolled 90° from its phalanges (its +z is the
            # palm's back); use the proximal phalanx's nail side, as WebXR does.
            dorsal[first] = back["finger5joint2"]
            dorsal[first + 1] = back["finger5joint2"]
            dorsal[first + 2] = back["finger5joint3"]
            dorsal[first + 3] = back["finger5joint3"]
        else:
            dorsal[first] = palm_back
            for k in (1, 2, 3):
                dorsal[first + k] = back["finger%djoint%d" % (n, k)]
            dorsal[first + 4] = back["finger%djoint3" % n]

    def next_joint(j):
        if j == J["wrist"]:
            return J["middle-finger-phalanx-proximal"]
        return j + 1

    is_tip = [name.endswith("-tip") for name in JOINT_NAMES]
    frames = np.zeros((25, 3, 3))
    for j in range(25):
        a = unit(joint[j] - joint[j - 1]) if is_tip[j] else unit(joint[next_joint(j)] - joint[j])
        z = -a
        y = dorsal[j] - (dorsal[j] @ a) * a
        if np.linalg.norm(y) < 0.3:
            sys.exit("joint %s: its back direction runs along its bone" % JOINT_NAMES[j])
        y = unit(y)
        frames[j] = np.column_stack([np.cross(y, z), y, z])

    # --- the output frame: the wrist at the origin with WebXR's wrist frame, metres ---
    turn = WEBXR_WRIST_FRAME @ frames[J["wrist"]].T
    scale = args.metres_per_unit

    def to_out(p):
        return (turn @ (np.asarray(p) - wrist).T).T * scale

    # --- skin weights per WebXR joint: the four largest, renormalised ---
    mapping = np.zeros((bone_weights.shape[1], 25))
    for name, i in ids.items():
        mapping[i, J[BONE_TO_JOINT[name]]] = 1.0
    joint_weights = bone_weights @ mapping
    if not (joint_weights.sum(1) > 0).all():
        sys.exit("a vertex has no weight")

    # --- the forearm: drop every triangle reaching farther than forearm_mm past the wrist ---
    proximal = -along["carpals"]  # carpals runs from the forearm to the wrist
    depth_mm = (positions - wrist) @ proximal * scale * 1000.0
    faces = submeshes["skin"]
    keep = depth_mm[faces].max(1) <= args.forearm_mm
    faces = faces[keep]
    used = np.unique(faces)
    remap = -np.ones(len(positions), int)
    remap[used] = np.arange(len(used))
    faces = remap[faces]

    p_out = to_out(positions[used]).astype(np.float32)
    n_out = (turn @ normals[used].T).T
    n_out = (n_out / np.linalg.norm(n_out, axis=1, keepdims=True)).astype(np.float32)
    w = joint_weights[used]
    top = np.argsort(-w, axis=1)[:, :4]
    top_w = np.take_along_axis(w, top, axis=1)
    top_w /= top_w.sum(1, keepdims=True)
    top = np.where(top_w > 0, top, 0)
    j_out = top.astype(np.uint8)
    w_out = top_w.astype(np.float32)

    joint_out = to_out(joint)
    frame_out = np.einsum("ij,njk->nik", turn, frames)
    write_glb(args.out_glb, p_out, n_out, j_out, w_out, faces, joint_out, frame_out)

    # --- what came out, for the README ---
    written = np.zeros((len(used), 25))
    for c in range(4):
        np.add.at(written, (np.arange(len(used)), j_out[:, c]), w_out[:, c])
    dominant = written.argmax(1)
    # The loader's part labels (src/sim/mesh_hand.cc): the joint with the largest weight summed
    # over a triangle's vertices; wrist and finger metacarpals are palm, thumb-metacarpal thumb.
    part = ["palm"] + ["thumb"] * 4 + [
        p for f in ("index", "middle", "ring", "little") for p in ["palm"] + [f] * 4]
    tri_joint = written[faces].sum(1).argmax(1)
    shares = {}
    for j in tri_joint:
        shares[part[j]] = shares.get(part[j], 0) + 1
    lengths_mm = {
        "hand (wrist to middle tip, along the bones)": 1000 * sum(
            np.linalg.norm(joint_out[b] - joint_out[a]) for a, b in
            [(0, 11), (11, 12), (12, 13), (13, 14)]),
        "palm (wrist to middle MCP)": 1000 * np.linalg.norm(joint_out[11] - joint_out[0]),
        "MCP breadth (index to little)": 1000 * np.linalg.norm(joint_out[6] - joint_out[21]),
    }
    print("%s: %d vertices, %d triangles (of %d and %d), dropped %d forearm triangles" % (
        args.out_glb, len(used), len(faces), len(positions), len(submeshes["skin"]),
        int((~keep).sum())))
    for k, v in lengths_mm.items():
        print("  %s: %.1f mm" % (k, v))
    print("  triangles per part label: " + ", ".join(
        "%s %d" % (k, shares.get(k, 0))
        for k in ("palm", "thumb", "index", "middle", "ring", "little")))
    print("  of them dominated by thumb-metacarpal (the thenar eminence, label thumb): %d" %
          int((tri_joint == J["thumb-metacarpal"]).sum()))
    for j in range(25):
        print("  %-36s %s mm, vertices dominated: %d" % (
            JOINT_NAMES[j], np.round(joint_out[j] * 1000, 1), int((dominant == j).sum())))


def quaternion(r):
    """Unit quaternion (x, y, z, w) of a rotation matrix."""
    m = r
    t = np.trace(m)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    q = np.array(q)
    return q / np.linalg.norm(q)


def parent_of(j):
    if j == 0:
        return -1
    name = JOINT_NAMES[j]
    return 0 if name.endswith("-metacarpal") else j - 1


def write_glb(path, positions, normals, joints, weights, faces, joint_pos, joint_frames):
    n = len(positions)
    index_type, index_fmt = (5123, np.uint16) if n < 65536 else (5125, np.uint32)
    globals_ = []
    for j in range(25):
        m = np.eye(4)
        m[:3, :3] = joint_frames[j]
        m[:3, 3] = joint_pos[j]
        globals_.append(m)
    inverse_bind = np.array([np.linalg.inv(m) for m in globals_], np.float32)

    blobs, views, accessors = [], [], []
    offset = 0

    def add(array, target, component, kind, extra=None):
        nonlocal offset
        data = np.ascontiguousarray(array).tobytes()
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(data)})
        if target:
            views[-1]["target"] = target
        blobs.append(data + b"\0" * (-len(data) % 4))
        offset += len(data) + (-len(data) % 4)
        accessor = {"bufferView": len(views) - 1, "componentType": component,
                    "count": int(len(array)), "type": kind}
        accessor.update(extra or {})
        accessors.append(accessor)
        return len(accessors) - 1

    a_pos = add(positions, 34962, 5126, "VEC3",
                {"min": positions.min(0).tolist(), "max": positions.max(0).tolist()})
    a_nrm = add(normals, 34962, 5126, "VEC3")
    a_jnt = add(joints, 34962, 5121, "VEC4")
    a_wgt = add(weights, 34962, 5126, "VEC4")
    a_idx = add(faces.astype(index_fmt).reshape(-1), 34963, index_type, "SCALAR")
    # Column-major 4×4 matrices, as glTF stores them.
    a_ibm = add(np.transpose(inverse_bind, (0, 2, 1)).reshape(-1, 16), None, 5126, "MAT4")

    nodes = []
    for j in range(25):
        p = parent_of(j)
        local = globals_[j] if p < 0 else np.linalg.inv(globals_[p]) @ globals_[j]
        node = {"name": JOINT_NAMES[j],
                "rotation": [float(v) for v in quaternion(local[:3, :3])],
                "translation": [float(v) for v in local[:3, 3]]}
        children = [k for k in range(25) if parent_of(k) == j]
        if children:
            node["children"] = children
        nodes.append(node)
    nodes.append({"name": "libhand-right", "mesh": 0, "skin": 0})
    gltf = {
        "asset": {"version": "2.0", "generator": "hotrack scripts/convert-libhand.py",
                  "copyright": "LibHand hand model, CC-BY 3.0 Unported (see LICENSE.txt)"},
        "scene": 0,
        "scenes": [{"name": "Scene", "nodes": [0, 25]}],
        "nodes": nodes,
        "meshes": [{"name": "libhand-right", "primitives": [{
            "attributes": {"POSITION": a_pos, "NORMAL": a_nrm, "JOINTS_0": a_jnt,
                           "WEIGHTS_0": a_wgt},
            "indices": a_idx, "mode": 4}]}],
        "skins": [{"name": "libhand-right", "inverseBindMatrices": a_ibm,
                   "joints": list(range(25)), "skeleton": 0}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": offset}],
    }
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary = b"".join(blobs)
    total = 12 + 8 + len(text) + 8 + len(binary)
    with open(path, "wb") as out:
        out.write(struct.pack("<III", 0x46546C67, 2, total))
        out.write(struct.pack("<II", len(text), 0x4E4F534A))
        out.write(text)
        out.write(struct.pack("<II", len(binary), 0x004E4942))
        out.write(binary)


if __name__ == "__main__":
    main()
