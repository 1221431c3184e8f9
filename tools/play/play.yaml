# flydar-play configuration (every key optional; flags override them).
rate: 1.0            # factor on the original timing (2 = twice as fast)
start_s: 0.0         # start this long after the first message, s
end_s: -1.0          # stop this long after the first message, s (-1: the end)
topics: []           # only these topics (empty: every Flydar topic in the file)
loop: false          # start over at the end
fast: false          # ignore the timing: as fast as the reliable readers acknowledge
wait_readers: -1     # readers to wait for on each topic (-1: 1 with fast, else 0)
wait_s: 10.0         # how long to wait for them, s
ack_timeout_s: 10.0  # longest wait for acknowledgments, s
