#!/usr/bin/env bash
# Continue the paper-budget runs on this machine (docs/running.md, "Runs longer than a machine lives").
#
#   scripts/continue_runs.sh RUN_CLONE [INTERVAL_S]
#
# Run from the checkout whose archives should grow (the one you commit from). It
#   1. clones this checkout to RUN_CLONE if that folder does not exist, else fast-forwards RUN_CLONE
#      to this checkout's main unless its run chain is still running (a clone with local commits of
#      its own stops the script);
#   2. starts `make replicate-converged` in RUN_CLONE in its own process group, in the background
#      (it builds, rebuilds each database from results/archive/ if this machine lacks it, and resumes),
#      logging to RUN_CLONE/results/converged/run.log;
#   3. starts scripts/archive_loop.sh RUN_CLONE <this checkout> INTERVAL_S (default 600) the same way,
#      logging to RUN_CLONE/results/converged/archive_loop.log.
# Each writes its process group id to RUN_CLONE/results/converged/{run,archive_loop}.pgid; a step whose
# group is still alive is left running, so calling the script twice starts nothing twice. Stop them
# with `kill -- -$(cat RUN_CLONE/results/converged/run.pgid)` (and archive_loop.pgid): by group, never
# by a name pattern.
set -euo pipefail
RUN_CLONE=${1:?usage: $0 RUN_CLONE [INTERVAL_S]}
INTERVAL=${2:-600}
HERE=$(git rev-parse --show-toplevel)
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST

alive() {  # alive NAME: the process group in $STATE/NAME.pgid still has a process
	[ -s "$STATE/$1.pgid" ] && kill -0 -- "-$(cat "$STATE/$1.pgid")" 2>/dev/null
}

RUN_CLONE=$(realpath -m "$RUN_CLONE")  # absolute, whether or not it exists yet
STATE="$RUN_CLONE/results/converged"
if [ ! -d "$RUN_CLONE" ]; then
	git clone -q "$HERE" "$RUN_CLONE"
elif ! alive run; then  # a running chain keeps the code it started with
	git -C "$RUN_CLONE" pull -q --ff-only "$HERE" main
fi
mkdir -p "$STATE"

start() {  # start NAME DIR COMMAND...: COMMAND in DIR, in a new session (its own process group)
	local name=$1 dir=$2
	shift 2
	if alive "$name"; then
		echo "$name: still running (process group $(cat "$STATE/$name.pgid"))"
		return
	fi
	(
		cd "$dir"
		setsid nohup "$@" >> "$STATE/$name.log" 2>&1 < /dev/null &  # setsid: its pid is its group's id
		echo $! > "$STATE/$name.pgid"
	)
	for _ in $(seq 50); do  # until setsid has made the group (a kill by group id right away then works)
		alive "$name" && break
		sleep 0.1
	done
	echo "$name: started (process group $(cat "$STATE/$name.pgid"), log $STATE/$name.log)"
}

start run "$RUN_CLONE" make replicate-converged
start archive_loop "$HERE" "$HERE/scripts/archive_loop.sh" "$RUN_CLONE" "$HERE" "$INTERVAL"
