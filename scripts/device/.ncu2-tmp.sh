export LD_LIBRARY_PATH=.device/lib OCTOCLOUD_ASSETS=$PWD/assets
ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu 2>/dev/null | head -n 1)
timeout 200 $ncu --kernel-name-base mangled --kernel-name "regex:OursKernelILi0ELb1" --launch-count 1 \
  --section WarpStateStats --section InstructionStats --section SourceCounters --section SchedulerStats \
  --print-details all --metrics smsp__inst_executed.sum,smsp__thread_inst_executed.sum \
  .device/oc_trav_bench --views bunny1024 --launches 1 --no-cpu > $OUT/ncu-src.txt 2>&1
timeout 200 $ncu --kernel-name-base mangled --kernel-name "regex:OursKernelILi0ELb1" --launch-count 1 \
  --section SourceCounters --page source --print-source sass --csv \
  .device/oc_trav_bench --views bunny1024 --launches 1 --no-cpu > $OUT/ncu-sass.csv 2>&1
gzip -9 $OUT/ncu-sass.csv
ls -la $OUT
