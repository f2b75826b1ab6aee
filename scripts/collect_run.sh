#!/usr/bin/env bash
# Put one long run into results/: its compact record (tools/compact_record.py: series, profiles,
# the last snapshot's positions; no full snapshots), its checkpoint when the run is to be continued,
# and its command in DIR/COMMANDS.
# usage: scripts/collect_run.sh OUTPUT.h5 DIR NAME WALL_S "COMMAND" [keep-checkpoint]
set -euo pipefail
src=$1 dir=$2 name=$3 wall=$4 cmd=$5 keep=${6:-}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$dir"
/usr/bin/python3 "$here/tools/compact_record.py" "$src" "$dir/$name.h5" --command "$cmd" --wall-s "$wall"
if [ -n "$keep" ]; then
  cp "${src%.h5}.ckpt" "$dir/$name.ckpt"
  echo "$dir/$name.ckpt: continue with tumble run --restart $dir/$name.ckpt --record $dir/$name.h5 -o $name.h5 --rotations R"
fi
grep -q "^# $name:" "$dir/COMMANDS" 2>/dev/null || printf '# %s: %s (wall %s s)\n%s\n' "$name" "$(date -u +%F)" "$wall" "$cmd" >> "$dir/COMMANDS"
