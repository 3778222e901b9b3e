# A few-minute sweep on the real engine to try the tool (2 cores: ~2-5 minutes):
#   coexplore bench bench/smoke.yaml --db /tmp/smoke.sqlite && \
#   coexplore report --db /tmp/smoke.sqlite --out /tmp/smoke-report
name: smoke
worlds: [open]
strategies: [nearest, nextfrontier, coexplore]
robots: [2, 3]
seeds: 2
params:
  max_time: 400
  start_jitter: 0.3
  range_noise: 0.01
