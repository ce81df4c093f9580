# All set-up happens here, idempotently, on a fresh Debian machine.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

# Debian packages: SWI-Prolog (the KB's rules), espeak-ng (spoken annotations), Chromium (the
# browser test of the web page), Link Grammar and WordNet (the spoken-command classifier).
DEBS   := swi-prolog-nox espeak-ng chromium link-grammar python3-link-grammar wordnet-base

.PHONY: setup demo test serve bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml Makefile
	@missing=$$(for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	  [ -z "$$missing" ] || { $(SUDO) apt-get update && $(SUDO) apt-get install -y $$missing; }
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev,scale]'
	$(PY) -m ipykernel install --sys-prefix --name python3 >/dev/null
	@touch $@

demo: setup
	$(VENV)/bin/knowplan demo grocery

test: setup
	$(PY) -m pytest -q -n 2 --dist loadfile

serve: setup
	$(VENV)/bin/knowplan serve grocery --hand-over

# the side-by-side motion benchmark's peer (pybullet-planning) is the optional `peers` extra;
# benchmarks/*.py are scripts; the code they share with the tests is the evaluation package
PEERS  := $(VENV)/.peers-installed

$(PEERS): $(STAMP)
	$(PY) -m pip install -q -e '.[peers]'
	@touch $@

bench: setup $(PEERS)
	@for f in benchmarks/[a-z]*.py; do echo "== $$f"; $(PY) $$f || exit 1; done

clean:
	rm -rf $(VENV) .pytest_cache
