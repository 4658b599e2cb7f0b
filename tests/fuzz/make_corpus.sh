#!/usr/bin/env bash
# Regenerates the seed corpora in tests/fuzz/corpus/<target>/ from files the
# project itself produces, with the reloki binary of a build (default
# build/dev/app/reloki):
#   session_reader  recordings of the simulated boards (`reloki record
#                   --simulate`), each also rewritten with 512-byte pages so
#                   that the same session fits in a few kilobytes;
#   frame_decoder   the recorded frames (sync to CRC) as a board's stream,
#                   and for each message type "type byte + payload" (the
#                   target's second mode);
#   config_file     the file `reloki config get --output` writes for a
#                   simulated board, and a few-parameter file;
#   estimate_csv    the recorded RPPs as `reloki estimate` input (range and
#                   the phase of each antenna), in two column orders.
#   correction_table  the tables `reloki correction learn` writes from
#                   quick simulated sweeps (`reloki sweep --simulate`, a few
#                   readings per cell): both arrays, three grid steps.
# Needs sqlite3 and perl (scripts/bootstrap installs sqlite3). The seeds
# are committed: run this when a format changes.
set -euo pipefail
cd "$(dirname "$0")/../.."

reloki=${1:-build/dev/app/reloki}
[ -x "$reloki" ] || { echo "make_corpus.sh: no reloki binary at $reloki (build the dev preset first)" >&2; exit 2; }
corpus=tests/fuzz/corpus
work=$(mktemp -d)
trap 'kill "${sim_pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
rm -rf "${corpus:?}"/{frame_decoder,config_file,session_reader,estimate_csv}
mkdir -p "$corpus"/{frame_decoder,config_file,session_reader,estimate_csv}

export ASAN_OPTIONS=detect_leaks=0
"$reloki" record --simulate --seed 7 --duration 2 --output "$work/paper.db" >/dev/null
"$reloki" record --simulate --scenario sweep --seed 7 --duration 2 --output "$work/sweep.db" >/dev/null

# A copy of a recording with its first 60 frames (and their rows), 512-byte
# pages and no write-ahead log.
compact() {
  cp "$1" "$2"
  sqlite3 "$2" 'PRAGMA journal_mode=DELETE; DELETE FROM rpp_measurements WHERE frame_id > 60;
                DELETE FROM estimates WHERE frame_id > 60; DELETE FROM frames WHERE id > 60;
                PRAGMA page_size=512; VACUUM;' >/dev/null
}
unhex() { perl -ne 'chomp; print pack("H*", $_)'; }

compact "$work/paper.db" "$corpus/session_reader/paper_3_boards.db"
compact "$work/sweep.db" "$corpus/session_reader/sweep.db"
# A session that recorded no frame: the schema and meta alone.
"$reloki" record --port /dev/null --duration 1 --output "$work/empty.db" >/dev/null 2>&1 || true
[ -s "$work/empty.db" ] && compact "$work/empty.db" "$corpus/session_reader/no_frames.db"

for db in paper sweep; do
  # The first 40 frames of each board in host-time order: whole streams.
  for slot in $(sqlite3 "$work/$db.db" 'SELECT slot FROM boards ORDER BY slot'); do
    sqlite3 "$work/$db.db" "SELECT hex(bytes) FROM frames WHERE slot = $slot ORDER BY host_us, id LIMIT 40" |
      unhex >"$corpus/frame_decoder/${db}_board_slot${slot}.bin"
  done
  # One frame of each type as "type byte + payload" (sync, header and CRC cut).
  for type in $(sqlite3 "$work/$db.db" 'SELECT DISTINCT type FROM frames ORDER BY type'); do
    sqlite3 "$work/$db.db" "SELECT printf('%02X', type) || substr(hex(bytes), 33, length(hex(bytes)) - 40)
                            FROM frames WHERE type = $type ORDER BY id LIMIT 1" |
      unhex >"$corpus/frame_decoder/${db}_payload_type$(printf '%02x' "$type").bin"
  done
done

# The RPPs of the paper recording as estimate input.
rows="SELECT e.range_m, m.a0_phase_rad * 180 / 3.141592653589793 AS a0, m.a1_phase_rad * 180 / 3.141592653589793 AS a1,
             m.a2_phase_rad * 180 / 3.141592653589793 AS a2, m.a3_phase_rad * 180 / 3.141592653589793 AS a3
      FROM estimates e JOIN rpp_measurements m ON m.frame_id = e.frame_id
      WHERE e.source = 'board' AND e.range_m IS NOT NULL ORDER BY e.frame_id LIMIT 12"
{
  echo 'range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg'
  sqlite3 -csv "$work/paper.db" "$rows"
} >"$corpus/estimate_csv/paper_rpps.csv"
{
  echo 'phi4_deg,note,range_m,phi1_deg,phi2_deg,phi3_deg'
  sqlite3 -csv "$work/paper.db" "SELECT a3, 'rpp', range_m, a0, a1, a2 FROM ($rows)"
  printf '\n3,x,2,,20,30\n'
} >"$corpus/estimate_csv/paper_rpps_reordered.csv"

# The config file of a simulated board, as `reloki config get` writes it.
coproc sim { exec "$reloki" sim --pty --seed 7 --duration 60; }
sim_pid=$sim_PID
read -r line <&"${sim[0]}"
port=${line#PTY }
"$reloki" config get --port "$port" --output "$corpus/config_file/board.json" >/dev/null
kill "$sim_pid"

# Correction tables learned from small sweeps (seconds each). Regression
# seeds (regression_*) are inputs found by fuzzing and are kept.
mkdir -p "$corpus/correction_table"
find "$corpus/correction_table" -name 'sweep_*' -delete
"$reloki" sweep --simulate --grid coarse --readings 3 --seed 7 --output "$work/sweep_rta.db" >/dev/null 2>&1
"$reloki" sweep --simulate --grid coarse --array orthogonal --readings 3 --seed 7 \
  --output "$work/sweep_orthogonal.db" >/dev/null 2>&1
"$reloki" sweep --simulate --grid paper --readings 1 --seed 7 --output "$work/sweep_paper.db" >/dev/null 2>&1
"$reloki" correction learn "$work/sweep_rta.db" --min-readings 1 \
  --output "$corpus/correction_table/sweep_rta_45deg.json" >/dev/null
"$reloki" correction learn "$work/sweep_orthogonal.db" --step 90 --min-readings 2 \
  --output "$corpus/correction_table/sweep_orthogonal_90deg.json" >/dev/null
"$reloki" correction learn "$work/sweep_paper.db" --step 30 \
  --output "$corpus/correction_table/sweep_rta_30deg.json" >/dev/null
printf '{"schema_version": 1, "board_id": null, "parameters": {"pdoa.threshold_deg": 160, "twr.range_offset_m": 0.05, "radio.channel": "5", "radio.future_option": [1, 2]}}\n' \
  >"$corpus/config_file/offline_few.json"

du -sh "$corpus"/*
