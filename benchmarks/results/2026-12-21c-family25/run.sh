# 2026-12-21 22:14 UTC: build/benchmarks/ptn-bench-step --f-dim 16 --batch 32 --rotator-turns 1 --steps 1 --profile > profile-f16-rnn1.txt
# 21:50-21:55 UTC: for cfg in "16 32 1" "16 2 16" "64 32 1" "64 2 16"; do set -- $cfg; build/benchmarks/ptn-bench-step --f-dim $1 --batch $2 --rotator-turns $3 --steps 3; done > rotator.txt
