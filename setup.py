"""pushgrasp: push-grasp planning for a Barrett WAM + BarrettHand or a Franka Panda (ament_python)."""

from glob import glob

from setuptools import find_packages, setup

package_name = "pushgrasp_ros"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(include=["pushgrasp_ros", "pushgrasp_ros.*"]),
    # The kernels compiled ahead of time where `make venv` (python -m pushgrasp_ros.compiled) built
    # them in this tree; without them the installed package runs numba's JIT kernels.
    package_data={"pushgrasp_ros": ["robot/_*_aot_*.so", "mechanics/_*_aot_*.so", "capture/_*_aot_*.so", "planning/_*_aot_*.so"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/config/scenes", glob("config/scenes/*.yaml")),
        ("share/" + package_name + "/config/robots", glob("config/robots/*.yaml")),
        ("share/" + package_name + "/urdf", glob("urdf/*.urdf")),
        ("share/" + package_name + "/launch", glob("launch/*.launch.xml")),
    ],
    python_requires=">=3.11",
    install_requires=["numpy", "scipy", "matplotlib", "tqdm", "pyyaml"],
    zip_safe=True,
    maintainer="pushgrasp developers",
    maintainer_email="pushgrasp@example.com",
    description="Push-grasp planning under pose uncertainty (Dogar & Srinivasa, IROS 2010).",
    license="BSD-3-Clause",
    entry_points={"console_scripts": ["pushgrasp = pushgrasp_ros.cli.main:main", "pushgrasp_node = pushgrasp_ros.ros.node:main"]},
)
