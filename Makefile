# Every target installs what it needs: a fresh machine runs `make test` or `make demo` directly.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install kernels test bench soak lint demo clean conform capture chromium

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	$(BIN)/python -m compileall -q protocol server agents coach   # bytecode even where Python writes none
	$(BIN)/python -m server --warm-up   # kernels into numba's cache and built ahead of time
	$(BIN)/python -c "from agents.learning.kernels import warm_up; warm_up()"   # the learners' too
	touch $(STAMP)

# After an edit of the server: numba's cache and the kernels built ahead of time made anew (a
# second when nothing changed), so that tests and figures are of the code as it is.
kernels: $(STAMP)
	$(BIN)/python -m server --warm-up

test: kernels chromium
	$(BIN)/ruff check protocol server agents coach tests bench
	$(BIN)/python -m tests.differential.conform
	$(BIN)/python -m pytest

# Replay every stored rcssserver reference against rolesoccer-server (needs no rcssserver).
conform: kernels
	$(BIN)/python -m tests.differential.conform

# Refresh the references from a real rcssserver 19.0.0: make capture RCSSSERVER=/path/to/rcssserver
capture: $(STAMP)
	@test -n "$(RCSSSERVER)" || { echo "make capture RCSSSERVER=/path/to/rcssserver"; exit 2; }
	$(BIN)/python -m tests.differential.capture --server "$(RCSSSERVER)"

lint: $(STAMP)
	$(BIN)/ruff check protocol server agents coach tests bench

# The browser tests drive Debian's chromium (Playwright from PyPI, no browser download): installed
# here when missing and we are root; elsewhere those tests are skipped and say why.
chromium:
	@command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || \
	{ if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) \
	    >/dev/null || echo "chromium could not be installed: the browser tests will be skipped"; \
	  else echo "no chromium (apt-get install chromium): the browser tests will be skipped"; fi; }

bench: kernels
	$(BIN)/python -m bench

# Reliability checks with real server processes (not part of make test, which runs their short
# versions): fuzz, a 6,000-cycle real-time match, kills, signals, monitors, spoofing. ~15 min.
soak: $(STAMP)
	$(BIN)/python -m bench.soak

demo: $(STAMP)
	$(BIN)/rolesoccer demo --out runs/demo

clean:
	rm -rf $(VENV) runs .pytest_cache
