#!/usr/bin/env python3
"""Writes the wall meshes of maps/paper.yaml and the mesh/grid test data.

Run from the repository root; the outputs are committed, so builds do not need Python.
"""
import math
import struct
import zlib
from pathlib import Path


def box_triangles(cx, cy, length, width, yaw, z0, height):
    c, s = math.cos(yaw), math.sin(yaw)
    corners = []
    for z in (z0, z0 + height):
        for lx, ly in ((length / 2, width / 2), (-length / 2, width / 2), (-length / 2, -width / 2), (length / 2, -width / 2)):
            corners.append((cx + c * lx - s * ly, cy + s * lx + c * ly, z))
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    tris = []
    for a, b, c2, d in quads:
        tris.append((corners[a], corners[b], corners[c2]))
        tris.append((corners[a], corners[c2], corners[d]))
    return corners, tris


def write_stl(path, tris, name):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for t in tris:
            f.write("  facet normal 0 0 0\n    outer loop\n")
            for v in t:
                f.write(f"      vertex {v[0]:.6f} {v[1]:.6f} {v[2]:.6f}\n")
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


# The paper's Figure 2: four walls; wall 1 crosses the straight line from (10, 10) to (35, 35).
PAPER_WALLS = [
    ("paper_wall_1", 22.0, 22.0, 8.0, 0.4, math.radians(-20.0)),
    ("paper_wall_2", 12.0, 30.0, 10.0, 0.4, math.radians(90.0)),
    ("paper_wall_3", 30.0, 12.0, 10.0, 0.4, 0.0),
    ("paper_wall_4", 36.0, 24.0, 6.0, 0.4, 0.0),
]


def main():
    meshes = Path("meshes")
    meshes.mkdir(exist_ok=True)
    for name, cx, cy, length, width, yaw in PAPER_WALLS:
        _, tris = box_triangles(cx, cy, length, width, yaw, 0.0, 2.0)
        write_stl(meshes / f"{name}.stl", tris, name)

    data = Path("tests/data")
    data.mkdir(parents=True, exist_ok=True)
    # A 2 x 1 x 0.5 box centred at (1, 2) in OBJ and PLY.
    corners, _ = box_triangles(1.0, 2.0, 2.0, 1.0, 0.0, 0.0, 0.5)
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    with open(data / "box.obj", "w") as f:
        f.write("# 2 x 1 x 0.5 box centred at (1, 2)\n")
        for v in corners:
            f.write(f"v {v[0]} {v[1]} {v[2]}\n")
        for q in quads:
            f.write("f " + " ".join(str(i + 1) for i in q) + "\n")
    with open(data / "box.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n")
        f.write("element face 6\nproperty list uchar int vertex_indices\nend_header\n")
        for v in corners:
            f.write(f"{v[0]} {v[1]} {v[2]}\n")
        for q in quads:
            f.write("4 " + " ".join(str(i) for i in q) + "\n")
    with open(data / "empty.stl", "w") as f:
        f.write("solid empty\nendsolid empty\n")
    with open(data / "garbage.stl", "wb") as f:
        f.write(b"this is not a mesh at all\x00\x01\x02")
    # A flat (degenerate) mesh: all vertices on one vertical line.
    write_stl(data / "degenerate.stl", [((0, 0, 0), (0, 0, 1), (0, 0, 2))], "degenerate")

    # SketchUp-style COLLADA: inches, Z_UP, a unit cube instanced under two nested nodes.
    cube = [(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0), (-0.5, -0.5, 1), (0.5, -0.5, 1), (0.5, 0.5, 1), (-0.5, 0.5, 1)]
    idx = []
    for a, b, c2, d in quads:
        idx += [a, b, c2, a, c2, d]
    positions = " ".join(f"{c}" for v in cube for c in v)
    dae = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>SketchUp-style test exporter</authoring_tool></contributor>
    <unit meter="0.0254" name="inch"/>
    <up_axis>Z_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-pos">
          <float_array id="cube-pos-array" count="24">{positions}</float_array>
          <technique_common><accessor source="#cube-pos-array" count="8" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common>
        </source>
        <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
        <triangles count="12"><input semantic="VERTEX" source="#cube-vtx" offset="0"/>
          <p>{" ".join(str(i) for i in idx)}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="group" name="group">
        <matrix>1 0 0 100 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
        <node id="wall" name="wall">
          <matrix>40 0 0 0 0 20 0 50 0 0 10 0 0 0 0 1</matrix>
          <instance_geometry url="#cube"/>
        </node>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""
    (data / "nested_inches.dae").write_text(dae)

    # A ROS map_server map: 40 x 30 cells of 0.25 m, a wall row and a block; PGM and PNG.
    w, h = 40, 30
    pix = [[254] * w for _ in range(h)]
    for x in range(5, 35):
        pix[10][x] = 0          # row 10 from the top: a 30-cell wall
    for y in range(20, 25):
        for x in range(30, 34):
            pix[y][x] = 0       # a 4 x 5 block
    pix[2][2] = 205             # unknown stays free
    with open(data / "grid.pgm", "wb") as f:
        f.write(f"P5\n# test map\n{w} {h}\n255\n".encode())
        f.write(bytes(v for row in pix for v in row))
    raw = b"".join(b"\x00" + bytes(row) for row in pix)
    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    (data / "grid.png").write_bytes(png)
    for image in ("grid.pgm", "grid.png"):
        stem = image.replace(".", "_")
        (data / f"{stem}.yaml").write_text(
            f"image: {image}\nresolution: 0.25\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")


if __name__ == "__main__":
    main()
