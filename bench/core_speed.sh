#!/usr/bin/env bash
# The slower of the two cores' speed relative to the faster (1.00: the same), on an
# L2-resident vectorised loop pinned to each in turn (bench/core_latency.cpp speed);
# "nan" where the probe is not built or there is one CPU. On this kind of shared host
# the second vCPU sometimes runs at 0.72-0.80 of the first, and a two-thread run can
# then gain at most 1 + that.
cd "$(dirname "$0")/.."
probe=build/bench/bench_core_latency
if [ -x "$probe" ]; then "$probe" speed; else echo nan; fi
