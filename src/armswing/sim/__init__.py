"""The humanoid, its world and the Gymnasium environment (nothing here knows about learning)."""

import os

# Offscreen rendering on machines without a display: MuJoCo picks its GL backend from MUJOCO_GL when
# its rendering module is first imported, so the default must be set before that (EGL from Debian's
# libegl1 + libegl-mesa0 + libgl1-mesa-dri; set MUJOCO_GL=osmesa to use libosmesa6 instead).
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")
