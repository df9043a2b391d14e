#!/usr/bin/env bash
# Every 2 min: copy each finished retraining run (provenance.json present) into /work/main/paper/retrain and commit it.
R=/work/retrain; M=/work/main
while true; do
  for prov in $R/results/train/*/seed*/provenance.json; do
    [ -f "$prov" ] || continue
    d=$(dirname $prov); s=$(basename $d); m=$(basename $(dirname $d)); dst=$M/paper/retrain/$m/$s
    [ -f $dst/provenance.json ] && cmp -s $prov $dst/provenance.json && continue
    [ -f $d/policy.pt ] && [ -f $d/learning_curve.parquet ] || continue
    [ -f $R/benchmarks/train/$m/$s.tsv ] || continue   # snakemake writes it when the job ends
    again=""; [ -f $dst/provenance.json ] && again=" (again: more attempts)"
    mkdir -p $dst
    cp $d/policy.pt $d/learning_curve.parquet $d/provenance.json $dst/
    # a resumed run's log replays its earlier lines (its checkpoint folder's train.log) after this marker line
    if grep -q "^--- the earlier lines of this run" $R/logs/train/$m/$s.log || [ -z "$again" ]; then cp $R/logs/train/$m/$s.log $dst/train.log
    else cat $R/logs/train/$m/$s.log >> $dst/train.log; fi  # a rerun job's log without the replay starts afresh
    cp $R/benchmarks/train/$m/$s.tsv $dst/benchmark.tsv
    (cd $R && OMP_NUM_THREADS=1 PYTHONPATH=$R/src /work/main/.venv/bin/python /work/tools/extract_history.py $R $d/provenance.json $dst/centre_history.pt)
    for try in 1 2 3 4 5; do
      if (cd $M && git add paper/retrain/$m/$s && { git diff --cached --quiet -- paper/retrain/$m/$s || git commit -q -m "paper/retrain: $m $s finished$again (the retraining under workflow/configs/candidate.yaml; training outputs only, nothing evaluated)" -- paper/retrain/$m/$s; }); then
        echo "$(date -u +%H:%M) staged $m/$s"; break; fi
      sleep 7
    done
  done
  sleep 120
done
