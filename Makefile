# Two commands a newcomer needs: `make demo` (the main job) and `make test` (the tests).
# Each creates .venv and installs what it needs on a fresh machine.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: demo test venv bench experiments clean

venv: $(STAMP)

# torch==2.13.0 first: it comes as a CPU build from local disk; a bare `torch`
# requirement with nothing installed would pull a multi-GB CUDA build.
$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check torch==2.13.0
	$(PY) -m pip install -q --disable-pip-version-check -e '.[all,test]'
	touch $(STAMP)

test: $(STAMP)
	$(PY) -m pytest

demo: $(STAMP)
	$(VENV)/bin/intent demo --out demo_out

bench: $(STAMP)
	$(VENV)/bin/intent bench

experiments: $(STAMP)
	$(VENV)/bin/intent experiment all --out results/experiments

clean:
	rm -rf $(VENV) demo_out build *.egg-info
