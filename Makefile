# The two commands of the README:
#   make app   - create .venv, install musclelab with the app extras, start the Voila app
#   make test  - create .venv, install musclelab with the app and test extras, run every test
# and:
#   make html  - the offline HTML export of the notebooks, the model page and the API (site/)
#   make serve - the app for a class on this machine (musclelab serve; PORT, CLASS_SIZE, IP)
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
PORT   ?= 8866
# One kernel kept pre-heated (the app already executed), so the first page load is quick; the
# app's template: Voila's "lab" without requests to a CDN.
VOILA_FLAGS ?= --port=$(PORT) --no-browser --preheat_kernel=True --pool_size=1 --template=musclelab
# Where Voila finds that template in this (editable) install: the package's own copy.
APP_JUPYTER_PATH = $(CURDIR)/musclelab/classroom/jupyter-data
# make serve: ready kernels for a class of CLASS_SIZE; IP=0.0.0.0 serves every network interface.
CLASS_SIZE ?= 30
IP         ?= 127.0.0.1

# The widget JavaScript, require.js and MathJax that site/ serves itself (web/package.json,
# pinned by web/package-lock.json), installed with `npm ci` outside the source tree.
NPM    ?= npm
WEB     = build/web
# JupyterHub's proxy (configurable-http-proxy, pinned by deploy/package-lock.json) for the
# JupyterHub recipes' tests (tests/browser/test_jupyterhub.py), installed the same way.
HUB     = build/hub
SITE   ?= site

.PHONY: app serve test lint bench html clean binder-lock

$(VENV)/.stamp-app: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[app]"
	touch $@

$(VENV)/.stamp-test: pyproject.toml $(VENV)/.stamp-app
	$(PY) -m pip install --quiet -e ".[app,test]"
	touch $@

$(WEB)/.stamp: web/package.json web/package-lock.json
	@command -v $(NPM) >/dev/null || { echo "musclelab: the HTML export needs npm" \
		"(Debian: apt-get install npm) to install web/package.json"; exit 1; }
	mkdir -p $(WEB)
	cp web/package.json web/package-lock.json $(WEB)/
	cd $(WEB) && $(NPM) ci --ignore-scripts --no-audit --no-fund --loglevel=error
	touch $@

$(HUB)/.stamp: deploy/package.json deploy/package-lock.json
	mkdir -p $(HUB)
	cp deploy/package.json deploy/package-lock.json $(HUB)/
	cd $(HUB) && $(NPM) ci --ignore-scripts --no-audit --no-fund --loglevel=error
	touch $@

app: $(VENV)/.stamp-app
	@echo "musclelab: starting the app at http://localhost:$(PORT)  (Ctrl-C stops it)"
	JUPYTER_PATH="$(APP_JUPYTER_PATH)$${JUPYTER_PATH:+:$$JUPYTER_PATH}" \
		$(VENV)/bin/voila notebooks/app.ipynb $(VOILA_FLAGS)

serve: $(VENV)/.stamp-app
	$(VENV)/bin/musclelab serve --port=$(PORT) --class-size=$(CLASS_SIZE) --ip=$(IP)

lint: $(VENV)/.stamp-test
	$(PY) -m ruff check musclelab tests benchmarks
	$(VENV)/bin/lint-imports

# Without npm the HTML export's and the JupyterHub recipes' tests skip (they fail when CI is
# set, as the browser tests do).
test: lint
	@if command -v $(NPM) >/dev/null; then $(MAKE) --no-print-directory $(WEB)/.stamp $(HUB)/.stamp; \
	else echo "musclelab: npm not found: the HTML export's and JupyterHub's tests will skip"; fi
	$(PY) -m pytest

html: $(VENV)/.stamp-app $(WEB)/.stamp
	$(VENV)/bin/musclelab export-html --out $(SITE) --node-modules $(WEB)/node_modules

bench: $(VENV)/.stamp-test
	$(PY) benchmarks/bench_solver.py

# binder/constraints.txt: every package binder/requirements.txt installs, at the version it gets
# today (run after changing a pin there; tests/test_binder.py checks that the two agree).
LOCK_VENV = build/binder-lock
binder-lock:
	rm -rf $(LOCK_VENV)
	$(PYTHON) -m venv $(LOCK_VENV)
	grep -v '^-c ' binder/requirements.txt > $(LOCK_VENV)/requirements.txt
	$(LOCK_VENV)/bin/pip install --quiet --disable-pip-version-check -r $(LOCK_VENV)/requirements.txt
	{ echo "# Every package binder/requirements.txt installs, pinned: written by 'make binder-lock'"; \
	  echo "# (Python $$($(LOCK_VENV)/bin/python -c 'import platform; print(platform.python_version())')). Do not edit."; \
	  $(LOCK_VENV)/bin/pip freeze --exclude musclelab; } > binder/constraints.txt
	rm -rf $(LOCK_VENV)

clean:
	rm -rf $(VENV) build *.egg-info $(SITE)
