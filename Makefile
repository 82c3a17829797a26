VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: setup demo test fuzz golden screenshots docs lint format clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# Bytecode for the project's own modules, refreshed whenever a source changes, so a start
# does not compile them (about 0.1 s), even where PYTHONDONTWRITEBYTECODE is set.
BYTECODE := $(VENV)/.bytecode
$(BYTECODE): $(STAMP) $(shell find engine game -name '*.py')
	$(PY) -m compileall -q engine game > /dev/null
	touch $(BYTECODE)

setup: $(STAMP) $(BYTECODE)

demo: $(STAMP) $(BYTECODE)
	$(PY) -m game $(ARGS)

# No caches left in the checkout: ruff's and pytest's off, hypothesis' in a temporary folder
# (tests/conftest.py).
lint: $(STAMP)
	$(VENV)/bin/ruff check --no-cache .
	$(VENV)/bin/ruff format --no-cache --check .

format: $(STAMP)
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

test: lint $(BYTECODE)
	$(PY) -m pytest -q -p no:cacheprovider $(ARGS)

# The loaders' fuzz tests with many random cases each (FUZZ_EXAMPLES, 2000 by default; a new
# seed every run, printed so a failure can be replayed with --hypothesis-seed=SEED).
FUZZ_EXAMPLES ?= 2000
fuzz: $(STAMP) $(BYTECODE)
	NATURA_FUZZ=fuzz NATURA_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -q -p no:cacheprovider \
		--hypothesis-show-statistics --hypothesis-seed=$$(date +%s) tests/test_fuzz_*.py $(ARGS)

# Rewrite the golden images from this checkout's renders (then look at them before committing).
golden: $(STAMP) $(BYTECODE)
	$(PY) -m pytest -q -m gl --regen-golden

# The README's pictures of the demo at four times of day, rendered headless into docs/.
screenshots: $(STAMP) $(BYTECODE)
	$(PY) -m game.screenshots docs

# The API reference, from the docstrings, into build/docs (any pdoc warning fails it).
docs: $(STAMP)
	$(PY) docs/build_reference.py build/docs

clean:
	rm -rf $(VENV) build dist .pytest_cache .ruff_cache
