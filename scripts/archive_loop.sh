#!/usr/bin/env bash
# Commit a long run's databases as it goes (docs/running.md, "Runs longer than a machine lives").
#
#   scripts/archive_loop.sh RUN_CLONE [TARGET_CHECKOUT] [INTERVAL_S]
#
# Every INTERVAL_S seconds (default 1200) appends each converged run's database of RUN_CLONE
# (results/converged/<run>.sqlite, as `make replicate-converged` writes it there) to
# TARGET_CHECKOUT/results/archive/<run>/ (default: RUN_CLONE itself) and commits only that folder
# there; the runs are those RUN_CLONE's `make archive-runs` lists. RUN_CLONE must have been built
# (`make build`); the append reads one snapshot of the database and is safe while the run writes it.
# Runs until killed; a failed append or commit is logged and tried again next time. Pass
# INTERVAL_S=0 to append and commit once and exit.
RUN_CLONE=$(cd "${1:?usage: $0 RUN_CLONE [TARGET_CHECKOUT] [INTERVAL_S]}" && pwd)
TARGET=$(cd "${2:-$RUN_CLONE}" && pwd)
INTERVAL=${3:-1200}
RUNS=$(make -s -C "$RUN_CLONE" archive-runs) || { echo "no run list from $RUN_CLONE/Makefile" >&2; exit 2; }
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
ARCHIVE="$RUN_CLONE/ros_ws/install/ppdw_evolve/lib/ppdw_evolve/archive"

append_and_commit() {
	# shellcheck disable=SC1091
	source "$RUN_CLONE/.venv/bin/activate" && source "$RUN_CLONE/ros_ws/install/setup.bash" || return 1
	for run in $RUNS; do
		db="$RUN_CLONE/results/converged/$run.sqlite"
		[ -e "$db" ] || continue
		"$ARCHIVE" append --db "$db" --dir "$TARGET/results/archive/$run" || continue
		for _ in 1 2 3 4 5; do  # another git command may hold the index lock for a moment
			git -C "$TARGET" add "results/archive/$run" &&
				git -C "$TARGET" commit -q -m "archive: $run ($(date -u '+%Y-%m-%d %H:%M') UTC)" -- "results/archive/$run" &&
				break
			[ -z "$(git -C "$TARGET" status --porcelain -- "results/archive/$run")" ] && break  # nothing new
			sleep 7
		done
	done
}

while true; do
	[ "$INTERVAL" -gt 0 ] && sleep "$INTERVAL"
	echo "== $(date -u '+%Y-%m-%d %H:%M:%S') UTC"
	append_and_commit
	[ "$INTERVAL" -gt 0 ] || break
done
