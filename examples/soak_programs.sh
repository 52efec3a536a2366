#!/bin/sh
# Soak of the example programs other than the range tracker (which has its own program,
# soak_range_tracker): track_colour, track_stereo and estimate_image each run once over the
# longest bundled sequence of their kind looped to FRAMES frames (hard links, forwards then
# backwards, so the motion stays continuous at the seams), while the resident set size of
# the running program (VmRSS of /proc/PID/status) and its peak (VmHWM) are sampled every
# SECONDS seconds. A sample may fall while a frame's buffers are held or after they are
# returned, so single samples differ by about a frame's size; the verdict therefore
# compares levels: after the warm-up (the first quarter of the samples) the peak RSS must
# grow by at most 1024 kB to the end, and so must the highest sample of the last quarter
# over the highest of the second quarter. A leak or a cache growing with the run's length
# fails both.
#
#   examples/soak_programs.sh BUILD DATA SCRATCH [FRAMES] [SECONDS] [PROGRAMS]
#     BUILD    a build folder holding examples/track_colour, track_stereo, estimate_image
#     DATA     examples/data (the bundled sequences)
#     SCRATCH  a folder for the looped sequences and the outputs (emptied first)
#     FRAMES   frames (images for estimate_image) per program, default 1000
#     SECONDS  sampling period, default 1
#     PROGRAMS a space-separated subset, default "track_colour track_stereo estimate_image"
# Prints one line per sample (program, seconds, RSS kB) and a summary line per program;
# exits 1 when a program fails or its RSS moves by more than 1024 kB after the warm-up.
set -eu
if [ $# -lt 3 ]; then
  sed -n '2,20p' "$0" >&2
  exit 2
fi
build=$1 data=$2 scratch=$3 frames=${4:-1000} period=${5:-1}
programs=${6:-"track_colour track_stereo estimate_image"}
case $frames in '' | *[!0-9]*) echo "soak_programs: FRAMES must be a whole number" >&2; exit 2 ;; esac
[ "$frames" -ge 4 ] || { echo "soak_programs: FRAMES must be >= 4" >&2; exit 2; }
rm -rf "$scratch"
mkdir -p "$scratch"

# count FOLDER EXT: frames NNNNNN.EXT in FOLDER (0 when it does not exist).
count() {
  n=0
  while [ -f "$1/$(printf '%06d' "$n").$2" ]; do n=$((n + 1)); done
  echo "$n"
}

# longest KIND SUBFOLDER EXT: the sequence of DATA/KIND with the most frames.
longest() {
  best= most=0
  for seq in "$data/$1"/*/; do
    seq=${seq%/}
    n=$(count "$seq/$2" "$3")
    if [ "$n" -gt "$most" ]; then best=$seq most=$n; fi
  done
  [ -n "$best" ] || { echo "soak_programs: no sequence in $data/$1" >&2; exit 1; }
  echo "$best"
}

# loop SOURCE_FOLDER EXT TARGET_FOLDER: TARGET/NNNNNN.EXT for NNNNNN in 0..FRAMES-1, each
# a hard link (or copy) of SOURCE's frame at the ping-pong index.
loop() {
  n=$(count "$1" "$2")
  mkdir -p "$3"
  cycle=$((n > 1 ? 2 * n - 2 : 1))
  i=0
  while [ "$i" -lt "$frames" ]; do
    k=$((i % cycle))
    [ "$k" -lt "$n" ] || k=$((cycle - k))
    from="$1/$(printf '%06d' "$k").$2"
    to="$3/$(printf '%06d' "$i").$2"
    ln "$from" "$to" 2> /dev/null || cp "$from" "$to"
    i=$((i + 1))
  done
}

# soak NAME COMMAND...: runs COMMAND in the background, samples its RSS, prints the verdict.
failed=0
soak() {
  name=$1
  shift
  log="$scratch/$name.log"
  start=$(date +%s)
  "$@" > "$scratch/$name.stdout" 2> "$log" &
  pid=$!
  samples="$scratch/$name.rss"
  : > "$samples"
  while kill -0 "$pid" 2> /dev/null; do
    rss=$(awk '/^VmRSS/ { r = $2 } /^VmHWM/ { h = $2 } END { if (r != "") print r, h }' \
      "/proc/$pid/status" 2> /dev/null || true)
    if [ -n "$rss" ]; then
      t=$(($(date +%s) - start))
      echo "$t $rss" >> "$samples"
      echo "$name $t s RSS/peak $rss kB"
    fi
    sleep "$period"
  done
  rc=0
  wait "$pid" || rc=$?
  total=$(($(date +%s) - start))
  if [ "$rc" -ne 0 ]; then
    echo "soak_programs: $name failed (exit $rc):" >&2
    tail -5 "$log" >&2
    failed=1
    return
  fi
  awk -v name="$name" -v frames="$frames" -v total="$total" '
    { t[NR] = $1; r[NR] = $2; h[NR] = $3 }
    END {
      if (NR < 8) { printf "%s: only %d samples in %d s: too short, use more frames\n", name, NR, total; exit 1 }
      w = int(NR / 4) + 1; q3 = int(3 * NR / 4) + 1; lo = r[w]; hi = r[w]; early = 0; late = 0
      for (i = w; i <= NR; ++i) {
        if (r[i] < lo) lo = r[i]
        if (r[i] > hi) hi = r[i]
        if (i < 2 * w && r[i] > early) early = r[i]
        if (i >= q3 && r[i] > late) late = r[i]
      }
      peak = h[NR] - h[w]; level = late - early
      ok = peak <= 1024 && level <= 1024
      printf "%s: %d frames in %d s, %d samples; RSS first %d kB; after the warm-up (%d s) samples %d-%d kB, peak %d -> %d kB (+%d), highest of 2nd quarter %d, of last quarter %d kB (%+d): %s\n",
             name, frames, total, NR, r[1], t[w], lo, hi, h[w], h[NR], peak, early, late, level,
             ok ? "flat" : "NOT FLAT"
      if (!ok) exit 1
    }' "$samples" || failed=1
}

for program in $programs; do
  exe="$build/examples/$program"
  [ -x "$exe" ] || { echo "soak_programs: $exe not found" >&2; exit 1; }
  case $program in
    track_colour)
      src=$(longest colour rgb ppm)
      seq="$scratch/colour_loop"
      mkdir -p "$seq"
      cp "$src/camera.txt" "$seq/" 2> /dev/null || true
      loop "$src/rgb" ppm "$seq/rgb"
      echo "track_colour: $(basename "$src") looped to $frames frames"
      soak track_colour nice -n 15 "$exe" --input "$seq" --output "$scratch/colour.csv" --quiet
      ;;
    track_stereo)
      src=$(longest stereo disparity pgm)
      seq="$scratch/stereo_loop"
      mkdir -p "$seq"
      cp "$src/camera.txt" "$src/stereo.txt" "$seq/"
      loop "$src/disparity" pgm "$seq/disparity"
      [ ! -d "$src/rgb" ] || loop "$src/rgb" ppm "$seq/rgb"
      echo "track_stereo: $(basename "$src") looped to $frames frames"
      soak track_stereo nice -n 15 "$exe" --input "$seq" --output "$scratch/stereo.csv" --quiet
      ;;
    estimate_image)
      src=$(longest colour rgb ppm)
      loop "$src/rgb" ppm "$scratch/images"
      echo "estimate_image: $(basename "$src")/rgb looped to $frames images"
      soak estimate_image nice -n 15 "$exe" --input "$scratch/images" \
        --output "$scratch/images.csv" --quiet
      ;;
    *)
      echo "soak_programs: unknown program '$program'" >&2
      exit 2
      ;;
  esac
done
exit "$failed"
