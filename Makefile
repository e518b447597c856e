# Entry points of the workflow. `make help` lists them; each prints what it does.
SHELL := /bin/bash
VENV ?= .venv
PYTHON := $(VENV)/bin/python
SNAKEMAKE := $(VENV)/bin/snakemake
JOBS ?= 2
CONFIG ?= config.yaml
REDUCED := config/reduced.yaml
INDEPENDENT := config/independent_beds.yaml
APT_PACKAGES := liggghts lammps latexmk texlive-latex-base texlive-latex-recommended texlive-latex-extra lmodern \
                texlive-fonts-recommended poppler-utils coreutils procps \
                openmpi-bin slurmctld slurmd slurm-client slurmdbd munge mariadb-server \
                ffmpeg libvulkan1 mesa-vulkan-drivers
SNAKEMAKE_FLAGS := --rerun-incomplete --printshellcmds

.PHONY: all help setup apt venv demo report study adopt-drops test unit integration dryrun lint rulegraph status adopt records verify bench independent-beds config-docs config-file movie dist

# One line instead of Snakemake's traceback when CONFIG names no readable file.
config-file:
	@test -r "$(CONFIG)" || { echo "config file $(CONFIG): not found or not readable" >&2; exit 2; }

all: setup config-file ## Full campaign on config.yaml (settle, 100 drops, models, figures, report), two jobs
	@echo ">> full campaign on $(CONFIG) with $(JOBS) jobs"
	$(SNAKEMAKE) --configfile $(CONFIG) -j $(JOBS) $(SNAKEMAKE_FLAGS)

help: ## This list
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | expand -t 16

setup: apt venv ## Install Debian packages (LIGGGHTS, LAMMPS, TeX) and the pinned Python environment in .venv
	@echo ">> set-up complete"

apt:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo ">> apt-get install $$missing"; \
	  apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $$missing; \
	else echo ">> Debian packages present"; fi

venv: $(VENV)/.installed

$(VENV)/.installed: requirements.txt requirements.lock
	@echo ">> Python environment in $(VENV)"
	test -x $(PYTHON) || python3 -m venv $(VENV)
	$(PYTHON) -m pip install -q --upgrade pip
	$(PYTHON) -m pip install -q -r requirements.txt -c requirements.lock
	touch $@

demo: setup ## Whole chain on the reduced bed (600 grains, 8 drops): a few minutes
	@echo ">> reduced-bed demo into results/reduced"
	$(SNAKEMAKE) --configfile $(REDUCED) -j $(JOBS) $(SNAKEMAKE_FLAGS)
	@echo ">> report: results/reduced/report/report.pdf"

report: setup config-file ## Build the report PDF from cached artifacts (runs only what is missing)
	@echo ">> report from $(CONFIG)"
	$(SNAKEMAKE) --configfile $(CONFIG) -j $(JOBS) $(SNAKEMAKE_FLAGS) report
	@$(PYTHON) -c "import yaml; print('>> report:', yaml.safe_load(open('$(CONFIG)')).get('results_dir', 'results') + '/report/report.pdf')"

test: setup lint ## Lint, unit tests, dry-run test and the end-to-end reduced-bed test with the real LIGGGHTS
	@echo ">> pytest"
	$(PYTHON) -m pytest -v -rs --durations=15

independent-beds: setup ## The first drops again on a fresh bed each (~1 h), then the shared report compares them
	@echo ">> independent-bed campaign ($(INDEPENDENT)) with $(JOBS) jobs"
	$(SNAKEMAKE) --configfile $(INDEPENDENT) -j $(JOBS) $(SNAKEMAKE_FLAGS)
	$(SNAKEMAKE) --configfile $(CONFIG) -j $(JOBS) $(SNAKEMAKE_FLAGS)

unit: ## Unit tests only (no LIGGGHTS, no Snakemake runs): under a minute
	$(PYTHON) -m pytest -q -m unit

integration: ## Integration tests only (fake campaigns across stages, dry runs, the reduced bed with the real LIGGGHTS)
	$(PYTHON) -m pytest -v -rs -m integration

dryrun: config-file ## List the jobs the full campaign would run, without running them
	@echo ">> dry run on $(CONFIG)"
	$(SNAKEMAKE) --configfile $(CONFIG) -n --quiet rules

adopt: setup ## After a fresh clone: mark the shipped results/ as current (git does not keep mtimes)
	@echo ">> snakemake --touch: shipped artifacts adopted, nothing is rerun"
	@# The independent-bed campaign first: the shared campaign's comparison reads its dataset.
	if [ -f results/independent_beds/dataset/drops.csv ]; then \
	  $(SNAKEMAKE) --configfile $(INDEPENDENT) --touch -j1 --quiet; fi
	$(SNAKEMAKE) --configfile $(CONFIG) --touch -j1 --quiet
	@# Then each shipped study (it reads the campaign's drops and noise floor).
	for study in studies/*.yaml; do name=$$(basename $$study .yaml); \
	  if [ -d results/studies/$$name ]; then $(SNAKEMAKE) --configfile $(CONFIG) --touch -j1 --quiet --config study=$$name; fi; done
	@# The campaign's report again: it reads the sections of the studies config report.studies names.
	$(SNAKEMAKE) --configfile $(CONFIG) --touch -j1 --quiet

adopt-drops: config-file ## Link the drops the campaign SOURCE (a config) ran into the store for the study NAME, instead of running them
	@test -n "$(NAME)" -a -n "$(SOURCE)" || { echo "make adopt-drops NAME=<study> SOURCE=<config of the campaign that ran them>" >&2; exit 2; }
	$(PYTHON) workflow/tools/adopt_study.py --configfile $(CONFIG) --study $(NAME) --source $(SOURCE)

movie: setup config-file ## The movie (MP4; GIF without ffmpeg), ParaView/OVITO files and an OVITO picture of the drop RHO=<key> (of the study NAME: its study key): reruns that drop with the visual dump
	@test -n "$(RHO)" || { echo "make movie RHO=<density key of a campaign drop, e.g. 27.125> [NAME=<study> RHO=<its study key>]" >&2; exit 2; }
	$(SNAKEMAKE) --configfile $(CONFIG) -j $(JOBS) $(SNAKEMAKE_FLAGS) --config movie=$(RHO) $(if $(NAME),study=$(NAME))

records: config-file ## Record (sha256, size) finished drops and beds that have no integrity record, after checking their files
	$(PYTHON) workflow/tools/records.py --configfile $(CONFIG)

verify: config-file ## Rerun VERIFY_DROPS (2) shipped drops (of the study NAME) at random; check them against their integrity records
	$(PYTHON) workflow/tools/verify.py --configfile $(CONFIG) --drops $(or $(VERIFY_DROPS),2) \
	    $(if $(VERIFY_SEED),--seed $(VERIFY_SEED)) $(if $(NAME),--study $(NAME)) --jobs $(JOBS)

bench: config-file ## Benchmark this machine (shipped campaign, workflow overhead, post-processing, reduced run): ~8 min
	$(PYTHON) workflow/tools/bench_campaign.py --configfile $(CONFIG) \
	    --out results/benchmarks/bench-$$(date +%Y%m%d).txt $(BENCH_FLAGS)

dist: setup config-file ## The release archive dist/penetration-workflow-<version>.tar.gz (data packages, report, configs, integrity records): same inputs, same bytes
	$(PYTHON) workflow/tools/dist.py --configfile $(CONFIG)

status: config-file ## Where the campaign (or the study NAME) stands (reads only the disk; works while `make` runs elsewhere)
	@PYTHONPATH=workflow $(PYTHON) -m penetration.operations.status --configfile $(CONFIG) --jobs $(JOBS) \
	    $(if $(NAME),--study $(NAME))

study: setup config-file ## Run the study NAME (studies/NAME.yaml): its new drops, dataset, comparison, figures, report
	@test -n "$(NAME)" || { echo "make study NAME=<name>: studies are $$(cd studies && ls *.yaml | sed 's/\.yaml$$//' | tr '\n' ' ')" >&2; exit 2; }
	@echo ">> study $(NAME) on $(CONFIG) with $(JOBS) jobs"
	$(SNAKEMAKE) --configfile $(CONFIG) -j $(JOBS) $(SNAKEMAKE_FLAGS) --config study=$(NAME) -- study

lint: ## snakefmt --check of the rule files, and snakemake --lint failing on any lint not known and explained
	PATH=$(VENV)/bin:$$PATH $(VENV)/bin/snakefmt --check Snakefile workflow/rules/
	$(PYTHON) workflow/tools/lint.py

rulegraph: ## Regenerate the rule-graph image for the README (needs graphviz)
	$(SNAKEMAKE) --configfile $(CONFIG) --rulegraph | dot -Tpng -o report/rulegraph.png

config-docs: ## Regenerate config/README.md (every config key) from workflow/schemas/config.schema.yaml
	$(PYTHON) workflow/tools/config_reference.py
