#!/usr/bin/env bash
# Many missions at once through a real sextantd, as operators would run them: N copies of the
# paper's experiment (rendezvous at 13:00, back by 20:00, accelerated 15x), each with its own
# sextant-vehicle-sim drawing durations (every third adversarial, the others uniform, seeded by
# the mission number), and "(sampled vent1)" added by the CLI at 11:30 mission time. Prints per
# mission the goals achieved, the refused observations and the final state, then a total.
#
#   tools/sextantd_campaign.sh                         # 10 contingent missions
#   N=25 tools/sextantd_campaign.sh
#   CONFIG=mission-12h-surface1300.textproto SPREAD=0.1 tools/sextantd_campaign.sh
#       # today's model: fixed durations, the vehicle +-10% around them
#
# BUILD_DIR (default build) must hold sextantd, sextant and sextant-vehicle-sim; PORT (50081).
# About a minute of wall time whatever N (the missions run side by side).
set -u
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/bin"
ex="$root/examples/auv"
config="${CONFIG:-mission-12h-surface1300-contingent.textproto}"
n="${N:-10}"
export SEXTANT_SERVER="127.0.0.1:${PORT:-50081}"
out="$(mktemp -d)"
echo "logs: $out"
"$bin/sextantd" --listen "$SEXTANT_SERVER" >"$out/sextantd.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null' EXIT
for _ in $(seq 100); do
  "$bin/sextant" mission list --retries 0 >/dev/null 2>&1 && break
  sleep 0.1
done
pids=()
for i in $(seq 1 "$n"); do
  "$bin/sextant" mission create --config "$ex/$config" --id "c$i" >/dev/null || echo "c$i: not created"
  durations=uniform
  [ $((i % 3)) = 0 ] && durations=adversarial
  "$bin/sextant-vehicle-sim" --mission "c$i" --durations "$durations" --spread "${SPREAD:-0}" \
    --seed "$i" --quiet >"$out/vehicle$i.log" 2>&1 &
  pids+=($!)
  ( "$bin/sextant" watch "c$i" --from 1 --until 11:30 >/dev/null 2>&1
    "$bin/sextant" goal add "c$i" '(sampled vent1)' --policy earliest >"$out/add$i.log" 2>&1 ) &
  pids+=($!)
  "$bin/sextant" watch "c$i" --from 1 --until 20:30 >"$out/watch$i.log" 2>&1 &
  pids+=($!)
done
wait "${pids[@]}"
all=0
for i in $(seq 1 "$n"); do
  goals="$("$bin/sextant" goal list "c$i" 2>&1)"
  achieved=$(grep -c ACHIEVED <<<"$goals")
  total=$(grep -c '^ *[0-9]' <<<"$goals")
  refused=$(grep -c 'OBSERVE  refused' "$out/watch$i.log")
  state=$("$bin/sextant" mission show "c$i" 2>&1 | grep -o 'COMPLETED\|EXECUTING\|ENDED' | head -1)
  echo "c$i: achieved $achieved/$total, refused observations $refused, $state"
  [ "$achieved" = "$total" ] && all=$((all + 1))
done
echo "missions with every goal achieved: $all / $n"
