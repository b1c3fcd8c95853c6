"""pyrender on the bundled bunny, for scripts/peers.sh: one offscreen render written to a
PNG (the process's own start to the PNG, as `blinn-phong render` is timed from outside),
then FRAMES more renders timed one by one (render() with its readback, as a frame of
`blinn-phong bench`). Prints `per_frame_ms MEDIAN`.

Usage: PYOPENGL_PLATFORM=egl python peers_pyrender.py OBJ WIDTH HEIGHT FRAMES OUT.png
"""
import os
import sys
import time

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

import numpy as np  # noqa: E402
import pyrender  # noqa: E402
import trimesh  # noqa: E402
from PIL import Image  # noqa: E402

obj, w, h, frames, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
mesh = trimesh.load(obj, force="mesh")
scene = pyrender.Scene(bg_color=[0.1, 0.1, 0.12, 1.0], ambient_light=[0.2, 0.2, 0.2])
scene.add(pyrender.Mesh.from_trimesh(mesh, smooth=True))
centre = mesh.bounding_box.centroid
radius = float(np.linalg.norm(mesh.extents))
pose = np.eye(4)
pose[:3, 3] = centre + np.array([0.0, 0.0, 1.5 * radius])
scene.add(pyrender.PerspectiveCamera(yfov=np.radians(45.0), aspectRatio=w / h), pose=pose)
scene.add(pyrender.PointLight(color=np.ones(3), intensity=3.0 * radius * radius), pose=pose)
renderer = pyrender.OffscreenRenderer(w, h)
color, _ = renderer.render(scene)
Image.fromarray(color).save(out)
times = []
for _ in range(frames):
    start = time.perf_counter()
    renderer.render(scene)
    times.append(time.perf_counter() - start)
times.sort()
if times:
    print(f"per_frame_ms {1e3 * times[len(times) // 2]:.2f}")
renderer.delete()
