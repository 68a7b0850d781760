#!/usr/bin/env bash
# The round trip of a cache line between two cores in ns (bench/core_latency.cpp),
# "nan" where the probe is not built or there is one CPU.
cd "$(dirname "$0")/.."
probe=build/bench/bench_core_latency
if [ -x "$probe" ]; then "$probe"; else echo nan; fi
