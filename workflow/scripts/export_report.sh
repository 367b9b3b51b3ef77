#!/usr/bin/env bash
# Copies a finished study's report into a folder for committing (docs/reproduction/): the
# report, its tables, every figure as PNG and SVG with its gnuplot data and script, the
# Snakemake benchmarks (run times) and the config used. Run files and profiles stay behind.
#   export_report.sh results/small docs/reproduction
set -euo pipefail
src=$1 dst=$2
[ -f "$src/report/report.md" ] || { echo "export_report.sh: error: $src/report/report.md missing (run the workflow first)" >&2; exit 2; }
mkdir -p "$dst"
(cd "$src/report" && find . -type f \( -name '*.md' -o -name '*.csv' -o -name '*.png' -o -name '*.svg' \
  -o -name '*.dat' -o -name '*.gp' \) -print0) | while IFS= read -r -d '' f; do
  mkdir -p "$dst/$(dirname "$f")"
  cp "$src/report/$f" "$dst/$f"
done
mkdir -p "$dst/benchmarks"
(cd "$src/benchmarks" && find . -name '*.tsv' -print0) | while IFS= read -r -d '' f; do
  mkdir -p "$dst/benchmarks/$(dirname "$f")"
  cp "$src/benchmarks/$f" "$dst/benchmarks/$f"
done
for st in "$src"/fit/*.status "$src"/collapse/*.status "$src"/predict/*/*.status; do
  [ -f "$st" ] || continue
  rel=${st#"$src"/}
  mkdir -p "$dst/status/$(dirname "$rel")"
  cp "$st" "$dst/status/$rel"
done
for j in "$src"/fit/*.json "$src"/collapse/*.json "$src"/fit/*.txt "$src"/collapse/*.txt "$src"/predict/*/*.txt; do
  [ -f "$j" ] || continue
  rel=${j#"$src"/}
  mkdir -p "$dst/results/$(dirname "$rel")"
  cp "$j" "$dst/results/$rel"
done
echo "export_report.sh: $(find "$dst" -type f | wc -l) files, $(du -sh "$dst" | cut -f1) in $dst"
