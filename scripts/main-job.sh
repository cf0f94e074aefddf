#!/usr/bin/env bash
# The main job's steps on an already built zsm-pipeline (scripts/run-main.sh sets up and builds,
# then runs this): synthetic corpus -> ingest -> catalog stats -> train -> style bank of the seen
# speakers -> one unseen speaker enrolled zero-shot from its folder -> its nearest seen speakers ->
# the bank's map -> one seen speaker's interval synthesized in the unseen speaker's style, rendered
# -> a small perceptual-study kit of three pairs -> the objective evaluation. Every step is
# rerunnable: a finished step is skipped or completes what a killed run left. Run from any folder; outputs go to $ZSM_OUT (default out/, relative to the current
# folder, as a user would type it).
#   ZSM_BIN          the zsm-pipeline binary (default build/cli/zsm-pipeline of this checkout)
#   ZSM_OUT          output folder (default out)
#   ZSM_SYNTH_ARGS   extra synth-corpus arguments (tests make a small corpus with them)
#   ZSM_TRAIN_ARGS   extra train arguments (default: --config cpu)
set -euo pipefail
HERE="$(cd "$(dirname "$0")/.." && pwd)"
BIN=${ZSM_BIN:-$HERE/${ZSM_BUILD_DIR:-build}/cli/zsm-pipeline}
OUT=${ZSM_OUT:-out}
THREADS=${ZSM_THREADS:-$(nproc)}
mkdir -p "$OUT"

if [ ! -f "$OUT/corpus/.complete" ]; then
  # shellcheck disable=SC2086
  "$BIN" synth-corpus --out "$OUT/corpus" ${ZSM_SYNTH_ARGS:-}
  touch "$OUT/corpus/.complete"
fi
"$BIN" ingest "$OUT/corpus" --db "$OUT/catalog.db"
"$BIN" catalog stats --db "$OUT/catalog.db"
# A checkpoint of an earlier run is continued (--resume: nothing to do once its epochs are done),
# so its style bank stays valid; a new checkpoint starts a new bank (vectors of two models never mix).
# A checkpoint of another config (an earlier version's `cpu` recipe) is kept aside, not lost, and a
# new one trained.
train() {
  # shellcheck disable=SC2086
  "$BIN" train --db "$OUT/catalog.db" --out "$OUT/model.zsm" --threads "$THREADS" "$@" ${ZSM_TRAIN_ARGS:---config cpu}
}
new_bank() { rm -f "$OUT/bank.db" "$OUT/bank.db-wal" "$OUT/bank.db-shm"; }
if [ -f "$OUT/model.zsm" ]; then
  status=0
  train --resume 2> >(tee "$OUT/.train-resume.log" >&2) || status=$?
  wait $!  # the tee has written the whole log
  if [ "$status" -ne 0 ]; then
    grep -q "which differs from the requested config" "$OUT/.train-resume.log" || exit "$status"
    ASIDE="$OUT/model.before-$(date +%Y%m%d-%H%M%S).zsm"
    mv "$OUT/model.zsm" "$ASIDE"
    [ -f "$OUT/model.losses.csv" ] && mv "$OUT/model.losses.csv" "${ASIDE%.zsm}.losses.csv"
    echo "main job: $OUT/model.zsm was trained with another config (above); kept as $ASIDE, training a new model" >&2
    new_bank
    train
  fi
  rm -f "$OUT/.train-resume.log"
else
  new_bank
  train
fi

# The style bank: the seen speakers from the catalog, then one unseen speaker zero-shot from the
# corpus folder (nothing trained), as a user enrols a new speaker.
MODEL="$OUT/model.zsm"
BANK="$OUT/bank.db"
SPEAKERS="$OUT/corpus/manifests/speakers.csv"
SEEN=$(awk -F, 'NR > 1 && $2 == "seen" { printf "%s%s", sep, $1; sep = "," }' "$SPEAKERS")
UNSEEN=$(awk -F, 'NR > 1 && $2 == "unseen" { print $1; exit }' "$SPEAKERS")
"$BIN" style build --db "$OUT/catalog.db" --model "$MODEL" --bank "$BANK" --speakers "$SEEN"
"$BIN" style add --bank "$BANK" --model "$MODEL" --speaker "$UNSEEN" --from "$OUT/corpus" --replace
# The other unseen speakers too, the same way: the evaluation's unseen targets.
for OTHER in $(awk -F, 'NR > 1 && $2 == "unseen" { print $1 }' "$SPEAKERS" | tail -n +2); do
  "$BIN" style add --bank "$BANK" --model "$MODEL" --speaker "$OTHER" --from "$OUT/corpus" --replace
done
echo "seen speakers nearest to $UNSEEN:"
"$BIN" style query --bank "$BANK" --speaker "$UNSEEN" --k 3 --condition seen
"$BIN" style map --bank "$BANK" --out "$OUT/bank-map.png"

# Zero-shot transfer: the first seen speaker's first interval, gestured in the unseen style.
SOURCE=$(awk -F, -v s="${SEEN%%,*}" 'NR > 1 && $2 == s { print $1; exit }' "$OUT/corpus/cmu_intervals_df.csv")
mkdir -p "$OUT/synthesized"
"$BIN" synthesize --db "$OUT/catalog.db" --model "$MODEL" --source "$SOURCE" --style "$UNSEEN" --bank "$BANK" \
  --threads "$THREADS" --out "$OUT/synthesized/${SOURCE}_in_${UNSEEN}.h5"

# The transfer watched: the source's own gestures beside the transfer, with the source's speech.
SPK="${SEEN%%,*}"
AUDIO="$OUT/corpus/raw/${SPK}_cropped/$SOURCE.mp3"
AUDIO_ARGS=()
[ -f "$AUDIO" ] && AUDIO_ARGS=(--audio "$AUDIO")  # synth-corpus --no-audio-files writes none
"$BIN" render --poses "$OUT/corpus/processed/$SPK/$SOURCE.h5" --label "$SPK (source)" \
  --poses "$OUT/synthesized/${SOURCE}_in_${UNSEEN}.h5" --label "in the style of $UNSEEN" \
  --canvas 1280x720 --layout side-by-side "${AUDIO_ARGS[@]}" \
  --out "$OUT/synthesized/${SOURCE}_in_${UNSEEN}.mp4"

# A small perceptual-study kit: three of the corpus' evaluation pairs whose target is in the bank
# (the seen speakers and the enrolled unseen ones), or the transfer above alone when the corpus has
# no such manifest. Participants get $OUT/study/kit; $OUT/study/key.csv stays here.
PAIRS="$OUT/study-pairs.csv"
EVAL="$OUT/corpus/manifests/eval_pairs.csv"
echo "source,target_speaker,condition" > "$PAIRS"
if [ -f "$EVAL" ]; then
  BANKED=$(awk -F, 'NR > 1 { printf "%s%s", sep, $1; sep = "," }' "$SPEAKERS")
  awk -F, -v bank="$BANKED" 'BEGIN { n = split(bank, b, ","); for (i = 1; i <= n; i++) ok[b[i]] = 1 }
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    ok[$col["target_speaker"]] && kept < 3 { print $col["source_interval"] "," $col["target_speaker"] "," $col["condition"]; kept++ }' \
    "$EVAL" >> "$PAIRS"
fi
if [ "$(wc -l < "$PAIRS")" -le 1 ]; then
  echo "$SOURCE,$UNSEEN,unseen" >> "$PAIRS"
fi
# Its stimuli play the speech: a corpus without audio files (synth-corpus --no-audio-files) gets no
# kit, said here, rather than a kit of silent stimuli (which study calls a problem, exit 1).
KIT="study kit $OUT/study/kit/index.html (key $OUT/study/key.csv)"
if compgen -G "$OUT/corpus/raw/*_cropped/*" > /dev/null; then
  "$BIN" study --db "$OUT/catalog.db" --bank "$BANK" --model "$MODEL" --pairs "$PAIRS" --out "$OUT/study" \
    --seed 1 --per-session 3 --canvas 480x360 --threads "$THREADS"
else
  KIT="no study kit (the corpus has no audio files)"
  echo "main job: $OUT/corpus has no audio files (raw/<speaker>_cropped/): no study kit, whose stimuli play the speech" >&2
fi

# The paper's objective evaluation (section 4.1) on the corpus' own pairs, against its
# counterfactuals; ends with its headline table.
"$BIN" evaluate --db "$OUT/catalog.db" --model "$MODEL" --bank "$BANK" --pairs "$OUT/corpus/manifests/eval_pairs.csv" \
  --out "$OUT/evaluation" --baselines all --threads "$THREADS"
# What those L1s can be held to: the best any model that reads speech and text can do on these
# pairs, against one redraw of the target's style and the source (model/README.md "The corpus' floor").
"$BIN" corpus-floor --corpus "$OUT/corpus" --draws 256
echo "main job done: corpus $OUT/corpus, catalog $OUT/catalog.db, model $MODEL, style bank $BANK" \
  "(map $OUT/bank-map.png), transfer $OUT/synthesized/${SOURCE}_in_${UNSEEN}.h5 and .mp4," \
  "$KIT, evaluation $OUT/evaluation/report.md"
