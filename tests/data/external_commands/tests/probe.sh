#!/usr/bin/env bash
# A test script as the checker sees it (never run): one command the table lacks, one optional
# command called without `command -v` first.
frobnicate --all | cat
parallel echo ::: 1 2
ffmpeg -i in.mp4 out.mp4
wibble
