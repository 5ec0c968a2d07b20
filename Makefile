# fvsph: common tasks. `make help` lists them.
PY ?= .venv/bin/python
VENV ?= .venv

.PHONY: help install run test test-all lint format bench chart stability sod-pysph ignition-growth reproduce validation docs cases clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F ':.*## ' '{printf "  %-12s %s\n", $$1, $$2}'

install:  ## create .venv and install fvsph with the dev tools
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --upgrade pip
	$(VENV)/bin/pip install -e '.[dev]'

run:  ## run the paper's 1D TNT slab and draw its Fig. 2
	$(VENV)/bin/fvsph run --force cases/tnt_slab_1d.toml
	$(VENV)/bin/fvsph plot runs/tnt_slab_1d
	$(VENV)/bin/fvsph compare runs/tnt_slab_1d

test:  ## run the test suite without the slow validations, on every core (under 3 minutes on 2, cache cold)
	$(PY) -m pytest -q -m "not slow" -n auto

test-all:  ## run every test, the slow validations too (about 70 minutes on 2 cores)
	$(PY) -m pytest -q

lint:  ## ruff lint and format check
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

format:  ## ruff format in place
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

bench:  ## speed benchmarks and whole charge runs (about 15 minutes); add PYSPH=1 for PySPH side by side (needs .venv-pysph)
	$(PY) benchmarks/bench.py --scaling --whole --busy $(if $(PYSPH),--pysph,)

chart:  ## speed against accuracy: slab and Sod sweeps -> docs/data/speed_accuracy*.csv, PNGs (1 minute)
	$(PY) docs/scripts/speed_accuracy.py

stability:  ## stability map: 8 settings x 5 methods and the 2D/r-z charges -> docs/data/stability.csv, heat maps (about 40 minutes from scratch)
	$(PY) docs/scripts/stability.py

sod-pysph:  ## Sod: every method and PySPH's gsph, crksph, adke, tsph on the same particles -> docs/data/sod_pysph.csv (needs .venv-pysph; about 10 minutes)
	$(PY) docs/scripts/sod_pysph.py

reproduce:  ## re-run 5 random rows of each docs/data sweep table, check outcome and errors (1 %)
	$(PY) docs/scripts/reproduce.py docs/data/stability.csv docs/data/speed_accuracy.csv \
		docs/data/speed_accuracy_sod.csv --sample 5 --seed $(or $(SEED),0)

validation:  ## regenerate docs/data and docs/figures of the validation docs (10 minutes on the 2026-12-15 Xeon, 27-38 on the 2026-12-24 EPYC)
	$(PY) docs/scripts/validate_slab.py --long
	$(PY) docs/scripts/shaped_charge.py
	$(PY) docs/scripts/sedov.py
	$(PY) docs/scripts/wall.py

ignition-growth:  ## ignition and growth: steady detonation and run to detonation -> docs/data/ignition_growth_*.csv and the Pop-plot figure (about 13 minutes)
	$(PY) docs/scripts/ignition_growth.py

docs:  ## regenerate docs/case-reference.md (from the schema) and docs/presets.md
	$(PY) -m fvsph_cli.case.schema > docs/case-reference.md
	$(PY) -m fvsph_cli.presets > docs/presets.md

cases:  ## check every case file
	for f in cases/*.toml; do $(VENV)/bin/fvsph check $$f || exit 1; done

clean:  ## remove runs and caches
	rm -rf runs .pytest_cache .ruff_cache
	find . -name __pycache__ -type d -prune -exec rm -rf {} +
