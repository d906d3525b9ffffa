# Two entry points: `make run` (the main job) and `make test`. Both create and reuse .venv.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
# one BLAS thread in MUMPS: faster here, and results do not depend on the thread count
export OMP_NUM_THREADS ?= 1
export OPENBLAS_NUM_THREADS ?= 1

.PHONY: run test bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e ".[test]"
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/optigait predict --cost J4 --speed 1.1 --out out/J4

test: $(STAMP)
	$(PY) -m pytest -q -n auto --dist loadgroup --no-loadscope-reorder

bench: $(STAMP)
	$(PY) bench/model_eval.py
	$(PY) bench/solve.py
	$(PY) bench/study.py

clean:
	rm -rf $(VENV) out
