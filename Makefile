# DualMotion: `make run` starts the app, `make test` runs every test.
# Both set up whatever is missing first (virtualenv, Python packages,
# front-end packages, the compiled search engine, Chromium for the browser
# tests), quietly when done.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
WEB    := src/dualmotion/web
STAMP  := $(VENV)/.installed
NODE_STAMP := $(WEB)/node_modules/.installed

.PHONY: setup run test bench test-compat chromium blender clean

# The search engine compiled once per version of its kernels' source, with a progress bar,
# so that no first stroke waits for it (src/dualmotion/server/warm_up.py); a quick check after.
WARMED := $(BIN)/python -c 'import sys, dualmotion.kernel_cache as k; sys.exit(not k.warmed())'

setup: $(STAMP) $(NODE_STAMP)
	@$(WARMED) || $(BIN)/python -m dualmotion.server.warm_up

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	@echo "Installing Python packages into $(VENV) ..."
	@$(BIN)/python -m pip install -q --disable-pip-version-check -e '.[test]'
	@touch $@

$(NODE_STAMP): $(WEB)/package.json $(WEB)/package-lock.json
	@echo "Installing front-end packages ..."
	@cd $(WEB) && npm ci --silent --no-audit --no-fund
	@touch $@

chromium:
	@command -v chromium >/dev/null || { echo "Installing Debian's chromium ..."; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }

# Its glTF importer needs Debian's NumPy.
blender:
	@{ command -v blender && dpkg -s python3-numpy; } >/dev/null 2>&1 || { echo "Installing Debian's blender ..."; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq blender python3-numpy >/dev/null; }

run: setup
	$(BIN)/dualmotion serve

test: setup chromium
	$(BIN)/python -m pytest -q

bench: setup
	$(BIN)/python -m benchmarks $(BENCH)

test-compat: setup blender
	$(BIN)/python -m pytest -q -m compat

clean:
	rm -rf $(VENV) $(WEB)/node_modules
