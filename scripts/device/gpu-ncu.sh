#!/usr/bin/env bash
# GPU machine only. Nsight Compute on oc_trav_bench's kernels (issue 19's per-kernel figures):
# instructions executed a ray, threads active per warp instruction (SIMT efficiency), issue
# activity, local-memory traffic, registers, and the warp stall reasons, one kernel at a time.
#   scripts/device/gpu-ncu.sh [BIN_DIR, default .device] [VIEW, default bunny1024] [KERNEL_REGEX...]
# Default kernels: ours (64-tree, set-up inlined, tiles), ours (outlined set-up, tiles), the binary
# traversal (tiles), NanoVDB HDDA and DDA (tiles). Output: $OUT/ncu-VIEW.txt.
set -uo pipefail
bin=${1:-.device}
view=${2:-bunny1024}
shift 2 2>/dev/null || shift $#
kernels=("$@")
[ ${#kernels[@]} -eq 0 ] && kernels=(OursKernelILi2ELb1 OursKernelILi0ELb1 OursKernelILi4ELb1 NanoKernelILi0ELb1 NanoKernelILi1ELb1)
export LD_LIBRARY_PATH="$bin/lib:${LD_LIBRARY_PATH:-}"
export OCTOCLOUD_ASSETS="$PWD/assets"
out=${OUT:-$PWD/gpu-out}
mkdir -p "$out"
ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -n 1)
if [ -z "$ncu" ]; then
  echo "ncu not found on this machine" | tee "$out/ncu-$view.txt"
  exit 0
fi
metrics=smsp__inst_executed.sum,smsp__thread_inst_executed.sum,l1tex__t_sectors_pipe_lsu_mem_local_op_ld.sum,l1tex__t_sectors_pipe_lsu_mem_local_op_st.sum,l1tex__t_sectors_pipe_lsu_mem_global_op_ld.sum
for k in "${kernels[@]}"; do
  echo "##### $k ($view)"
  timeout -k 5 120 "$ncu" --kernel-name-base mangled --kernel-name "regex:$k" --launch-count 1 --section LaunchStats --section Occupancy \
    --section SchedulerStats --section WarpStateStats --section InstructionStats --section ComputeWorkloadAnalysis \
    --print-details all --metrics "$metrics" \
    "$bin/oc_trav_bench" --views "$view" --launches 1 --no-cpu 2>&1 | grep -vE "^==PROF==|^  (ours|NanoVDB|before)|^GPU |fastest|^memory|^leaf box|^== "
done | tee "$out/ncu-$view.txt"
