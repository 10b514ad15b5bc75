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
REPLICATE_EXP1_DB := results/replicate_exp1.sqlite
REPLICATE_EXP2_DB := results/replicate_exp2.sqlite
REPLICATE_EXP1B_DB := results/replicate_exp1b_active.sqlite
SENSITIVITY := fall090 fall050 fall010 fall010_crawl fall010_crawl_tau50 fall010_crawl_tau25 fall010_crawl_kp1

.PHONY: replicate-exp1 replicate-exp2 replicate-exp1-mujoco replicate-exp2-mujoco sensitivity kit-gait

# The affordable replications of the paper's two experiments through the ROS graph (2 sim nodes),
# then their reports. Interrupted? Run the same target again: it resumes from the last committed
# generation. exp1 (+ its active-only walker) ~70-90 min, exp2 ~85 min on 2 cores.
replicate-exp1: build
	$(SETUP) && $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp1.yaml -p workers:=2 \
	  -p db:=$(REPLICATE_EXP1_DB) $(if $(wildcard $(REPLICATE_EXP1_DB)),-p resume:=true) && \
	  $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp1b_active.yaml -p workers:=2 \
	  -p db:=$(REPLICATE_EXP1B_DB) $(if $(wildcard $(REPLICATE_EXP1B_DB)),-p resume:=true) && \
	  $(EVOLVE)/report --db $(REPLICATE_EXP1_DB) --active-db $(REPLICATE_EXP1B_DB) \
	    --out reports/replicate_exp1 --workers 2

replicate-exp2: build
	$(SETUP) && $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp2.yaml -p workers:=2 \
	  -p db:=$(REPLICATE_EXP2_DB) $(if $(wildcard $(REPLICATE_EXP2_DB)),-p resume:=true) && \
	  $(EVOLVE)/report --db $(REPLICATE_EXP2_DB) --out reports/replicate_exp2 --workers 2

# The same two replications in the MuJoCo engine (evolve -p engine:=mujoco; own databases and
# reports): ~15-30 min each on 2 cores. The cross-engine comparison is in docs/replication/.
REPLICATE_EXP1_MJ_DB := results/replicate_exp1_mujoco.sqlite
REPLICATE_EXP1B_MJ_DB := results/replicate_exp1b_active_mujoco.sqlite
REPLICATE_EXP2_MJ_DB := results/replicate_exp2_mujoco.sqlite

replicate-exp1-mujoco: build
	$(SETUP) && $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp1.yaml -p engine:=mujoco -p workers:=2 \
	  -p db:=$(REPLICATE_EXP1_MJ_DB) $(if $(wildcard $(REPLICATE_EXP1_MJ_DB)),-p resume:=true) && \
	  $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp1b_active.yaml -p engine:=mujoco -p workers:=2 \
	  -p db:=$(REPLICATE_EXP1B_MJ_DB) $(if $(wildcard $(REPLICATE_EXP1B_MJ_DB)),-p resume:=true) && \
	  $(EVOLVE)/report --db $(REPLICATE_EXP1_MJ_DB) --active-db $(REPLICATE_EXP1B_MJ_DB) \
	    --out reports/replicate_exp1_mujoco --workers 2

replicate-exp2-mujoco: build
	$(SETUP) && $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_exp2.yaml -p engine:=mujoco -p workers:=2 \
	  -p db:=$(REPLICATE_EXP2_MJ_DB) $(if $(wildcard $(REPLICATE_EXP2_MJ_DB)),-p resume:=true) && \
	  $(EVOLVE)/report --db $(REPLICATE_EXP2_MJ_DB) --out reports/replicate_exp2_mujoco --workers 2

replicate: replicate-exp2

# Issue 24: the replications at the paper's per-seed budget in converged physics (MuJoCo; configs
# replicate_*_converged.yaml and the torso-pinned exp2), local backend, 2 workers. Each resumes
# from its last committed generation: stop it any time (Ctrl-C, or kill its process group) and run
# the same target again. Hours each on 2 cores (the configs' headers give the estimates); run them
# in the background with `nohup make replicate-converged > results/converged/run.log 2>&1 &`.
# Reports go to docs/replication/<name>/ (the discussions there are written by hand).
CONVERGED := results/converged
CONVERGED_WORKERS ?= 2
CONVERGED_RUNS := exp2_converged exp2_torso_pinned exp1_converged exp1b_active_converged
# exp2's early generations without the stuck rule (docs/replication/README.md):
ABLATION_RUNS := exp2_no_stuck
.PHONY: replicate-converged $(addprefix replicate-,$(CONVERGED_RUNS) $(ABLATION_RUNS)) $(addprefix report-,$(CONVERGED_RUNS) $(ABLATION_RUNS)) \
  $(addprefix archive-,$(CONVERGED_RUNS) $(ABLATION_RUNS)) $(addprefix interim-,$(CONVERGED_RUNS) $(ABLATION_RUNS)) \
  $(addprefix stuck-window-,$(CONVERGED_RUNS) $(ABLATION_RUNS))

#
# A machine keeps no files between working sessions, so these runs live in git as well: `make
# archive-<run>` appends what the database holds beyond results/archive/<run>/ as one new chunk
# (commit it), and on a clone without the database `make replicate-<run>` first rebuilds it from
# that archive, then resumes (store/archive.py).
ARCHIVE := results/archive
# The shell words that rebuild run $(1)'s database from its archive when this clone has no database.
restore_db = { [ -e $(CONVERGED)/$(1).sqlite ] || [ ! -e $(ARCHIVE)/$(1)/manifest.json ] || \
	    $(EVOLVE)/archive restore --dir $(ARCHIVE)/$(1) --db $(CONVERGED)/$(1).sqlite; }
define converged_run
replicate-$(1): build
	mkdir -p $(CONVERGED) && $(SETUP) && $(call restore_db,$(1)) && \
	  $(EVOLVE)/evolve --ros-args -p config:=configs/replicate_$(1).yaml \
	  -p backend:=local -p workers:=$(CONVERGED_WORKERS) -p db:=$(CONVERGED)/$(1).sqlite -p export_dir:=$(CONVERGED)/$(1)_best \
	  -p resume:=true

archive-$(1): build
	$(SETUP) && $(EVOLVE)/archive append --db $(CONVERGED)/$(1).sqlite --dir $(ARCHIVE)/$(1)

# The interim reading of a run in progress (scripts/interim_reading.py; exp2 types, exp1 actuated sets): from the
# database if this machine has it (a snapshot, safe while the run writes), else from its archive.
interim-$(1): build
	$(SETUP) && if [ -e $(CONVERGED)/$(1).sqlite ]; then $(VPY) scripts/interim_reading.py --db $(CONVERGED)/$(1).sqlite; \
	  else $(VPY) scripts/interim_reading.py --archive $(ARCHIVE)/$(1); fi

# Would another stuck window have ended the genomes selection favoured (scripts/stuck_window_check.py)?
# e.g. make stuck-window-exp2_converged STUCK_ARGS="--type torso --top 2 --generations 0,5,10,15"
stuck-window-$(1): build
	$(SETUP) && if [ -e $(CONVERGED)/$(1).sqlite ]; then $(VPY) scripts/stuck_window_check.py --db $(CONVERGED)/$(1).sqlite $(STUCK_ARGS); \
	  else $(VPY) scripts/stuck_window_check.py --archive $(ARCHIVE)/$(1) $(STUCK_ARGS); fi
endef
$(foreach r,$(CONVERGED_RUNS) $(ABLATION_RUNS),$(eval $(call converged_run,$(r))))

# In this order: exp2 and its torso-pinned twin (the same settings) first, then exp1 and its
# active-only walker (docs/replication/README.md).
CONVERGED_ORDER := exp2_converged exp2_torso_pinned exp1_converged exp1b_active_converged
replicate-converged: $(addprefix replicate-,$(CONVERGED_ORDER))

# The runs that have archives, one line (scripts/archive_loop.sh reads it; needs no build).
.PHONY: archive-runs
archive-runs:
	@echo $(CONVERGED_RUNS) $(ABLATION_RUNS)

# Append every converged run's database that exists here to its archive (then commit results/archive/).
.PHONY: archive-converged
archive-converged: build
	$(SETUP) && for r in $(CONVERGED_RUNS) $(ABLATION_RUNS); do [ ! -e $(CONVERGED)/$$r.sqlite ] || \
	  $(EVOLVE)/archive append --db $(CONVERGED)/$$r.sqlite --dir $(ARCHIVE)/$$r || exit 1; done

# Each report reads its run's database, rebuilt from the committed archive first on a clone without it.
report-exp2_converged report-exp2_torso_pinned report-exp1b_active_converged $(addprefix report-,$(ABLATION_RUNS)): report-%: build
	mkdir -p $(CONVERGED) && $(SETUP) && $(call restore_db,$*) && \
	  $(EVOLVE)/report --db $(CONVERGED)/$*.sqlite --out docs/replication/$* --workers 2

# Figs. 6-7 take the active-only walker from exp1b_active_converged when this clone has its database or
# archive (in progress or complete: the report says which); before exp1b has started, from exp1 itself.
report-exp1_converged: build
	mkdir -p $(CONVERGED) && $(SETUP) && $(call restore_db,exp1_converged) && \
	  $(call restore_db,exp1b_active_converged) && active=$(CONVERGED)/exp1b_active_converged.sqlite && \
	  $(EVOLVE)/report --db $(CONVERGED)/exp1_converged.sqlite $$([ -e $$active ] && echo --active-db $$active) \
	  --out docs/replication/exp1_converged --workers 2

# The paper-vs-runs table of docs/replication/README.md, from each run's summary.json (run after a report-*):
# the converged runs and the first torso-pinned run (stuck rule per 1 s window), kept as evidence.
TABLE_RUNS := exp2_converged exp2_torso_pinned exp2_torso_pinned_1s_window exp1_converged exp1b_active_converged
.PHONY: replication-table table-runs
replication-table: build
	$(SETUP) && $(EVOLVE)/replication_table --readme docs/replication/README.md --runs $(TABLE_RUNS)

table-runs:
	@echo $(TABLE_RUNS)

# The model-choice study (docs/replication/sensitivity.md): exp2 at reduced scale per setting in
# configs/sensitivity/, local backend, resumable; then its tables.
sensitivity: build
	$(SETUP) && for s in $(SENSITIVITY); do db=results/sensitivity/$$s.sqlite; \
	  $(EVOLVE)/evolve --ros-args -p config:=configs/sensitivity/$$s.yaml -p backend:=local -p workers:=2 \
	    -p db:=$$db -p export_dir:=results/sensitivity/$${s}_best $$( [ -f $$db ] && echo -p resume:=true ) \
	    || exit 1; done && \
	  $(EVOLVE)/sensitivity $(foreach s,$(SENSITIVITY),--db results/sensitivity/$(s).sqlite) --workers 2 \
	    --out reports/sensitivity/tables.md

# The kit gait `make demo` exports for the real bottle walker: configs/bottle_ppdw.yaml evolved at
# its own size (local backend, resumable: run it again to continue), then the candidate that passes
# the build checks (expect: nominal >= 2 cm/s, dt/2 and the other engine 70-143 %, friction x0.8 and
# x1.2 >= 70 %) written to configs/kit_gait/bottle_ppdw.json (committed). ~30-60 min on 2 cores.
KIT_GAIT_DB := results/kit_gait.sqlite
kit-gait: build
	$(SETUP) && $(EVOLVE)/evolve --ros-args -p config:=configs/bottle_ppdw.yaml -p backend:=local -p workers:=2 \
	  -p db:=$(KIT_GAIT_DB) -p export_dir:=results/kit_gait_best $(if $(wildcard $(KIT_GAIT_DB)),-p resume:=true) && \
	  $(EVOLVE)/expect --db $(KIT_GAIT_DB) --pick configs/kit_gait/bottle_ppdw.json --workers 2

bench: build
	$(SETUP) && for b in bench/bench_*.py; do $(VPY) $$b || exit 1; done

lint: $(VENV)/.stamp
	$(VENV)/bin/ruff check src tests bench scripts
	$(VENV)/bin/ruff format --check src tests bench scripts

clean:
	rm -rf ros_ws/build ros_ws/install ros_ws/log
