# ppdw: every target keeps DDS on loopback (see platform notes: no traffic off this machine).
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export PYTHONDONTWRITEBYTECODE := 1
export MPLBACKEND := Agg

SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
VPY := $(VENV)/bin/python
SETUP := source $(VENV)/bin/activate && source ros_ws/install/setup.bash
PKG_SOURCES := $(shell find src -name '*.py' -o -name 'package.xml' -o -name 'setup.cfg' 2>/dev/null)

.PHONY: all build demo test bench lint clean replicate

all: build

$(VENV)/.stamp: requirements.txt requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet -r requirements.txt -c requirements.lock
	touch $@

ros_ws/install/.stamp: $(VENV)/.stamp $(PKG_SOURCES)
	cd ros_ws && source ../$(VENV)/bin/activate && \
	  colcon --log-base log build --base-paths src --build-base build --install-base install \
	    --event-handlers console_cohesion- summary- 2>&1 | tail -n 5
	touch $@

build: ros_ws/install/.stamp

demo: build
	$(SETUP) && $(VPY) scripts/demo.py

test: build
	$(SETUP) && $(VPY) -m pytest -q tests

EVOLVE := ros_ws/install/ppdw_evolve/lib/ppdw_evolve
REPLICATE_DB := results/replicate_exp2.sqlite

# The affordable replication of the paper's second experiment (~30-40 min on 2 cores), then its
# report. Interrupted? Run it again: it resumes from the last committed generation.
replicate: build
	$(SETUP) && $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp2.yaml -p workers:=2 \
	  -p db:=$(REPLICATE_DB) $(if $(wildcard $(REPLICATE_DB)),-p resume:=true) && \
	  $(EVOLVE)/report --db $(REPLICATE_DB) --out reports/replicate_exp2 --workers 2

bench: build
	$(SETUP) && for b in bench/bench_*.py; do $(VPY) $$b || exit 1; done

lint: $(VENV)/.stamp
	$(VENV)/bin/ruff check src tests bench
	$(VENV)/bin/ruff format --check src tests bench

clean:
	rm -rf ros_ws/build ros_ws/install ros_ws/log
