#!/usr/bin/env bash
# One render spread over a Slurm job array: task i renders tile i of N (bands of whole rows),
# each an ordinary independent `octocloud render --tile i/N` job; a dependent job merges the
# parts into the image one run gives, bit for bit. Submit from the checkout:
#
#   sbatch --array=0-15 scripts/slurm-render-array.sh assets/scenes/dragon.json out/poster 16
#   sbatch --dependency=afterok:<array job id> --wrap \
#     'build/octocloud merge --out out/poster.pfm out/poster-tile-*.pfm'
#
# Arguments: SCENE OUT_PREFIX TILES [more render flags...] (the same flags for every task: size,
# spp, seed, backend). For sample ranges instead of tiles (many thousands of spp), give each task
# `--spp-range $((i * S)):$(((i + 1) * S))` and `--spp N` (the whole count, so that every part
# chooses the same light estimator); merge adds them (to float rounding).
#SBATCH --job-name=octocloud-tile
#SBATCH --cpus-per-task=16
#SBATCH --gres=gpu:1
#SBATCH --time=01:00:00
#SBATCH --output=octocloud-tile-%A_%a.log
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 SCENE OUT_PREFIX N [render flags...]" >&2
  exit 2
fi
scene=$1
prefix=$2
tiles=$3
shift 3
: "${SLURM_ARRAY_TASK_ID:?run under sbatch --array=0-$((tiles - 1))}"
mkdir -p "$(dirname "$prefix")"
exec "${OCTOCLOUD:-build/octocloud}" render --scene "$scene" "$@" \
  --tile "$SLURM_ARRAY_TASK_ID/$tiles" --out "$prefix-tile-$SLURM_ARRAY_TASK_ID.pfm"
