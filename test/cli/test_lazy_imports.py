"""Start-up loads only what a command needs: `--help` no numba, toppra or matplotlib; a trajectory no toppra, scipy or pyplot."""

import json
import subprocess
import sys

HEAVY = ("numba", "toppra", "matplotlib", "matplotlib.pyplot", "scipy.optimize", "scipy.interpolate", "scipy.spatial", "mujoco", "rclpy")


def loaded_after(code: str) -> set[str]:
    """The heavy modules a fresh interpreter holds after running ``code``."""
    probe = f"import sys, json\n{code}\nprint(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, check=True).stdout
    return set(json.loads(out.strip().splitlines()[-1]))


def test_help_loads_no_heavy_module():
    code = "from pushgrasp_ros.cli.main import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass"
    assert loaded_after(code) == set()
    code = "from pushgrasp_ros.cli.main import main\ntry:\n    main(['bench', '--help'])\nexcept SystemExit:\n    pass"
    assert loaded_after(code) == set()


def test_a_trajectory_and_the_hands_pusher_parts_load_neither_toppra_nor_scipy():
    """The approach's time parameterisation is our own TOPP-RA (toppra imported scipy.interpolate,
    0.4 s of a plan's start-up) and the toppling check's outlines our own hull (scipy.spatial, 0.3 s)."""
    code = (
        "import numpy as np\nfrom pushgrasp_ros.robot.trajectory import parameterize_joint_path\n"
        "t, q, qd = parameterize_joint_path(np.array([[0.0] * 7, [0.5] * 7]), np.ones(7), np.ones(7))\nassert t[-1] > 0.5\n"
        "from pushgrasp_ros.robot.model import RobotModel\nassert RobotModel().pusher_parts(0.22)"
    )
    assert loaded_after(code) == set()
