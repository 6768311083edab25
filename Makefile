# Two commands a newcomer needs: `make demo` (the main job) and `make test` (the tests).
# Each creates .venv and installs what it needs on a fresh machine.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: demo test venv browser bench experiments clean

venv: $(STAMP)

# torch==2.13.0 first: it comes as a CPU build from local disk; a bare `torch`
# requirement with nothing installed would pull a multi-GB CUDA build.
$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check torch==2.13.0
	$(PY) -m pip install -q --disable-pip-version-check -e '.[all,test]'
	touch $(STAMP)

# The page's tests (tests/test_serve_*.py) drive the system's Chromium and speak with
# espeak-ng: Debian packages, installed here when missing (CI runs as root on a fresh machine;
# elsewhere through sudo). No browser is ever downloaded by a tool of its own.
SYSTEM_PACKAGES := chromium chromium-driver espeak-ng
browser:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ] || ! command -v espeak-ng >/dev/null; then \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO="sudo -n"; fi; \
	  echo "make browser: apt-get install $(SYSTEM_PACKAGES)"; \
	  $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(SYSTEM_PACKAGES) >/dev/null || \
	  echo "make browser: could not install them; as root: apt-get install -y $(SYSTEM_PACKAGES)" >&2; \
	fi

test: $(STAMP) browser
	$(PY) -m pytest

demo: $(STAMP)
	$(VENV)/bin/intent demo --out demo_out

bench: $(STAMP)
	$(VENV)/bin/intent bench

# The committed runs: seed 0 with replications 1000-1009, three more sets of ten and a
# hundred seeds (docs/experiments.md; about 9 minutes on two cores).
experiments: $(STAMP)
	$(VENV)/bin/intent experiment all --out results/experiments
	for s in 2000 3000 4000; do \
	  $(VENV)/bin/intent experiment replications --replication-seed $$s \
	    --out results/experiments/replications$$s || exit 1; \
	done
	$(VENV)/bin/intent experiment replications --replications 100 --replication-seed 5000 \
	  --out results/experiments/replications5000

clean:
	rm -rf $(VENV) demo_out build *.egg-info
