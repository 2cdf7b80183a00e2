from __future__ import annotations

import math
import os

import pytest

from pushgrasp_ros.capture.compute import compute_capture_region
from pushgrasp_ros.capture.region import GridOptions
from pushgrasp_ros.objects import parse_object_spec

# Every node the tests start, and every client, finds its peers on this host only (unless told otherwise).
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


# Every line simulated (``mirror=False``): the regions' symmetry tests check the mechanics that
# mirroring half of a region's lines relies on.
@pytest.fixture(scope="session")
def bottle_region():
    return compute_capture_region(parse_object_spec("bottle"), 0.20, workers=1, mirror=False)


@pytest.fixture(scope="session")
def coarse_box_region():
    grid = GridOptions(dy=0.008, dtheta=math.radians(15.0))
    return compute_capture_region(parse_object_spec("box"), 0.20, grid=grid, workers=2, mirror=False)
