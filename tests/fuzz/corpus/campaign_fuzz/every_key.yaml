name: every-key
scenarios: [a/one.yaml, b/two.yaml]
mode: launch
transport: [fastdds, cyclone]
exchange: [paper, eager]
lookahead: [on, off]
faults:
  loss: [0, 0.25]
  kill: [none, R3@20, [R3@20, R0@5.5]]
  stall: R1@10:5
  delay: [R2:3]
seeds: [7, 3]
jobs: 3
timeout_s: 12.5
deadline_ms: 500
