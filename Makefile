# Set-up and the two main jobs.  `make demo` and `make test` create (or reuse)
# the local virtual environment .venv with the pinned dependencies.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
OUT ?= out
export PUSHGRASP_CACHE_DIR ?= $(CURDIR)/.cache/pushgrasp

.PHONY: demo test venv lint bench clean

$(STAMP): requirements.lock setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -r requirements.lock
	$(BIN)/python -m pip install -q --no-deps -e .
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/pushgrasp plan --scene config/scenes/default.yaml --png $(OUT)/plan.png --json $(OUT)/plan.json
	$(BIN)/pushgrasp capture-region --object bottle --aperture 0.20 --png $(OUT)/capture_bottle.png --json $(OUT)/capture_bottle.json

test: $(STAMP)
	$(BIN)/ruff check pushgrasp_ros test
	$(BIN)/python -m pytest -q test

bench: $(STAMP)
	$(BIN)/pushgrasp bench mechanics
	$(BIN)/pushgrasp bench robot
	$(BIN)/pushgrasp bench table1 --out $(OUT)/table1

clean:
	rm -rf $(OUT) .cache .pytest_cache
