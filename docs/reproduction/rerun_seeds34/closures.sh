#!/usr/bin/env bash
# Local vs nonlocal closure and phi_J^IH on the seeds-3/4 rerun (held-out sphere runs).
B=$1; R=$2; O=$3
for sys in spheres_mup0.2 spheres_mup0.5; do
  ih=$(ls $R/average/$sys/IH_phi*.h5 | tr '\n' ' ')
  for run in $(ls $R/average/$sys | grep -E '^(KOL|TH)_' | grep '\.h5$' | sed 's/\.h5$//'); do
    extra=""; [ -f $R/flows/$sys/$run.csv ] && extra="--table $R/flows/$sys/$run.csv --Ly 40 --nbins 20"
    for v in "local:" "local064:--phi-JIH 0.64" "nonlocal:--xi-fit $ih" "nonlocal064:--phi-JIH 0.64 --xi-fit $ih"; do
      name=${v%%:*}; opt=${v#*:}
      $B predict --relations $R/collapse/$sys.h5 --measured $R/average/$sys/$run.h5 $extra --weights paper --closure auto --phi overlap --bands 0 $opt -o $O/${sys}_${run}_$name > $O/${sys}_${run}_$name.log 2>&1 || echo "$sys $run $name failed"
    done
  done
done
