# Set-up and the two main jobs.  `make demo` and `make test` create (or reuse)
# the local virtual environment .venv with the pinned dependencies.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
OUT ?= out
# ROS discovery on this host only for the demo, the tests and the benchmarks, unless the caller sets it.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
# Capture regions: one cache for make targets and direct calls alike ($PUSHGRASP_CACHE_DIR,
# else ~/.cache/pushgrasp), so `pushgrasp plan` after `make demo` reuses what the demo computed.

.PHONY: demo test venv lint bench clean browser

MSGS := $(VENV)/.pushgrasp_msgs
MSG_SRC := $(wildcard pushgrasp_msgs_py/msg/*.msg pushgrasp_msgs_py/srv/*.srv pushgrasp_msgs_py/action/*.action) pushgrasp_msgs_py/CMakeLists.txt pushgrasp_msgs_py/package.xml

$(STAMP): requirements.lock setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -r requirements.lock
	$(BIN)/python -m pip install -q --no-deps -e .
	touch $(STAMP)

# The ROS interface package, built by rosidl with plain cmake into the venv (a ROS prefix).
$(MSGS): $(STAMP) $(MSG_SRC)
	rm -rf build/pushgrasp_msgs && mkdir -p build
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake -S pushgrasp_msgs_py -B build/pushgrasp_msgs -DCMAKE_PREFIX_PATH=$(CURDIR)/$(VENV) \
	  -DCMAKE_INSTALL_PREFIX=$(CURDIR)/$(VENV) -DPython3_EXECUTABLE=$(CURDIR)/$(BIN)/python -DBUILD_TESTING=OFF > build/pushgrasp_msgs.log 2>&1 \
	  || (cat build/pushgrasp_msgs.log; false)
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake --build build/pushgrasp_msgs -j2 >> build/pushgrasp_msgs.log 2>&1 || (tail -50 build/pushgrasp_msgs.log; false)
	cmake --install build/pushgrasp_msgs >> build/pushgrasp_msgs.log 2>&1
	$(BIN)/python -c "from pushgrasp_msgs.srv import PlanPushGrasp; from pushgrasp_msgs.action import PlanPushGrasp"
	touch $(MSGS)

# vision_msgs 4.1.1's interfaces (vision_msgs_py/), built the same way: no wheel of them is on the
# index.  With a ROS 2 install that has vision_msgs sourced, `make VISION_MSGS=system` builds none.
VISION_MSGS ?= own
VISION := $(VENV)/.vision_msgs-$(VISION_MSGS)
VISION_SRC := $(wildcard vision_msgs_py/msg/*.msg) vision_msgs_py/CMakeLists.txt vision_msgs_py/package.xml

$(VENV)/.vision_msgs-own: $(STAMP) $(VISION_SRC)
	rm -rf build/vision_msgs && mkdir -p build
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake -S vision_msgs_py -B build/vision_msgs -DCMAKE_PREFIX_PATH=$(CURDIR)/$(VENV) \
	  -DCMAKE_INSTALL_PREFIX=$(CURDIR)/$(VENV) -DPython3_EXECUTABLE=$(CURDIR)/$(BIN)/python -DBUILD_TESTING=OFF > build/vision_msgs.log 2>&1 \
	  || (cat build/vision_msgs.log; false)
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake --build build/vision_msgs -j2 >> build/vision_msgs.log 2>&1 || (tail -50 build/vision_msgs.log; false)
	cmake --install build/vision_msgs >> build/vision_msgs.log 2>&1
	$(BIN)/python -c "from vision_msgs.msg import Detection3DArray"
	touch $@

$(VENV)/.vision_msgs-system: $(STAMP)
	@$(BIN)/python -c "from vision_msgs.msg import Detection3DArray" || \
	  { echo "VISION_MSGS=system: no vision_msgs on this Python's path; source a ROS 2 install that has it, or leave VISION_MSGS unset"; false; }
	touch $@

# control_msgs' FollowJointTrajectory (control_msgs_py/), the same way; `make CONTROL_MSGS=system` builds none.
CONTROL_MSGS ?= own
CONTROL := $(VENV)/.control_msgs-$(CONTROL_MSGS)
CONTROL_SRC := $(wildcard control_msgs_py/msg/*.msg control_msgs_py/action/*.action) control_msgs_py/CMakeLists.txt control_msgs_py/package.xml

$(VENV)/.control_msgs-own: $(STAMP) $(CONTROL_SRC)
	rm -rf build/control_msgs && mkdir -p build
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake -S control_msgs_py -B build/control_msgs -DCMAKE_PREFIX_PATH=$(CURDIR)/$(VENV) \
	  -DCMAKE_INSTALL_PREFIX=$(CURDIR)/$(VENV) -DPython3_EXECUTABLE=$(CURDIR)/$(BIN)/python -DBUILD_TESTING=OFF > build/control_msgs.log 2>&1 \
	  || (cat build/control_msgs.log; false)
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake --build build/control_msgs -j2 >> build/control_msgs.log 2>&1 || (tail -50 build/control_msgs.log; false)
	cmake --install build/control_msgs >> build/control_msgs.log 2>&1
	$(BIN)/python -c "from control_msgs.action import FollowJointTrajectory"
	touch $@

$(VENV)/.control_msgs-system: $(STAMP)
	@$(BIN)/python -c "from control_msgs.action import FollowJointTrajectory" || \
	  { echo "CONTROL_MSGS=system: no control_msgs on this Python's path; source a ROS 2 install that has it, or leave CONTROL_MSGS unset"; false; }
	touch $@

INTERFACES := $(MSGS) $(VISION) $(CONTROL)

venv: $(STAMP) $(INTERFACES)

# A real browser for the 3-D view's test (test/cli/test_view.py): Debian's chromium, installed
# when it is missing and we may (root); otherwise the test says how.
browser:
	@command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || \
	  { if [ "$$(id -u)" = 0 ]; then echo "installing chromium (apt-get, about 30 s)"; \
	      mkdir -p build; (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) > build/apt-chromium.log 2>&1 \
	      || { tail -20 build/apt-chromium.log; false; }; \
	    else echo "chromium is missing: sudo apt-get install chromium (the 3-D view's test needs it)"; fi; }

demo: $(STAMP) $(INTERFACES)
	$(BIN)/pushgrasp demo --scene config/scenes/default.yaml --out $(OUT)

test: $(STAMP) $(INTERFACES) browser
	$(BIN)/ruff check pushgrasp_ros test
	$(BIN)/python -m pytest -q test

bench: $(STAMP) $(INTERFACES)
	$(BIN)/pushgrasp bench mechanics
	$(BIN)/pushgrasp bench robot
	$(BIN)/pushgrasp bench table1 --out $(OUT)/table1
	$(BIN)/pushgrasp bench service
	$(BIN)/pushgrasp bench startup
	$(BIN)/pushgrasp bench execution --3d --scenes-per-cell 4 --trials 40 --out $(OUT)/execution3d

clean:
	rm -rf $(OUT) .cache .pytest_cache
