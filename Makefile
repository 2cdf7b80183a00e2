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

.PHONY: demo test venv lint bench clean browser vamp

MSGS := $(VENV)/.pushgrasp_msgs
MSG_SRC := $(wildcard pushgrasp_msgs_py/msg/*.msg pushgrasp_msgs_py/srv/*.srv pushgrasp_msgs_py/action/*.action) pushgrasp_msgs_py/CMakeLists.txt pushgrasp_msgs_py/package.xml

$(STAMP): requirements.lock setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -r requirements.lock
	$(BIN)/python -m pip install -q --no-deps -e .
	touch $(STAMP)

# The ROS interface packages, each built by rosidl with plain cmake into the venv (a ROS prefix):
# $(call build_interfaces,<source dir>,<package>,<python import that checks it>).
define build_interfaces
	rm -rf build/$(2) && mkdir -p build
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake -S $(1) -B build/$(2) -DCMAKE_PREFIX_PATH=$(CURDIR)/$(VENV) \
	  -DCMAKE_INSTALL_PREFIX=$(CURDIR)/$(VENV) -DPython3_EXECUTABLE=$(CURDIR)/$(BIN)/python -DBUILD_TESTING=OFF > build/$(2).log 2>&1 \
	  || (cat build/$(2).log; false)
	AMENT_PREFIX_PATH=$(CURDIR)/$(VENV) cmake --build build/$(2) -j2 >> build/$(2).log 2>&1 || (tail -50 build/$(2).log; false)
	cmake --install build/$(2) >> build/$(2).log 2>&1
	$(BIN)/python -c "$(3)"
	touch $@
endef

# $(call system_interfaces,<VARIABLE>,<package>,<python import>): a ROS install's package instead of ours.
define system_interfaces
	@$(BIN)/python -c "$(3)" || \
	  { echo "$(1)=system: no $(2) on this Python's path; source a ROS 2 install that has it, or leave $(1) unset"; false; }
	touch $@
endef

$(MSGS): $(STAMP) $(MSG_SRC)
	$(call build_interfaces,pushgrasp_msgs_py,pushgrasp_msgs,from pushgrasp_msgs.srv import PlanPushGrasp; from pushgrasp_msgs.action import PlanPushGrasp)

# vision_msgs 4.1.1's interfaces (vision_msgs_py/): no wheel of them is on the index.  With a ROS 2
# install that has vision_msgs sourced, `make VISION_MSGS=system` builds none.
VISION_MSGS ?= own
VISION := $(VENV)/.vision_msgs-$(VISION_MSGS)
VISION_SRC := $(wildcard vision_msgs_py/msg/*.msg) vision_msgs_py/CMakeLists.txt vision_msgs_py/package.xml
VISION_CHECK := from vision_msgs.msg import Detection3DArray

$(VENV)/.vision_msgs-own: $(STAMP) $(VISION_SRC)
	$(call build_interfaces,vision_msgs_py,vision_msgs,$(VISION_CHECK))

$(VENV)/.vision_msgs-system: $(STAMP)
	$(call system_interfaces,VISION_MSGS,vision_msgs,$(VISION_CHECK))

# control_msgs' FollowJointTrajectory (control_msgs_py/), the same way; `make CONTROL_MSGS=system` builds none.
CONTROL_MSGS ?= own
CONTROL := $(VENV)/.control_msgs-$(CONTROL_MSGS)
CONTROL_SRC := $(wildcard control_msgs_py/msg/*.msg control_msgs_py/action/*.action) control_msgs_py/CMakeLists.txt control_msgs_py/package.xml
CONTROL_CHECK := from control_msgs.action import FollowJointTrajectory

$(VENV)/.control_msgs-own: $(STAMP) $(CONTROL_SRC)
	$(call build_interfaces,control_msgs_py,control_msgs,$(CONTROL_CHECK))

$(VENV)/.control_msgs-system: $(STAMP)
	$(call system_interfaces,CONTROL_MSGS,control_msgs,$(CONTROL_CHECK))

INTERFACES := $(MSGS) $(VISION) $(CONTROL)

# The numba kernels (IK, push integrator, TOPP-RA passes, candidate search) compiled ahead of time beside their sources
# (pushgrasp_ros/compiled.py, about 50 s): a plan then loads no numba.  Without a C compiler the
# JIT kernels run instead (a slower start, the same plans), and the next make tries again.
AOT := $(VENV)/.aot
AOT_SRC := pushgrasp_ros/compiled.py pushgrasp_ros/robot/ik_kernel.py pushgrasp_ros/mechanics/kernel.py pushgrasp_ros/robot/topp_kernel.py pushgrasp_ros/capture/lookup_kernel.py pushgrasp_ros/planning/search_kernel.py
$(AOT): $(STAMP) $(AOT_SRC)
	@$(BIN)/python -m pushgrasp_ros.compiled && touch $@ || echo "(the JIT kernels run instead: a slower start, the same plans)"

# VAMP (vamp-planner 0.6.4, the Panda's module): an sdist whose CMake build fetches from GitHub;
# third_party/vamp/build.py builds it offline from the copies kept there (about a minute).  It is
# optional: `bench robot --robot panda` compares it (MISSED without it) and `approach.planner:
# vamp` uses it.  A failed build says why and the set-up goes on; the next make tries again.
VAMP := $(VENV)/.vamp
VAMP_SRC := third_party/vamp/build.py third_party/vamp/CPM.cmake
$(VAMP): $(STAMP) $(VAMP_SRC)
	@$(BIN)/python third_party/vamp/build.py && touch $@ || echo "(VAMP not built: bench robot --robot panda will say MISSED; the approach stays OMPL's)"

vamp: $(VAMP)

SETUP := $(STAMP) $(INTERFACES) $(AOT) $(VAMP)

venv: $(SETUP)

# A real browser for the 3-D view's test (test/cli/test_view.py): Debian's chromium, installed
# when it is missing and we may (root); otherwise the test says how.
browser:
	@command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || \
	  { if [ "$$(id -u)" = 0 ]; then echo "installing chromium (apt-get, about 30 s)"; \
	      mkdir -p build; (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) > build/apt-chromium.log 2>&1 \
	      || { tail -20 build/apt-chromium.log; false; }; \
	    else echo "chromium is missing: sudo apt-get install chromium (the 3-D view's test needs it)"; fi; }

demo: $(SETUP)
	$(BIN)/pushgrasp demo --scene config/scenes/default.yaml --out $(OUT)

test: $(SETUP) browser
	$(BIN)/ruff check pushgrasp_ros test
	$(BIN)/python -m pytest -q test

# Every benchmark runs, then `make bench` fails (exit 1) naming each one that missed a target or failed.
BENCHES := "mechanics" "robot" "robot --robot panda" "table1 --out $(OUT)/table1" "service" "startup" "execution --3d --scenes-per-cell 4 --trials 40 --out $(OUT)/execution3d"
bench: $(SETUP)
	@failed=""; for b in $(BENCHES); do \
	  echo "== pushgrasp bench $$b"; $(BIN)/pushgrasp bench $$b || failed="$$failed\n  pushgrasp bench $$b"; \
	done; \
	if [ -n "$$failed" ]; then printf "make bench: these missed a target or failed:$$failed\n"; exit 1; fi; \
	echo "make bench: every target met"

clean:
	rm -rf $(OUT) .cache .pytest_cache
