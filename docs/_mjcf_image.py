"""The picture of the MJCF page: the SO-100 arm of example-robot-data converted with
``urdfkit.mjcf`` and drawn by MuJoCo itself.

MuJoCo's offscreen renderer is used when an OpenGL context can be had without a display
(EGL); otherwise the MuJoCo body positions after ``mj_kinematics`` are drawn with
matplotlib as a skeleton, so the docs build never needs a GPU.
``python docs/_mjcf_image.py OUT.png`` writes the image.
"""

from __future__ import annotations

import importlib.metadata
import io
import os
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Any

#: The configuration drawn, in the arm's joint order (rad).
Q = [0.3, -0.8, 0.9, 0.6, 0.2, 0.4]


def _so100() -> Path:
    for f in importlib.metadata.distribution("example-robot-data").files or []:
        if str(f).endswith("/so100.urdf"):
            return Path(str(f.locate()))
    raise FileNotFoundError("example-robot-data does not ship so100.urdf")


def _skybox(xml: str) -> str:
    light = ('<worldbody><light pos="0.3 -0.3 1" dir="-0.3 0.3 -1" directional="true"/>')
    sky = ('<asset><texture type="skybox" builtin="gradient" rgb1="1 1 1" '
           'rgb2="0.75 0.8 0.88" width="32" height="32"/></asset></mujoco>')
    return xml.replace("<worldbody>", light, 1).replace("</mujoco>", sky)


def render() -> bytes:
    """The PNG bytes of the picture."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    import mujoco
    import numpy as np

    import urdfkit
    from urdfkit import mjcf

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", urdfkit.URDFWarning)
        robot = urdfkit.load(_so100())
    with tempfile.TemporaryDirectory() as tmp:
        res = mjcf.convert(robot, meshdir=tmp)
        model = mujoco.MjModel.from_xml_string(_skybox(res.xml))
    data = mujoco.MjData(model)
    data.qpos[:] = mjcf.qpos(model, res, robot, np.array([Q]))[0]
    mujoco.mj_forward(model, data)
    try:
        image = _offscreen(mujoco, model, data)
    except Exception:  # no OpenGL context here: draw the bodies instead
        return _skeleton(model, data)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    plt.imsave(buf, image, format="png")
    return buf.getvalue()


def _offscreen(mujoco: Any, model: Any, data: Any) -> Any:
    renderer = mujoco.Renderer(model, 480, 640)
    cam = mujoco.MjvCamera()
    cam.lookat[:] = data.xpos[1:].mean(axis=0)
    cam.distance, cam.azimuth, cam.elevation = 0.6, 120.0, -25.0
    opt = mujoco.MjvOption()
    opt.geomgroup[:] = [0, 0, 1, 0, 0, 0]  # the visual geometry only
    renderer.update_scene(data, camera=cam, scene_option=opt)
    image = renderer.render()
    renderer.close()
    return image


def _skeleton(model: Any, data: Any) -> bytes:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 4.5))
    ax = fig.add_subplot(projection="3d")
    for b in range(1, model.nbody):
        p, c = data.xpos[model.body_parentid[b]], data.xpos[b]
        ax.plot(*zip(p, c, strict=True), color="0.3")
        ax.scatter(*c, color="tab:orange", s=12)
    ax.set_title("SO-100 as MJCF: MuJoCo body positions")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


if __name__ == "__main__":
    Path(sys.argv[1]).write_bytes(render())
