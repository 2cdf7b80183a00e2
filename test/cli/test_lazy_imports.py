"""Start-up loads only what a command needs: `--help` no numba, toppra or matplotlib; a trajectory no pyplot."""

import json
import subprocess
import sys

HEAVY = ("numba", "toppra", "matplotlib", "matplotlib.pyplot", "scipy.optimize", "mujoco", "rclpy")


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


def test_a_trajectory_loads_toppra_without_pyplot_and_pyplot_still_imports_whole():
    code = (
        "import numpy as np\nfrom pushgrasp_ros.robot.trajectory import parameterize_joint_path\n"
        "t, q, qd = parameterize_joint_path(np.array([[0.0] * 7, [0.5] * 7]), np.ones(7), np.ones(7))\nassert t[-1] > 0.5"
    )
    got = loaded_after(code)
    assert "toppra" in got and not got & {"matplotlib", "matplotlib.pyplot"}, got
    code += "\nimport matplotlib.pyplot as plt\nassert callable(plt.figure) and plt.__name__ == 'matplotlib.pyplot' and hasattr(plt, 'subplots')"
    assert {"matplotlib", "matplotlib.pyplot"} <= loaded_after(code)
